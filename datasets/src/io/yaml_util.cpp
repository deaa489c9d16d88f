#include "io/yaml_util.h"

#include "reefmap/datasets/io/yaml_load.h"

namespace reefmap::yaml_util {

YAML::Node LoadFile(const std::filesystem::path& file) { return LoadYamlFileStrict(file); }

std::string Where(const std::filesystem::path& file, const YAML::Node& node) {
  const YAML::Mark mark = node.Mark();
  if (mark.line < 0) return file.string();
  return file.string() + ":" + std::to_string(mark.line + 1);
}

void CheckKeys(const YAML::Node& map, const std::set<std::string>& allowed,
               const std::filesystem::path& file, const std::string& context) {
  if (!map.IsMap()) throw InputError(Where(file, map) + ": " + context + " must be a mapping");
  for (const auto& kv : map) {
    const std::string key = kv.first.as<std::string>();
    if (allowed.count(key) == 0) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      throw InputError(Where(file, kv.first) + ": unknown key '" + context + key +
                       "' (allowed: " + list + ")");
    }
  }
}

}  // namespace reefmap::yaml_util
