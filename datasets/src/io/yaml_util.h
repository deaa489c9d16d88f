#pragma once
// Typed field reads for the file formats in datasets/ (private to the module); loading, key
// checks and locations are yaml_load.h's.

#include <filesystem>
#include <string>

#include <yaml-cpp/yaml.h>

#include "reefmap/core/status.h"
#include "reefmap/datasets/io/yaml_load.h"

namespace reefmap::yaml_util {

// Required / optional typed fields; a wrong type names the field and line.
template <typename T>
T Get(const YAML::Node& map, const std::string& key, const std::filesystem::path& file,
      const std::string& context) {
  const YAML::Node node = map[key];
  if (!node) throw InputError(YamlWhere(file, map) + ": " + context + key + " is required");
  try {
    return node.as<T>();
  } catch (const YAML::Exception&) {
    throw InputError(YamlWhere(file, node) + ": " + context + key + " has the wrong type");
  }
}

template <typename T>
T GetOr(const YAML::Node& map, const std::string& key, const T& fallback,
        const std::filesystem::path& file, const std::string& context) {
  if (!map[key]) return fallback;
  return Get<T>(map, key, file, context);
}

}  // namespace reefmap::yaml_util
