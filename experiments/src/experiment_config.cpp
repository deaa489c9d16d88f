#include "reefmap/experiments/experiment_config.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <set>
#include <sstream>

#include "reefmap/core/status.h"
#include "reefmap/datasets/io/sequence_metadata.h"
#include "reefmap/datasets/io/quoted_bytes.h"
#include "reefmap/datasets/io/yaml_load.h"
#include "reefmap/experiments/config_dir.h"
#include "reefmap/experiments/limits.h"
#include "reefmap/experiments/evaluation_options.h"
#include "reefmap/experiments/generate/generator_spec.h"
#include "reefmap/experiments/segmentation_source.h"

namespace reefmap {
namespace fs = std::filesystem;

std::vector<MetricColumnSpec> DefaultTableColumns() {
  std::vector<MetricColumnSpec> columns = StandardMapColumns();
  for (MetricColumnSpec& c : StandardTrajectoryColumns()) columns.push_back(std::move(c));
  return columns;
}

std::vector<std::string> TableColumnNames() {
  std::vector<std::string> names;
  for (const MetricColumnSpec& spec : DefaultTableColumns()) names.push_back(spec.column.name);
  return names;
}

namespace {


constexpr std::size_t kMaxNameLength = 200;  // of one folder name; file systems take 255 bytes

[[noreturn]] void Fail(const fs::path& file, const YAML::Node& node, const std::string& what) {
  throw InputError(YamlWhere(file, node) + ": " + what);
}

// Resolves YAML merge keys (`<<: *anchor` or `<<: [*a, *b]`) in place: yaml-cpp keeps them as
// plain keys. Nodes are edited rather than rebuilt so that they keep their line numbers. Every
// `<<` key is removed (an empty `<<: []` merges nothing), so key checks never see one.
void ResolveMerges(YAML::Node node) {
  if (node.IsSequence()) {
    for (YAML::Node item : node) ResolveMerges(item);
    return;
  }
  if (!node.IsMap()) return;
  std::vector<YAML::Node> bases;
  bool merges = false;
  for (const auto& kv : node) {
    if (kv.first.as<std::string>() != "<<") continue;
    merges = true;
    if (kv.second.IsSequence()) {
      for (const auto& b : kv.second) bases.push_back(b);
    } else {
      bases.push_back(kv.second);
    }
  }
  if (merges) {
    node.remove("<<");
    // Copies with plain string keys: yaml-cpp does not find keys that are alias nodes.
    for (const YAML::Node& base : bases) {
      if (!base.IsMap()) continue;
      for (const auto& kv : base) {
        const std::string key = kv.first.as<std::string>();
        if (!node[key]) node[key] = YAML::Clone(kv.second);
      }
    }
  }
  for (auto kv : node) ResolveMerges(kv.second);
}

template <typename T>
T As(const YAML::Node& node, const fs::path& file, const std::string& what) {
  try {
    return node.as<T>();
  } catch (const YAML::Exception&) {
    Fail(file, node, what + " has the wrong type");
  }
}

fs::path ResolvePath(const std::string& path, const fs::path& config_file) {
  const fs::path p(path);
  if (p.is_absolute()) return p;
  const fs::path beside = config_file.parent_path() / p;
  // The error-code overloads: a name the file system refuses (too long, say) is a missing file,
  // reported by the caller with the config's line, not a std::filesystem_error.
  std::error_code ec;
  if (fs::exists(beside, ec)) return fs::absolute(beside).lexically_normal();
  const fs::path shipped = ExperimentConfigDir() / p;
  if (fs::exists(shipped, ec)) return fs::absolute(shipped).lexically_normal();
  return fs::absolute(beside).lexically_normal();  // reported as missing by the caller
}

std::string ScalarText(const YAML::Node& v) {
  return v.IsScalar() ? v.Scalar() : CanonicalYaml(v);
}

// One axis of a sweep: a dotted key and its values.
struct Axis {
  std::string key;
  std::vector<YAML::Node> values;
};

std::vector<Axis> ParseSweep(const YAML::Node& sweep, const fs::path& file,
                             const std::string& context) {
  std::vector<Axis> axes;
  if (!sweep) return axes;
  if (!sweep.IsMap()) Fail(file, sweep, context + "sweep must map keys to lists");
  for (const auto& kv : sweep) {
    Axis a;
    a.key = kv.first.as<std::string>();
    if (!kv.second.IsSequence() || kv.second.size() == 0) {
      Fail(file, kv.second, context + "sweep." + a.key + " must be a non-empty list");
    }
    for (const auto& v : kv.second) a.values.push_back(v);
    axes.push_back(std::move(a));
  }
  return axes;
}

// Cartesian product of the axes; calls `emit(suffix, assignments)` per combination.
void Expand(const std::vector<Axis>& axes,
            const std::function<void(const std::string&,
                                     const std::vector<std::pair<std::string, YAML::Node>>&)>& emit) {
  std::vector<std::size_t> index(axes.size(), 0);
  while (true) {
    std::string suffix;
    std::vector<std::pair<std::string, YAML::Node>> assignment;
    for (std::size_t a = 0; a < axes.size(); ++a) {
      const std::string leaf = axes[a].key.substr(axes[a].key.rfind('.') + 1);
      suffix += "+" + leaf + "=" + ScalarText(axes[a].values[index[a]]);
      assignment.emplace_back(axes[a].key, axes[a].values[index[a]]);
    }
    emit(suffix, assignment);
    std::size_t a = 0;
    for (; a < axes.size(); ++a) {
      if (++index[a] < axes[a].values.size()) break;
      index[a] = 0;
    }
    if (a == axes.size()) return;
  }
}

// A copy whose maps and lists are new, so that one variant's edits never reach another, and
// whose scalars are the parsed nodes themselves: they keep their lines for messages, which
// YAML::Clone drops.
YAML::Node DeepCopy(const YAML::Node& n) {
  if (!n) return YAML::Node();
  if (n.IsMap()) {
    YAML::Node out(YAML::NodeType::Map);
    for (const auto& kv : n) out[kv.first] = DeepCopy(kv.second);
    return out;
  }
  if (n.IsSequence()) {
    YAML::Node out(YAML::NodeType::Sequence);
    for (const auto& item : n) out.push_back(DeepCopy(item));
    return out;
  }
  return n;
}

// A folder name for runs/<experiment>/<dataset>/<method>/: FolderSafe, and never ".", ".." or
// a hidden name (".cache", staging folders), nor longer than a file system takes.
std::string CheckedName(const std::string& text, const fs::path& file, const YAML::Node& node,
                        const std::string& what) {
  const std::string name = FolderSafe(text);
  if (name.empty() || name[0] == '.') {
    Fail(file, node, what + " '" + text + "' cannot name a folder (empty, '.', '..' or starting "
                     "with '.'); use letters, digits, '_', '-', '+', '='");
  }
  if (name.size() > kMaxNameLength) {
    Fail(file, node, what + " '" + name.substr(0, 40) + "…' is " + std::to_string(name.size()) +
                     " characters; folder names are limited to " +
                     std::to_string(kMaxNameLength) + " (shorten the name or the swept values)");
  }
  return name;
}

// Variants of a sweep: the product of its axes' lengths, checked against max_runs before any
// variant is built.
std::size_t CheckedVariantCount(const std::vector<Axis>& axes, std::size_t existing,
                                const ResourceLimits& limits, const fs::path& file,
                                const YAML::Node& node, const std::string& context) {
  std::size_t count = 1;
  for (const Axis& a : axes) {
    if (a.values.size() > limits.max_runs || count > limits.max_runs / a.values.size()) {
      count = limits.max_runs + 1;
      break;
    }
    count *= a.values.size();
  }
  if (count > limits.max_runs || existing + count > limits.max_runs) {
    Fail(file, node, context + "sweep: the matrix grows beyond " +
                         std::to_string(limits.max_runs) + " variants (" +
                         LimitHint("max_runs", limits) + ")");
  }
  return count;
}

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
    CheckYamlKeys(m, {"name", "mapper", "options", "semantics", "segmentation", "sweep", "external"},
              file, ctx);
    if (m["external"]) {
      out.push_back(ParseExternalMethod(m, file, ctx));
      continue;
    }
    MethodSpec base;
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

// Merges `include:` files (depth-first; the including file wins).
YAML::Node LoadWithIncludes(const fs::path& file, std::set<fs::path>* visiting) {
  const fs::path canonical = fs::weakly_canonical(file);
  if (!visiting->insert(canonical).second) {
    throw InputError(file.string() + ": include cycle");
  }
  YAML::Node root = LoadYamlFileStrict(file);
  ResolveMerges(root);
  if (!root.IsMap()) throw InputError(file.string() + ": expected a mapping at the top level");
  YAML::Node merged(YAML::NodeType::Map);
  if (const YAML::Node inc = root["include"]) {
    std::vector<std::string> files;
    if (inc.IsScalar()) {
      files.push_back(inc.as<std::string>());
    } else if (inc.IsSequence()) {
      for (const auto& f : inc) files.push_back(As<std::string>(f, file, "include"));
    } else {
      Fail(file, inc, "include must be a file or a list of files");
    }
    for (const std::string& f : files) {
      const fs::path path = ResolvePath(f, file);
      std::error_code ec;
      if (!fs::is_regular_file(path, ec)) {
        Fail(file, inc, "include: " + path.string() + (ec ? ": " + ec.message() : " not found"));
      }
      const YAML::Node sub = LoadWithIncludes(path, visiting);
      for (const auto& kv : sub) merged[kv.first] = kv.second;
    }
  }
  for (const auto& kv : root) {
    if (kv.first.as<std::string>() != "include") merged[kv.first] = kv.second;
  }
  visiting->erase(canonical);
  return merged;
}

}  // namespace

const std::vector<std::string>& KnownMetricGroups() {
  static const std::vector<std::string> kGroups = {"geometry", "semantics", "class_area",
                                                   "runtime", "memory", "trajectory"};
  return kGroups;
}

void SetDotted(YAML::Node root, const std::string& dotted_key, const YAML::Node& value) {
  const auto dot = dotted_key.find('.');
  if (dot == std::string::npos) {
    root[dotted_key] = value;
    return;
  }
  const std::string head = dotted_key.substr(0, dot);
  if (!root[head] || !root[head].IsMap()) root[head] = YAML::Node(YAML::NodeType::Map);
  SetDotted(root[head], dotted_key.substr(dot + 1), value);
}

std::string FolderSafe(const std::string& name) {
  std::string out = name;
  for (char& c : out) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '.' || c == '_' || c == '=' || c == '-' || c == '+';
    if (!ok) c = '_';
  }
  return out;
}

