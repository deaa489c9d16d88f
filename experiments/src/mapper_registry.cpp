#include "reefmap/experiments/mapper_registry.h"

#include <functional>
#include <tuple>
#include <utility>

#include "options/option_bindings.h"
#include "reefmap/core/baselines/octomap_mapper.h"
#include "reefmap/core/baselines/pixel_surfel_mapper.h"
#include "reefmap/core/baselines/voxel_mapper.h"
#include "reefmap/core/mapping/surfel_mapper.h"
#include "reefmap/core/semantics/semantic_options.h"
#include "reefmap/datasets/io/yaml_load.h"

namespace reefmap {
namespace {

void BindSemantics(FieldBinder& b, SemanticOptions& o) { Bind(b, o); }

// A semantics block for `num_classes` classes: it binds to SemanticOptions, plus
// `class_of_interest: <class name>` for the binary model, which `binary_indices` turns into the
// (class, rest) indices. The class count always comes from the sequence; a config that states
// another count is an error.
SemanticOptions ResolveSemantics(
    const YAML::Node& block, int num_classes,
    const std::function<std::pair<int, int>(const std::string&)>& binary_indices,
    const OptionsSource& source, YAML::Node* resolved) {
  SemanticOptions options;
  options.num_classes = num_classes;
  YAML::Node copy = block ? YAML::Clone(block) : YAML::Node(YAML::NodeType::Map);
  if (copy.IsMap() && copy["class_of_interest"]) {
    std::tie(options.binary_class_index, options.binary_rest_index) =
        binary_indices(copy["class_of_interest"].as<std::string>());
    copy.remove("class_of_interest");
  }
  *resolved = ReadOptions(copy, source.file, source.context + "semantics.", &options, BindSemantics);
  if (options.num_classes != num_classes) {
    throw InputError(source.file.string() + ": " + source.context + "semantics.num_classes is " +
                     std::to_string(options.num_classes) + " but the sequence has " +
                     std::to_string(num_classes) + " classes");
  }
  return options;
}

// The semantics of a run on a sequence with `classes`. A sequence with fewer than two classes (a
// label-free recording) is mapped geometry only: the block is still read, so unknown keys stay
// errors, but nothing of it is used and the resolved block is empty.
SemanticOptions ReadSemantics(const YAML::Node& block, const OptionsSource& source,
                              const ClassList& classes, YAML::Node* resolved) {
  if (!HasSemanticClasses(classes)) {
    YAML::Node copy = block ? YAML::Clone(block) : YAML::Node(YAML::NodeType::Map);
    if (copy.IsMap()) copy.remove("class_of_interest");
    SemanticOptions unused;
    ReadOptions(copy, source.file, source.context + "semantics.", &unused, BindSemantics);
    *resolved = YAML::Node(YAML::NodeType::Map);
    return SemanticOptions{};
  }
  const auto by_name = [&](const std::string& name) {
    const auto index = classes.IndexOfName(name);
    if (!index) {
      std::string known;
      for (const ClassInfo& c : classes.classes()) known += (known.empty() ? "" : ", ") + c.name;
      throw InputError(source.file.string() + ": " + source.context +
                       "semantics.class_of_interest: no class '" + name + "' in the sequence (" +
                       known + ")");
    }
    return std::make_pair(static_cast<int>(*index), *index == 0 ? 1 : 0);
  };
  return ResolveSemantics(block, static_cast<int>(classes.size()), by_name, source, resolved);
}

template <typename Options>
Options ReadMapperOptions(const YAML::Node& block, const OptionsSource& source, YAML::Node* resolved) {
  Options options;
  *resolved = ReadOptions(block, source.file, source.context + "options.", &options,
                          [](FieldBinder& b, Options& o) { Bind(b, o); });
  return options;
}

template <typename MapperT, typename Options>
CreatedMapper MakeBaseline(const YAML::Node& options, const YAML::Node& semantics,
                           const OptionsSource& source, const MapperContext& context) {
  CreatedMapper created;
  YAML::Node resolved_options, resolved_semantics;
  Options o = ReadMapperOptions<Options>(options, source, &resolved_options);
  o.semantics = ReadSemantics(semantics, source, context.classes, &resolved_semantics);
  created.mapper = std::make_unique<MapperT>(context.camera, context.classes, o);
  created.resolved["options"] = resolved_options;
  created.resolved["semantics"] = resolved_semantics;
  return created;
}

#ifdef REEFMAP_HAVE_OPEN3D
// Geometry only: a semantics block is refused rather than silently ignored.
CreatedMapper MakeOpen3D(const YAML::Node& options, const YAML::Node& semantics,
                         const OptionsSource& source, const MapperContext& context) {
  if (semantics && semantics.IsMap() && semantics.size() > 0) {
    throw InputError(source.file.string() + ": " + source.context +
                     "semantics: open3d_tsdf fuses geometry only");
  }
  CreatedMapper created;
  YAML::Node resolved_options;
  const auto o = ReadMapperOptions<Open3DTsdfMapperOptions>(options, source, &resolved_options);
  created.mapper = std::make_unique<Open3DTsdfMapper>(context.camera, context.classes, o);
  created.resolved["options"] = resolved_options;
  created.resolved["semantics"] = YAML::Node(YAML::NodeType::Map);
  return created;
}
#endif

CreatedMapper MakeSurfel(const YAML::Node& options, const YAML::Node& semantics,
                         const OptionsSource& source, const MapperContext& context) {
  CreatedMapper created;
  YAML::Node resolved_options, resolved_semantics;
  SurfelMapperOptions o = ReadMapperOptions<SurfelMapperOptions>(options, source, &resolved_options);
  o.semantics = ReadSemantics(semantics, source, context.classes, &resolved_semantics);
  created.mapper = std::make_unique<SurfelMapper>(context.camera, context.classes, o, context.seed);
  created.resolved["options"] = resolved_options;
  created.resolved["semantics"] = resolved_semantics;
  return created;
}

CreatedMapper MakePixelSurfel(const YAML::Node& options, const YAML::Node& semantics,
                              const OptionsSource& source, const MapperContext& context) {
  CreatedMapper created;
  YAML::Node resolved_options, resolved_semantics;
  PixelSurfelMapperOptions o =
      ReadMapperOptions<PixelSurfelMapperOptions>(options, source, &resolved_options);
  o.surfel.semantics = ReadSemantics(semantics, source, context.classes, &resolved_semantics);
  created.mapper =
      std::make_unique<PixelSurfelMapper>(context.camera, context.classes, o, context.seed);
  created.resolved["options"] = resolved_options;
  created.resolved["semantics"] = resolved_semantics;
  return created;
}

// Binds and validates one mapper's options; Validate() messages start with the field name, so
// the message is placed at that field's line when the block has it.
template <typename Options>
YAML::Node ResolveAndValidate(const YAML::Node& block, const OptionsSource& source,
                              const std::string& fallback_where) {
  YAML::Node resolved;
  const Options o = ReadMapperOptions<Options>(block, source, &resolved);
  const Status status = o.Validate();
  if (status.ok()) return resolved;
  std::string where = fallback_where;
  if (block && block.IsMap()) {
    for (const auto& kv : block) {
      const std::string key = kv.first.as<std::string>();
      const std::string& m = status.message();
      if (m.rfind(key, 0) == 0 && (m.size() == key.size() || m[key.size()] == ' ' ||
                                   m[key.size()] == '.' || m[key.size()] == ':')) {
        if (kv.first.Mark().line >= 0) where = YamlWhere(source.file, kv.first);
        break;
      }
    }
  }
  throw InputError(where + ": " + source.context + "options." + status.message());
}

}  // namespace

YAML::Node ResolveMapperOptions(const std::string& name, const YAML::Node& options,
                                const OptionsSource& source, const std::string& fallback_where) {
  if (name == "surfel") return ResolveAndValidate<SurfelMapperOptions>(options, source, fallback_where);
  if (name == "pixel_surfel") {
    return ResolveAndValidate<PixelSurfelMapperOptions>(options, source, fallback_where);
  }
  if (name == "octomap") return ResolveAndValidate<OctoMapMapperOptions>(options, source, fallback_where);
  if (name == "voxel") return ResolveAndValidate<VoxelMapperOptions>(options, source, fallback_where);
#ifdef REEFMAP_HAVE_OPEN3D
  if (name == "open3d_tsdf") {
    return ResolveAndValidate<Open3DTsdfMapperOptions>(options, source, fallback_where);
  }
#endif
  throw InputError(fallback_where + ": " + source.context + "mapper: unknown mapper '" + name + "'");
}

YAML::Node ResolveSemanticOptions(const YAML::Node& semantics, const YAML::Node& made_with,
                                  const OptionsSource& source) {
  if (!made_with || !made_with.IsMap() || !made_with["num_classes"]) return YAML::Node();
  // A class_of_interest name resolved against the sequence's classes when the run was made; the
  // name is in the config as written (the run's hash), so its indices are the run's.
  const auto as_made = [&](const std::string&) {
    return std::make_pair(made_with["binary_class_index"].as<int>(),
                          made_with["binary_rest_index"].as<int>());
  };
  YAML::Node resolved;
  ResolveSemantics(semantics, made_with["num_classes"].as<int>(), as_made, source, &resolved);
  return resolved;
}

const std::vector<MapperEntry>& MapperCatalog() {
  static const std::vector<MapperEntry> kCatalog = {
      {"surfel", "superpixel surfels on a keyframe pose graph (thesis §4.3–4.4)", MakeSurfel},
      {"pixel_surfel", "one surfel per pixel block, no superpixels (ablation of surfel)",
       MakePixelSurfel},
      {"octomap", "semantic OctoMap occupancy octree (baseline)",
       MakeBaseline<OctoMapMapper, OctoMapMapperOptions>},
      {"voxel", "hashed-block semantic TSDF with marching cubes (baseline)",
       MakeBaseline<VoxelMapper, VoxelMapperOptions>},
#ifdef REEFMAP_HAVE_OPEN3D
      {"open3d_tsdf", "Open3D ScalableTSDFVolume, geometry only (external reference)", MakeOpen3D},
#endif
  };
  return kCatalog;
}

std::string GeometryOnlyNote(const ClassList& classes) {
  if (HasSemanticClasses(classes)) return "";
  const std::string what = classes.empty() ? "no classes"
                                           : "only 1 class (semantic fusion needs at least 2)";
  return "the sequence has " + what +
         ": geometry only (semantic options unused, map labels 65535 = unknown)";
}

std::vector<std::string> MapperNames() {
  std::vector<std::string> names;
  for (const MapperEntry& e : MapperCatalog()) names.push_back(e.name);
  return names;
}

std::optional<std::size_t> BinaryClassIndex(const YAML::Node& semantics, std::size_t num_classes) {
  if (!semantics || !semantics.IsMap() || !semantics["model"] || !semantics["binary_class_index"]) {
    return std::nullopt;
  }
  try {
    if (semantics["model"].as<std::string>() != "binary_logodds") return std::nullopt;
    const long index = semantics["binary_class_index"].as<long>();
    if (index < 0 || static_cast<std::size_t>(index) >= num_classes) return std::nullopt;
    return static_cast<std::size_t>(index);
  } catch (const YAML::Exception&) {
    return std::nullopt;
  }
}

CreatedMapper CreateMapper(const std::string& name, const YAML::Node& options,
                           const YAML::Node& semantics, const OptionsSource& source,
                           const MapperContext& context) {
  for (const MapperEntry& e : MapperCatalog()) {
    if (e.name == name) return e.create(options, semantics, source, context);
  }
  std::string known;
  for (const std::string& n : MapperNames()) known += (known.empty() ? "" : ", ") + n;
  throw InputError(source.file.string() + ": " + source.context + "mapper: unknown mapper '" +
                   name + "' (known: " + known + ")");
}

}  // namespace reefmap
