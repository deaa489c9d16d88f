#pragma once
// "file:line" of a YAML node and the matching validation error, shared by every config parser
// in experiments/ (experiment configs, scene specs, mission files, evaluation blocks).

#include <filesystem>
#include <string>

#include <yaml-cpp/yaml.h>

#include "reefmap/core/status.h"

namespace reefmap::yaml_where {

// "file:line" of `node` (1-based), or just the file when the node is null or has no mark.
inline std::string Where(const std::filesystem::path& file, const YAML::Node& node) {
  if (!node) return file.string();
  const YAML::Mark m = node.Mark();
  return m.line < 0 ? file.string() : file.string() + ":" + std::to_string(m.line + 1);
}

// Throws InputError "file:line: <context><message>" when `status` is an error.
inline void ThrowIfInvalid(const Status& status, const std::filesystem::path& file,
                           const YAML::Node& block, const std::string& context) {
  if (!status.ok()) throw InputError(Where(file, block) + ": " + context + status.message());
}

}  // namespace reefmap::yaml_where