std::string CanonicalYaml(const YAML::Node& node) {
  if (!node || node.IsNull()) return "~";
  if (node.IsScalar()) return "\"" + node.Scalar() + "\"";
  std::string out;
  if (node.IsSequence()) {
    out = "[";
    for (const auto& item : node) out += CanonicalYaml(item) + ",";
    return out + "]";
  }
  std::map<std::string, std::string> sorted;
  for (const auto& kv : node) sorted[kv.first.as<std::string>()] = CanonicalYaml(kv.second);
  out = "{";
  for (const auto& [k, v] : sorted) out += "\"" + k + "\":" + v + ",";
  return out + "}";
}

YAML::Node RunSpec::Resolved() const {
  YAML::Node n;
  n["experiment"] = experiment;
  YAML::Node d;
  d["name"] = dataset.name;
  if (!dataset.generate.empty()) d["generate"] = dataset.generate.string();
  if (!dataset.sequence.empty()) {
    d["sequence"] = dataset.sequence.string();
    d["format"] = dataset.format;
    if (!dataset.camera.empty()) d["camera"] = dataset.camera;
  }
  d["overrides"] = dataset.overrides ? dataset.overrides : YAML::Node(YAML::NodeType::Map);
  d["max_frames"] = dataset.max_frames;
  // Only a non-default pose source enters the hash, so runs made before the key existed resume.
  if (dataset.pose_source != PoseSource::kGroundTruth) d["pose_source"] = EnumName(dataset.pose_source);
  // Only when set, so runs made before the key existed keep their hash and resume.
  if (dataset.allow_bad_frames) d["allow_bad_frames"] = true;
  n["dataset"] = d;
  YAML::Node m;
  m["name"] = method.name;
  m["mapper"] = method.mapper;
  m["options"] = method.options ? method.options : YAML::Node(YAML::NodeType::Map);
  m["semantics"] = method.semantics ? method.semantics : YAML::Node(YAML::NodeType::Map);
  // Only a non-default segmentation enters the hash, so runs made before the key existed resume.
  if (method.segmentation && method.segmentation.IsMap() && method.segmentation.size() > 0) {
    m["segmentation"] = method.segmentation;
  }
  if (method.external.enabled()) {
    YAML::Node x;
    x["map"] = ExternalMap().string();
    if (!method.external.trajectory.empty()) x["trajectory"] = ExternalTrajectory().string();
    if (!method.external.class_map.empty()) x["class_map"] = method.external.class_map;
    x["label_field"] = method.external.label_field;
    x["ignore_unmapped_ids"] = method.external.ignore_unmapped_ids;
    x["time_offset_s"] = method.external.time_offset_s;
    x["max_median_distance_m"] = method.external.max_median_distance_m;
    if (!method.external.inputs_hash.empty()) x["inputs_hash"] = method.external.inputs_hash;
    m["external"] = x;
  }
  n["method"] = m;
  n["seed"] = seed;
  YAML::Node metric_list(YAML::NodeType::Sequence);
  for (const auto& g : metrics) metric_list.push_back(g);
  n["metrics"] = metric_list;
  if (evaluation && evaluation.IsMap() && evaluation.size() > 0) n["evaluation"] = evaluation;
  return n;
}

