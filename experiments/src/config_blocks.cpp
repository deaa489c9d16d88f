#include <algorithm>
#include <cmath>
#include <set>

#include "reefmap/core/status.h"
#include "reefmap/datasets/io/sequence_metadata.h"
#include "reefmap/datasets/io/yaml_load.h"
#include "reefmap/experiments/generate/generator_spec.h"
#include "reefmap/experiments/segmentation_source.h"
#include "experiment_config_internal.h"

// The datasets and methods lists of an experiment config: each entry checked, then expanded
// over its sweep.

namespace reefmap::config_internal {
namespace fs = std::filesystem;

std::vector<DatasetSpec> ParseDatasets(const YAML::Node& list, const fs::path& file,
                                       const ResourceLimits& limits) {
  if (!list || !list.IsSequence() || list.size() == 0) {
    Fail(file, list ? list : YAML::Node(), "datasets must be a non-empty list");
  }
  std::vector<DatasetSpec> out;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const YAML::Node d = list[i];
    const std::string ctx = "datasets[" + std::to_string(i) + "].";
    CheckYamlKeys(d,
              {"name", "generate", "sequence", "format", "camera", "overrides", "sweep",
               "max_frames", "pose_source", "allow_bad_frames"},
              file, ctx);
    DatasetSpec base;
    if (!d["name"]) Fail(file, d, ctx + "name is required");
    base.name = CheckedName(As<std::string>(d["name"], file, ctx + "name"), file, d["name"], ctx + "name");
    base.source_where = YamlWhere(file, d);
    if (d["generate"].IsDefined() == d["sequence"].IsDefined()) {
      Fail(file, d, ctx + "needs exactly one of 'generate' (a generator spec) or 'sequence'");
    }
    if (d["generate"]) {
      base.generate = ResolvePath(As<std::string>(d["generate"], file, ctx + "generate"), file);
      if (!fs::is_regular_file(base.generate)) {
        Fail(file, d["generate"], ctx + "generate: spec file " + base.generate.string() + " not found");
      }
    } else {
      base.sequence = ResolvePath(As<std::string>(d["sequence"], file, ctx + "sequence"), file);
      if (!fs::is_directory(base.sequence)) {
        Fail(file, d["sequence"], ctx + "sequence: folder " + base.sequence.string() + " not found");
      }
    }
    if (d["format"]) {
      base.format = As<std::string>(d["format"], file, ctx + "format");
      static const std::set<std::string> kFormats = {"auto", "reefmap", "tum", "icl"};
      if (kFormats.count(base.format) == 0) {
        Fail(file, d["format"], ctx + "format '" + base.format + "' (expected auto, reefmap, tum or icl)");
      }
    }
    if (d["camera"]) {
      if (base.sequence.empty()) {
        Fail(file, d["camera"], ctx + "camera applies to sequence datasets (a generator spec has its own)");
      }
      const std::string camera = As<std::string>(d["camera"], file, ctx + "camera");
      // A preset name (third_party_configs/cameras), or a preset file beside the config.
      const bool is_file = fs::path(camera).is_absolute() ||
                           fs::is_regular_file(file.parent_path() / camera);
      base.camera = is_file ? ResolvePath(camera, file).string() : camera;
      try {
        LoadCameraPreset(base.camera);
      } catch (const InputError& e) {
        Fail(file, d["camera"], ctx + "camera: " + e.what());
      }
    }
    if (d["max_frames"]) {
      const long n = As<long>(d["max_frames"], file, ctx + "max_frames");
      if (n < 0) Fail(file, d["max_frames"], ctx + "max_frames must be ≥ 0");
      base.max_frames = static_cast<std::size_t>(n);
    }
    if (d["pose_source"]) {
      const std::string source = As<std::string>(d["pose_source"], file, ctx + "pose_source");
      const Status parsed = ParseEnum(source, &base.pose_source);
      if (!parsed.ok()) Fail(file, d["pose_source"], ctx + "pose_source: " + parsed.message());
    }
    if (base.pose_source == PoseSource::kOdometry && !base.sequence.empty() &&
        !fs::is_regular_file(base.sequence / "odometry.txt")) {
      Fail(file, d["pose_source"],
           ctx + "pose_source: odometry needs " + (base.sequence / "odometry.txt").string() +
               " (a reefmap sequence generated with pose_drift)");
    }
    if (d["allow_bad_frames"]) {
      base.allow_bad_frames = As<bool>(d["allow_bad_frames"], file, ctx + "allow_bad_frames");
    }
    base.overrides = d["overrides"] ? DeepCopy(d["overrides"]) : YAML::Node(YAML::NodeType::Map);
    if (!base.overrides.IsMap()) Fail(file, d["overrides"], ctx + "overrides must be a mapping");
    if (d["sweep"] && !base.sequence.empty()) {
      Fail(file, d["sweep"], ctx + "sweep applies to generated datasets only");
    }
    const auto axes = ParseSweep(d["sweep"], file, ctx);
    CheckedVariantCount(axes, out.size(), limits, file, d["sweep"] ? d["sweep"] : d, ctx);
    Expand(axes, [&](const std::string& suffix, const auto& assign) {
      DatasetSpec v = base;
      v.overrides.reset(DeepCopy(base.overrides));  // rebind: `=` would write into base's node
      for (const auto& [key, value] : assign) v.overrides[key] = value;
      v.entry = base.name;
      v.name = CheckedName(base.name + suffix, file, d, ctx + "name");
      if (v.pose_source == PoseSource::kOdometry && !v.generate.empty() &&
          !LoadGeneratorSpec(v.generate, v.overrides, 1).pose_drift) {
        Fail(file, d["pose_source"],
             ctx + "pose_source: odometry needs a drifting odometry: give the generator spec " +
                 v.generate.filename().string() +
                 " a pose_drift block (or overrides: {pose_drift.translation_sigma_m_per_sqrt_m: …})");
      }
      out.push_back(std::move(v));
    });
  }
  return out;
}

