#pragma once
// Small yaml-cpp helpers for the file formats in datasets/ (private to the module).

#include <filesystem>
#include <set>
#include <string>

#include <yaml-cpp/yaml.h>

#include "reefmap/core/status.h"

namespace reefmap::yaml_util {

// Loads a YAML file strictly (yaml_load.h): parse errors, a second document, duplicate keys and
// alias bombs become InputError naming file, line and column.
YAML::Node LoadFile(const std::filesystem::path& file);

// "file:line" of a node (line is 1-based), for error messages.
std::string Where(const std::filesystem::path& file, const YAML::Node& node);

// Throws when `map` has a key outside `allowed`, naming the key and its line.
void CheckKeys(const YAML::Node& map, const std::set<std::string>& allowed,
               const std::filesystem::path& file, const std::string& context);

// Required / optional typed fields; a wrong type names the field and line.
template <typename T>
T Get(const YAML::Node& map, const std::string& key, const std::filesystem::path& file,
      const std::string& context) {
  const YAML::Node node = map[key];
  if (!node) throw InputError(Where(file, map) + ": " + context + key + " is required");
  try {
    return node.as<T>();
  } catch (const YAML::Exception&) {
    throw InputError(Where(file, node) + ": " + context + key + " has the wrong type");
  }
}

template <typename T>
T GetOr(const YAML::Node& map, const std::string& key, const T& fallback,
        const std::filesystem::path& file, const std::string& context) {
  if (!map[key]) return fallback;
  return Get<T>(map, key, file, context);
}

}  // namespace reefmap::yaml_util