std::string StableHash(const YAML::Node& node) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : CanonicalYaml(node)) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char text[17];
  std::snprintf(text, sizeof(text), "%016llx", static_cast<unsigned long long>(h));
  return text;
}

std::string RunSpec::Hash() const { return StableHash(Resolved()); }

fs::path RunSpec::RelativeFolder() const {
  return fs::path(experiment) / dataset.name / method.name / std::to_string(seed);
}

std::string ExternalSpec::Substitute(const std::string& path_template, const std::string& dataset,
                                     std::uint64_t seed, const std::string& method) {
  std::string out = path_template;
  const auto replace = [&out](const std::string& key, const std::string& value) {
    for (std::size_t at = out.find(key); at != std::string::npos; at = out.find(key, at + value.size())) {
      out.replace(at, key.size(), value);
    }
  };
  replace("{dataset}", dataset);
  replace("{seed}", std::to_string(seed));
  replace("{method}", method);
  return out;
}

fs::path RunSpec::ExternalMap() const {
  return ExternalSpec::Substitute(method.external.map, dataset.name, seed, method.name);
}

fs::path RunSpec::ExternalTrajectory() const {
  if (method.external.trajectory.empty()) return {};
  return ExternalSpec::Substitute(method.external.trajectory, dataset.name, seed, method.name);
}

