#pragma once
// YAML input in one place: strict loading, key checks and "file:line" locations for every file
// reefmap reads, in datasets/ and experiments/ alike.
//
// Strict loading for every file reefmap reads (sequence.yaml, presets, experiment configs,
// scene specs, missions, class maps): one parse of the event stream checks, before any node
// tree is built or walked, that the file
//   - is well-formed YAML (else "file:line:column: malformed YAML (…)"),
//   - holds one document (a second `---` document is an error naming its line),
//   - has no duplicate key in any mapping (an error naming both lines),
//   - expands to at most CurrentResourceLimits().max_yaml_nodes nodes once every alias is
//     expanded (an error naming the line where the count passes the limit, the limit and how to
//     raise it): ten nested levels of ten aliases are 10^10 nodes for any code that walks them.

#include <cstddef>
#include <filesystem>
#include <set>
#include <string>

#include <yaml-cpp/yaml.h>

#include "reefmap/core/status.h"

namespace reefmap {

// Loads `file`; throws InputError naming the file (and line) on any problem above, or when
// the file is missing or unreadable.
YAML::Node LoadYamlFileStrict(const std::filesystem::path& file);

// The same checks on `text`; `name` stands for the file in messages.
YAML::Node ParseYamlStrict(const std::string& text, const std::string& name);

// Nodes of `text` once aliases are expanded (the count the limit applies to), counting stops
// just above `stop_after`. Throws InputError for malformed YAML.
std::size_t ExpandedYamlNodeCount(const std::string& text, std::size_t stop_after);

// "file:line" of `node` (1-based), or just the file when the node is undefined or has no mark
// (a node built in code rather than read).
std::string YamlWhere(const std::filesystem::path& file, const YAML::Node& node);

// Throws InputError "file:line: unknown key '<context><key>' (known: <every allowed key>)" for
// the first key of `map` outside `allowed`, and "file:line: <context> must be a mapping" when
// `map` is not a mapping. `context` is the dotted prefix of the block's keys ("camera.",
// "methods[surfel].options.", "" at the top level).
void CheckYamlKeys(const YAML::Node& map, const std::set<std::string>& allowed,
                   const std::filesystem::path& file, const std::string& context);

// Throws InputError "file:line: <context><message>" (the line of `node`) when `status` is an
// error.
void ThrowIfInvalid(const Status& status, const std::filesystem::path& file,
                    const YAML::Node& node, const std::string& context);

}  // namespace reefmap