namespace {

// A path template of an external block: {dataset}, {seed} and {method} only; relative paths
// are relative to the config's folder.
std::string ExternalPath(const YAML::Node& node, const fs::path& file, const std::string& what,
                         bool placeholders) {
  const std::string text = As<std::string>(node, file, what);
  if (text.empty()) Fail(file, node, what + " must not be empty");
  for (std::size_t at = text.find('{'); at != std::string::npos; at = text.find('{', at + 1)) {
    const std::size_t end = text.find('}', at);
    const std::string name = end == std::string::npos ? text.substr(at) : text.substr(at, end - at + 1);
    if (!placeholders || (name != "{dataset}" && name != "{seed}" && name != "{method}")) {
      Fail(file, node, what + ": unknown placeholder '" + name + "'" +
                           (placeholders ? " (use {dataset}, {seed}, {method})" : " (a fixed file)"));
    }
  }
  const fs::path p(text);
  return (p.is_absolute() ? p : fs::absolute(file.parent_path() / p)).lexically_normal().string();
}

MethodSpec ParseExternalMethod(const YAML::Node& m, const fs::path& file, const std::string& ctx) {
  for (const char* k : {"mapper", "options", "semantics", "segmentation", "sweep"}) {
    if (m[k]) Fail(file, m[k], ctx + k + ": an external method has no mapper, its files are scored");
  }
  if (!m["name"]) Fail(file, m, ctx + "name is required for an external method");
  MethodSpec spec;
  spec.name = CheckedName(As<std::string>(m["name"], file, ctx + "name"), file, m["name"], ctx + "name");
  spec.mapper = "external";
  spec.source_where = YamlWhere(file, m);
  const YAML::Node e = m["external"];
  const std::string ectx = ctx + "external.";
  CheckYamlKeys(e, {"map", "trajectory", "class_map", "label_field", "ignore_unmapped_ids",
                "time_offset_s", "max_median_distance_m"},
            file, ectx);
  if (!e["map"]) Fail(file, e, ectx + "map (the map file, e.g. maps/{dataset}/{seed}.ply) is required");
  ExternalSpec& x = spec.external;
  x.map = ExternalPath(e["map"], file, ectx + "map", true);
  if (e["trajectory"]) x.trajectory = ExternalPath(e["trajectory"], file, ectx + "trajectory", true);
  if (e["class_map"]) {
    x.class_map = ExternalPath(e["class_map"], file, ectx + "class_map", false);
    if (!fs::is_regular_file(x.class_map)) {
      Fail(file, e["class_map"], ectx + "class_map: " + x.class_map + " not found");
    }
  }
  if (e["label_field"]) x.label_field = As<std::string>(e["label_field"], file, ectx + "label_field");
  if (e["ignore_unmapped_ids"]) {
    x.ignore_unmapped_ids = As<bool>(e["ignore_unmapped_ids"], file, ectx + "ignore_unmapped_ids");
  }
  if (e["time_offset_s"]) {
    x.time_offset_s = As<double>(e["time_offset_s"], file, ectx + "time_offset_s");
    if (!std::isfinite(x.time_offset_s)) Fail(file, e["time_offset_s"], ectx + "time_offset_s must be finite");
  }
  if (e["max_median_distance_m"]) {
    x.max_median_distance_m = As<double>(e["max_median_distance_m"], file, ectx + "max_median_distance_m");
    if (!(x.max_median_distance_m >= 0.0)) {
      Fail(file, e["max_median_distance_m"], ectx + "max_median_distance_m must be ≥ 0 (0: no limit)");
    }
  }
  spec.options = YAML::Node(YAML::NodeType::Map);
  spec.semantics = YAML::Node(YAML::NodeType::Map);
  spec.segmentation = YAML::Node(YAML::NodeType::Map);
  return spec;
}

}  // namespace