std::vector<RunSpec> ExperimentConfig::Runs() const {
  // Every run owns deep copies of its YAML: yaml-cpp nodes of one tree share a memory holder
  // that assigning them into another tree (Resolved()) writes to, so runs executed by parallel
  // workers must not share nodes.
  const auto clone = [](const YAML::Node& n) { return n ? YAML::Clone(n) : YAML::Node(); };
  // The scoring with every default spelled out: a change of eval's defaults changes the hash,
  // so runs scored the old way are re-run instead of mixed into new tables.
  YAML::Node scoring;
  ReadEvaluationOptions(evaluation, file, &scoring);
  std::vector<RunSpec> runs;
  for (const DatasetSpec& d : datasets) {
    for (const MethodSpec& m : methods) {
      for (std::uint64_t s : seeds) {
        RunSpec r{experiment, d, m, s, metrics, clone(scoring)};
        // reset(), not `=`: assigning to a copied YAML::Node writes through to the node it
        // shares with d and m (yaml-cpp's set_ref), so every run would still share one tree.
        r.dataset.overrides.reset(clone(d.overrides));
        r.method.options.reset(clone(m.options));
        r.method.semantics.reset(clone(m.semantics));
        r.method.segmentation.reset(clone(m.segmentation));
        runs.push_back(std::move(r));
      }
    }
  }
  return runs;
}


