#pragma once
// The resource limits (core/resource_limits.h) as configs and the command line name them:
//
//   reefmap run exp.yaml --limit max_runs=50000 --limit max_map_memory_gb=32
//   limits: {max_runs: 50000, max_map_memory_gb: 32}     # in an experiment config
//
// A limit given on the command line wins over the config's `limits:` block; the block wins over
// the default. max_yaml_nodes applies while a file is read, so only the command line raises it.

#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "reefmap/core/resource_limits.h"

namespace reefmap {

struct LimitName {
  const char* name;
  const char* what;  // one line: what it bounds
};
// Every limit, in a fixed order.
const std::vector<LimitName>& LimitNames();

// The value of limit `name` in `limits` as text (e.g. "8" for max_map_memory_gb).
std::string LimitValueText(const ResourceLimits& limits, const std::string& name);

// Applies "name=value"; throws InputError naming the setting for an unknown name or a bad value.
void ApplyLimitSetting(const std::string& setting, ResourceLimits* limits);

// For the CLI: applies every --limit setting to the process-wide limits and remembers which
// ones the command line gave (a config's limits: block leaves those alone).
void SetLimitsFromCommandLine(const std::vector<std::string>& settings);

// The process-wide limits with a config's `limits:` mapping applied (keys the command line gave
// are kept); errors name the file and line. A null block returns the process-wide limits.
ResourceLimits LimitsWithBlock(const YAML::Node& block, const std::filesystem::path& file);

// "… (limit NAME = VALUE; raise it with limits: {NAME: …} in the config or --limit NAME=…)",
// the tail of every limit error.
std::string LimitHint(const std::string& name, const ResourceLimits& limits, bool config_block = true);

}  // namespace reefmap