std::vector<MethodSpec> ParseMethods(const YAML::Node& list, const fs::path& file,
                                     const std::vector<std::string>& known_mappers,
                                     const ResourceLimits& limits) {
  if (!list || !list.IsSequence() || list.size() == 0) {
    Fail(file, list ? list : YAML::Node(), "methods must be a non-empty list");
  }
  std::vector<MethodSpec> out;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const YAML::Node m = list[i];
    const std::string ctx = "methods[" + std::to_string(i) + "].";
    CheckYamlKeys(m, {"name", "mapper", "options", "semantics", "segmentation", "sweep", "external",
                      "datasets"},
              file, ctx);
    std::vector<std::string> only_on;
    std::string only_on_where;
    if (const YAML::Node d = m["datasets"]) {
      only_on_where = YamlWhere(file, d) + ": " + ctx + "datasets";
      if (!d.IsSequence() || d.size() == 0) {
        Fail(file, d, ctx + "datasets must be a non-empty list of dataset names");
      }
      for (std::size_t j = 0; j < d.size(); ++j) {
        only_on.push_back(As<std::string>(d[j], file, ctx + "datasets[" + std::to_string(j) + "]"));
      }
    }
    if (m["external"]) {
      out.push_back(ParseExternalMethod(m, file, ctx));
      out.back().datasets = only_on;
      out.back().datasets_where = only_on_where;
      continue;
    }
    MethodSpec base;
    base.datasets = only_on;
    base.datasets_where = only_on_where;
    if (!m["mapper"]) Fail(file, m, ctx + "mapper (or external) is required");
    base.mapper = As<std::string>(m["mapper"], file, ctx + "mapper");
    if (std::find(known_mappers.begin(), known_mappers.end(), base.mapper) == known_mappers.end()) {
      std::string list_text;
      for (const auto& k : known_mappers) list_text += (list_text.empty() ? "" : ", ") + k;
      Fail(file, m["mapper"], ctx + "mapper: unknown mapper '" + base.mapper + "' (known: " + list_text + ")");
    }
    base.name = CheckedName(m["name"] ? As<std::string>(m["name"], file, ctx + "name") : base.mapper,
                            file, m["name"] ? m["name"] : m, ctx + "name");
    base.source_where = YamlWhere(file, m);
    YAML::Node block(YAML::NodeType::Map);
    block["options"] = m["options"] ? DeepCopy(m["options"]) : YAML::Node(YAML::NodeType::Map);
    block["semantics"] = m["semantics"] ? DeepCopy(m["semantics"]) : YAML::Node(YAML::NodeType::Map);
    block["segmentation"] =
        m["segmentation"] ? DeepCopy(m["segmentation"]) : YAML::Node(YAML::NodeType::Map);
    for (const char* k : {"options", "semantics", "segmentation"}) {
      if (!block[k].IsMap()) Fail(file, m[k], ctx + k + " must be a mapping");
    }
    const auto axes = ParseSweep(m["sweep"], file, ctx);
    for (const Axis& a : axes) {
      if (a.key.rfind("options.", 0) != 0 && a.key.rfind("semantics.", 0) != 0 &&
          a.key.rfind("segmentation.", 0) != 0) {
        Fail(file, m["sweep"], ctx + "sweep key '" + a.key +
                                   "' must start with options., semantics. or segmentation.");
      }
    }
    CheckedVariantCount(axes, out.size(), limits, file, m["sweep"] ? m["sweep"] : m, ctx);
    Expand(axes, [&](const std::string& suffix, const auto& assign) {
      YAML::Node b = DeepCopy(block);
      for (const auto& [key, value] : assign) SetDotted(b, key, value);
      MethodSpec v = base;
      v.options = b["options"];
      v.semantics = b["semantics"];
      v.segmentation = b["segmentation"];
      ResolveSegmentationPaths(v.segmentation, file);  // folder / class_map beside this config
      v.name = CheckedName(base.name + suffix, file, m, ctx + "name");
      out.push_back(std::move(v));
    });
  }
  return out;
}

}  // namespace reefmap::config_internal
