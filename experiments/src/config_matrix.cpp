#include "reefmap/experiments/experiment_config.h"

#include <algorithm>
#include <cstdio>
#include <functional>
#include <map>

#include "reefmap/experiments/evaluation_options.h"
#include "reefmap/experiments/limits.h"
#include "experiment_config_internal.h"

// Sweeps (their axes, their product, the variants' copies), the run matrix of a config and what
// identifies a run: its resolved config, hash and folder.

namespace reefmap {
namespace fs = std::filesystem;

namespace {

std::string ScalarText(const YAML::Node& v) {
  return v.IsScalar() ? v.Scalar() : CanonicalYaml(v);
}

}  // namespace

namespace config_internal {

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

}  // namespace config_internal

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

bool NamesDataset(const std::string& name, const DatasetSpec& dataset) {
  // The entry's name (every variant of its sweep) or one expanded name. Not a prefix match:
  // entry names may contain '+' themselves (entries "room" and "room+dark").
  return dataset.name == name || dataset.entry == name;
}

bool MethodSpec::RunsOn(const DatasetSpec& dataset) const {
  return datasets.empty() ||
         std::any_of(datasets.begin(), datasets.end(),
                     [&](const std::string& name) { return NamesDataset(name, dataset); });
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
  // Seed by seed: a sweep stopped part way (a session's or a job's time limit) has the first
  // seeds of every dataset × method done, a table with every row, rather than every seed of
  // the first datasets only; shards (every N-th run) stay balanced across datasets too.
  std::vector<RunSpec> runs;
  for (std::uint64_t s : seeds) {
    for (const DatasetSpec& d : datasets) {
      for (const MethodSpec& m : methods) {
        if (!m.RunsOn(d)) continue;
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

}  // namespace reefmap