namespace {

// One table.metrics entry: a standard column's header name, or a map naming any metrics.json
// number by its JSON pointer.
MetricColumnSpec ParseTableColumn(const YAML::Node& entry, const fs::path& file) {
  if (entry.IsScalar()) {
    const std::string name = entry.as<std::string>();
    for (const MetricColumnSpec& spec : DefaultTableColumns()) {
      if (spec.column.name == name) return spec;
    }
    std::string known;
    for (const std::string& n : TableColumnNames()) known += (known.empty() ? "" : ", ") + n;
    Fail(file, entry, "table.metrics: unknown column '" + name + "' (known: " + known +
                          "; or a map {name, pointer, unit, scale, better, decimals})");
  }
  if (!entry.IsMap()) Fail(file, entry, "table.metrics entries are column names or maps");
  CheckYamlKeys(entry, {"name", "pointer", "unit", "scale", "better", "decimals"}, file, "table.metrics[].");
  if (!entry["name"] || !entry["pointer"]) Fail(file, entry, "table.metrics: a column map needs name and pointer");
  MetricColumnSpec spec;
  spec.column.name = As<std::string>(entry["name"], file, "table.metrics[].name");
  spec.json_pointer = As<std::string>(entry["pointer"], file, "table.metrics[].pointer");
  if (spec.json_pointer.empty() || spec.json_pointer[0] != '/') {
    Fail(file, entry["pointer"], "table.metrics[].pointer must be a JSON pointer such as /geometry/accuracy_m/mean");
  }
  if (entry["unit"]) spec.column.unit = As<std::string>(entry["unit"], file, "table.metrics[].unit");
  if (entry["scale"]) spec.scale = As<double>(entry["scale"], file, "table.metrics[].scale");
  if (!(spec.scale > 0.0) || !std::isfinite(spec.scale)) {
    Fail(file, entry["scale"], "table.metrics[].scale must be finite and > 0");
  }
  if (!entry["better"]) Fail(file, entry, "table.metrics: a column map needs better: higher or lower");
  if (entry["decimals"]) spec.column.decimals = As<int>(entry["decimals"], file, "table.metrics[].decimals");
  if (spec.column.decimals < 0 || spec.column.decimals > 12) {
    Fail(file, entry["decimals"], "table.metrics[].decimals must be in [0, 12]");
  }
  const std::string better = As<std::string>(entry["better"], file, "table.metrics[].better");
  if (better != "higher" && better != "lower") Fail(file, entry["better"], "table.metrics[].better must be higher or lower");
  spec.column.direction = better == "higher" ? MetricDirection::kHigherIsBetter : MetricDirection::kLowerIsBetter;
  return spec;
}

}  // namespace

