#pragma once
// Private to experiments/: the parsing helpers that the three parts of the experiment config
// reader share — experiment_config.cpp (loading, includes, the top-level keys), config_blocks.cpp
// (the datasets and methods lists) and config_matrix.cpp (sweeps and the run matrix).

#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "reefmap/core/resource_limits.h"
#include "reefmap/core/status.h"
#include "reefmap/datasets/io/yaml_load.h"
#include "reefmap/experiments/experiment_config.h"

namespace reefmap::config_internal {

// Throws InputError "file:line: <what>" (the line of `node`).
[[noreturn]] void Fail(const std::filesystem::path& file, const YAML::Node& node,
                       const std::string& what);

// node.as<T>(), or an error "<what> has the wrong type" at the node's line.
template <typename T>
T As(const YAML::Node& node, const std::filesystem::path& file, const std::string& what) {
  try {
    return node.as<T>();
  } catch (const YAML::Exception&) {
    Fail(file, node, what + " has the wrong type");
  }
}

// A path the config names: an absolute one as it is; a relative one beside the config, else in
// the shipped config folder (config_dir.h), else beside the config (missing: the caller says so).
std::filesystem::path ResolvePath(const std::string& path, const std::filesystem::path& config_file);

// A folder name for runs/<experiment>/<dataset>/<method>/: FolderSafe, and never ".", ".." or
// a hidden name (".cache", staging folders), nor longer than a file system takes.
std::string CheckedName(const std::string& text, const std::filesystem::path& file,
                        const YAML::Node& node, const std::string& what);

// One axis of a sweep: a dotted key and its values.
struct Axis {
  std::string key;
  std::vector<YAML::Node> values;
};

// The axes of a `sweep:` block (none when it is absent); `context` prefixes the keys in messages.
std::vector<Axis> ParseSweep(const YAML::Node& sweep, const std::filesystem::path& file,
                             const std::string& context);

// Cartesian product of the axes; calls `emit(suffix, assignments)` per combination.
void Expand(const std::vector<Axis>& axes,
            const std::function<void(const std::string&,
                                     const std::vector<std::pair<std::string, YAML::Node>>&)>& emit);

// A copy whose maps and lists are new, so that one variant's edits never reach another, and
// whose scalars are the parsed nodes themselves: they keep their lines for messages, which
// YAML::Clone drops.
YAML::Node DeepCopy(const YAML::Node& n);

// Variants of a sweep: the product of its axes' lengths, checked against max_runs before any
// variant is built.
std::size_t CheckedVariantCount(const std::vector<Axis>& axes, std::size_t existing,
                                const ResourceLimits& limits, const std::filesystem::path& file,
                                const YAML::Node& node, const std::string& context);

// The `datasets:` and `methods:` lists, expanded over their sweeps (config_blocks.cpp).
std::vector<DatasetSpec> ParseDatasets(const YAML::Node& list, const std::filesystem::path& file,
                                       const ResourceLimits& limits);
std::vector<MethodSpec> ParseMethods(const YAML::Node& list, const std::filesystem::path& file,
                                     const std::vector<std::string>& known_mappers,
                                     const ResourceLimits& limits);

}  // namespace reefmap::config_internal
