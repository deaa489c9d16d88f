#include "reefmap/experiments/limits.h"

#include <cmath>
#include <mutex>
#include <sstream>

#include "reefmap/core/status.h"
#include "reefmap/datasets/io/yaml_load.h"

namespace reefmap {
namespace {

std::set<std::string>& CommandLineNames() {
  static std::set<std::string> names;
  return names;
}

bool IsKnown(const std::string& name) {
  for (const LimitName& l : LimitNames()) {
    if (name == l.name) return true;
  }
  return false;
}

std::string KnownList() {
  std::string list;
  for (const LimitName& l : LimitNames()) list += (list.empty() ? "" : ", ") + std::string(l.name);
  return list;
}

// Parses `text` as the value of limit `name` into `limits`; returns an error message or "".
std::string SetValue(const std::string& name, const std::string& text, ResourceLimits* limits) {
  std::istringstream in(text);
  if (name == "max_map_memory_gb") {
    double v = 0.0;
    if (!(in >> v) || !in.eof() || !(v > 0.0) || !std::isfinite(v)) return "must be a number > 0";
    limits->max_map_memory_gb = v;
    return "";
  }
  // Whole numbers; "1e6" is accepted when it is one.
  double v = 0.0;
  if (!(in >> v) || !in.eof() || !(v >= 1.0) || v > 1e15 || std::floor(v) != v) {
    return "must be a whole number ≥ 1";
  }
  const auto n = static_cast<std::size_t>(v);
  if (name == "max_runs") limits->max_runs = n;
  else if (name == "max_yaml_nodes") limits->max_yaml_nodes = n;
  else if (name == "max_generated_frames") limits->max_generated_frames = n;
  else if (name == "max_image_pixels") limits->max_image_pixels = n;
  return "";
}

}  // namespace

const std::vector<LimitName>& LimitNames() {
  static const std::vector<LimitName> kNames = {
      {"max_runs", "runs in one experiment matrix (datasets × methods × seeds, after sweeps)"},
      {"max_yaml_nodes", "nodes of one YAML file once its aliases are expanded"},
      {"max_map_memory_gb", "memory of one run's map: estimated before it starts, measured while it maps"},
      {"max_generated_frames", "frames of one generated or simulated sequence"},
      {"max_image_pixels", "width × height of a camera"},
  };
  return kNames;
}

std::string LimitValueText(const ResourceLimits& limits, const std::string& name) {
  std::ostringstream out;
  if (name == "max_runs") out << limits.max_runs;
  else if (name == "max_yaml_nodes") out << limits.max_yaml_nodes;
  else if (name == "max_map_memory_gb") out << limits.max_map_memory_gb;
  else if (name == "max_generated_frames") out << limits.max_generated_frames;
  else if (name == "max_image_pixels") out << limits.max_image_pixels;
  return out.str();
}

void ApplyLimitSetting(const std::string& setting, ResourceLimits* limits) {
  const auto eq = setting.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw InputError("--limit '" + setting + "': expected name=value (e.g. max_runs=50000)");
  }
  const std::string name = setting.substr(0, eq);
  if (!IsKnown(name)) {
    throw InputError("--limit '" + setting + "': unknown limit '" + name + "' (known: " + KnownList() + ")");
  }
  const std::string error = SetValue(name, setting.substr(eq + 1), limits);
  if (!error.empty()) throw InputError("--limit '" + setting + "': " + name + " " + error);
}

void SetLimitsFromCommandLine(const std::vector<std::string>& settings) {
  ResourceLimits limits = CurrentResourceLimits();
  for (const std::string& s : settings) {
    ApplyLimitSetting(s, &limits);
    CommandLineNames().insert(s.substr(0, s.find('=')));
  }
  SetResourceLimits(limits);
}

ResourceLimits LimitsWithBlock(const YAML::Node& block, const std::filesystem::path& file) {
  ResourceLimits limits = CurrentResourceLimits();
  if (!block || block.IsNull()) return limits;
  if (!block.IsMap()) {
    throw InputError(YamlWhere(file, block) + ": limits must be a mapping (known: " + KnownList() + ")");
  }
  std::set<std::string> known;
  for (const LimitName& l : LimitNames()) known.insert(l.name);
  CheckYamlKeys(block, known, file, "limits.");
  for (const auto& kv : block) {
    const std::string name = kv.first.as<std::string>();
    if (name == "max_yaml_nodes") {
      throw InputError(YamlWhere(file, kv.first) +
                       ": limits.max_yaml_nodes applies while the file is read; raise it with "
                       "--limit max_yaml_nodes=N");
    }
    if (CommandLineNames().count(name) != 0) continue;
    const std::string error =
        SetValue(name, kv.second.IsScalar() ? kv.second.Scalar() : std::string("?"), &limits);
    if (!error.empty()) {
      throw InputError(YamlWhere(file, kv.second) + ": limits." + name + " " + error);
    }
  }
  return limits;
}

std::string LimitHint(const std::string& name, const ResourceLimits& limits, bool config_block) {
  std::string hint = "limit " + name + " = " + LimitValueText(limits, name) + "; raise it with ";
  if (config_block) hint += "limits: {" + name + ": …} in the config or ";
  return hint + "--limit " + name + "=…";
}

}  // namespace reefmap