namespace {

ExperimentConfig ParseExperimentConfig(const fs::path& file_in,
                                       const std::vector<std::string>& known_mappers) {
  const fs::path file = fs::absolute(file_in).lexically_normal();
  std::set<fs::path> visiting;
  const YAML::Node root = LoadWithIncludes(file, &visiting);
  CheckYamlKeys(root, {"experiment", "definitions", "datasets", "methods", "seeds", "repeats", "metrics", "evaluation", "table", "limits"},
            file, "");
  ExperimentConfig c;
  c.file = file;
  c.limits = LimitsWithBlock(root["limits"], file);
  if (!root["experiment"]) Fail(file, root, "experiment (the experiment's name) is required");
  c.experiment = CheckedName(As<std::string>(root["experiment"], file, "experiment"), file,
                             root["experiment"], "experiment");
  c.datasets = ParseDatasets(root["datasets"], file, c.limits);
  c.methods = ParseMethods(root["methods"], file, known_mappers, c.limits);

  if (root["seeds"] && root["repeats"]) Fail(file, root["repeats"], "give seeds or repeats, not both");
  if (root["seeds"]) {
    if (!root["seeds"].IsSequence() || root["seeds"].size() == 0) {
      Fail(file, root["seeds"], "seeds must be a non-empty list");
    }
    if (root["seeds"].size() > c.limits.max_runs) {
      Fail(file, root["seeds"], std::to_string(root["seeds"].size()) + " seeds: more runs than " +
                                    LimitHint("max_runs", c.limits));
    }
    for (const auto& s : root["seeds"]) c.seeds.push_back(As<std::uint64_t>(s, file, "seeds[]"));
  } else {
    const int repeats = root["repeats"] ? As<int>(root["repeats"], file, "repeats") : 1;
    if (repeats < 1) Fail(file, root["repeats"], "repeats must be ≥ 1");
    if (static_cast<std::size_t>(repeats) > c.limits.max_runs) {
      Fail(file, root["repeats"], "repeats: " + std::to_string(repeats) + " seeds: more runs than " +
                                      LimitHint("max_runs", c.limits));
    }
    for (int s = 1; s <= repeats; ++s) c.seeds.push_back(static_cast<std::uint64_t>(s));
  }
  if (std::set<std::uint64_t>(c.seeds.begin(), c.seeds.end()).size() != c.seeds.size()) {
    Fail(file, root["seeds"], "seeds must be distinct");
  }
  {
    // The whole matrix, before anything is built from it.
    const double runs = static_cast<double>(c.datasets.size()) * static_cast<double>(c.methods.size()) *
                        static_cast<double>(c.seeds.size());
    if (runs > static_cast<double>(c.limits.max_runs)) {
      throw InputError(file.string() + ": the matrix has " + std::to_string(c.datasets.size()) +
                       " datasets × " + std::to_string(c.methods.size()) + " methods × " +
                       std::to_string(c.seeds.size()) + " seeds = " +
                       std::to_string(static_cast<unsigned long long>(runs)) + " runs (" +
                       LimitHint("max_runs", c.limits) + ")");
    }
  }

  if (root["metrics"]) {
    if (!root["metrics"].IsSequence()) Fail(file, root["metrics"], "metrics must be a list");
    for (const auto& m : root["metrics"]) {
      const std::string g = As<std::string>(m, file, "metrics[]");
      const auto& known = KnownMetricGroups();
      if (std::find(known.begin(), known.end(), g) == known.end()) {
        std::string list;
        for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
        Fail(file, m, "unknown metric '" + g + "' (known: " + list + ")");
      }
      c.metrics.push_back(g);
    }
  } else {
    c.metrics = KnownMetricGroups();
  }

  if (const YAML::Node e = root["evaluation"]) {
    ReadEvaluationOptions(e, file);  // errors now, with lines, not in every run
    c.evaluation = YAML::Clone(e);
  }

  if (const YAML::Node t = root["table"]) {
    CheckYamlKeys(t, {"rows", "metrics"}, file, "table.");
    if (t["rows"]) {
      c.table.rows = As<std::string>(t["rows"], file, "table.rows");
      if (c.table.rows != "method" && c.table.rows != "dataset/method") {
        Fail(file, t["rows"], "table.rows must be 'method' or 'dataset/method'");
      }
    }
    if (const YAML::Node m = t["metrics"]) {
      if (!m.IsSequence()) Fail(file, m, "table.metrics must be a list");
      for (std::size_t i = 0; i < m.size(); ++i) c.table.columns.push_back(ParseTableColumn(m[i], file));
    }
  }

  std::set<std::string> names;
  for (const auto& d : c.datasets) {
    if (!names.insert("d/" + d.name).second) {
      throw InputError(file.string() + ": two datasets are both named '" + d.name + "'");
    }
  }
  for (const auto& m : c.methods) {
    if (!names.insert("m/" + m.name).second) {
      throw InputError(file.string() + ": two methods are both named '" + m.name +
                       "' (give each a distinct name)");
    }
  }
  return c;
}

}  // namespace

ExperimentConfig LoadExperimentConfig(const fs::path& file_in,
                                      const std::vector<std::string>& known_mappers) {
  try {
    return ParseExperimentConfig(file_in, known_mappers);
  } catch (const fs::filesystem_error& e) {
    // A path the file system refuses (a name too long, a loop of links) in a config or one of
    // its includes: the config's error, not an unexplained end (found by fuzzing).
    throw InputError(file_in.string() + ": " + QuoteBytes(e.path1().string()) + ": " +
                     e.code().message());
  }
}

}  // namespace reefmap
