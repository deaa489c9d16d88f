#include "reefmap/experiments/command_line_config.h"

#include <type_traits>

#include "reefmap/core/status.h"
#include "reefmap/datasets/io/yaml_load.h"
#include "reefmap/experiments/evaluation_options.h"
#include "reefmap/experiments/experiment_config.h"

namespace reefmap {

YAML::Node ReadMethodBlock(const std::string& config_file, const std::vector<std::string>& sets) {
  YAML::Node block(YAML::NodeType::Map);
  if (!config_file.empty()) {
    block = LoadYamlFileStrict(config_file);
    if (block.IsNull()) block = YAML::Node(YAML::NodeType::Map);
    if (!block.IsMap()) throw InputError(config_file + ": expected a mapping with options/semantics");
    CheckYamlKeys(block, {"options", "semantics", "segmentation"}, config_file, "");
  }
  for (const std::string& kv : sets) {
    const auto eq = kv.find('=');
    if (eq == std::string::npos || eq == 0) {
      throw InputError("--set '" + kv + "': expected key=value (e.g. options.voxel_size_m=0.02)");
    }
    const std::string key = kv.substr(0, eq);
    if (key.rfind("options.", 0) != 0 && key.rfind("semantics.", 0) != 0 &&
        key.rfind("segmentation.", 0) != 0) {
      throw InputError("--set '" + kv + "': key must start with options., semantics. or segmentation.");
    }
    SetDotted(block, key, ParseYamlStrict(kv.substr(eq + 1), "--set " + key));
  }
  return block;
}

YAML::Node ReadSpecOverrides(const std::vector<std::string>& sets) {
  YAML::Node overrides(YAML::NodeType::Map);
  for (const std::string& s : sets) {
    const auto eq = s.find('=');
    if (eq == std::string::npos || eq == 0) {
      throw InputError("--set '" + s + "' must have the form key=value (e.g. depth_noise.preset=none)");
    }
    overrides[s.substr(0, eq)] = ParseYamlStrict(s.substr(eq + 1), "--set '" + s + "'");
  }
  return overrides;
}

const std::vector<std::string>& ScoredMetricGroups() {
  static const std::vector<std::string> kGroups = {"geometry", "semantics", "class_area", "trajectory"};
  return kGroups;
}

ScoringRequest ReadScoringRequest(const ScoringArgs& a) {
  ScoringRequest request;
  request.metrics = ScoredMetricGroups();
  request.seed = a.seed;
  if (!a.config.empty()) {
    YAML::Node root = LoadYamlFileStrict(a.config);
    request.evaluation_source = a.config;
    if (root.IsMap() && root["experiment"] && root["method"]) {  // a run's resolved config
      request.evaluation = root["evaluation"];
      // A scalar's value, or an error naming the file, line and key.
      const auto read = [&](const YAML::Node& node, const char* what, auto* value) {
        try {
          if (!node.IsScalar()) throw YAML::BadConversion(node.Mark());
          *value = node.as<std::remove_pointer_t<decltype(value)>>();
        } catch (const YAML::Exception&) {
          throw InputError(YamlWhere(a.config, node) + ": expected " + what);
        }
      };
      if (const YAML::Node m = root["metrics"]; m && m.IsSequence()) {
        request.metrics.clear();
        for (const auto& g : m) read(g, "metrics: a list of metric group names", &request.metrics.emplace_back());
      }
      if (!a.seed_given && root["seed"]) read(root["seed"], "seed: a non-negative integer", &request.seed);
    } else if (root.IsMap() && root["evaluation"]) {
      if (root.size() != 1) {
        throw InputError(a.config + ": expected an evaluation block, or only the key 'evaluation'");
      }
      request.evaluation = root["evaluation"];
    } else {
      request.evaluation = root;
    }
  }
  if (!a.metrics.empty()) request.metrics = a.metrics;
  if (!a.alignment.empty()) {
    YAML::Node block = request.evaluation && request.evaluation.IsMap() ? YAML::Clone(request.evaluation)
                                                                        : YAML::Node(YAML::NodeType::Map);
    block["trajectory"]["alignment"] = a.alignment;
    request.evaluation = block;
  }
  YAML::Node resolved;
  ReadEvaluationOptions(request.evaluation, request.evaluation_source, &resolved);  // errors now
  request.evaluation = resolved;
  return request;
}

}  // namespace reefmap
