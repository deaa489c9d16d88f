#include "reefmap/datasets/config_dir.h"

#include <cstdlib>

#include "reefmap/core/status.h"

namespace reefmap {

std::filesystem::path ThirdPartyConfigDir() {
  if (const char* env = std::getenv("REEFMAP_CONFIG_DIR"); env != nullptr && *env != '\0') {
    return env;
  }
  return REEFMAP_THIRD_PARTY_CONFIG_DIR;
}

std::filesystem::path ResolvePreset(const std::string& category, const std::string& name) {
  const std::filesystem::path direct(name);
  if (std::filesystem::is_regular_file(direct)) return direct;
  const std::filesystem::path preset = ThirdPartyConfigDir() / category / (name + ".yaml");
  if (std::filesystem::is_regular_file(preset)) return preset;
  throw InputError("preset '" + name + "': neither a file nor " + preset.string());
}

}  // namespace reefmap
