#include "reefmap/experiments/config_dir.h"

#include <cstdlib>

namespace reefmap {

std::filesystem::path ExperimentConfigDir() {
  if (const char* env = std::getenv("REEFMAP_EXPERIMENT_DIR"); env != nullptr && *env != '\0') {
    return env;
  }
  return REEFMAP_EXPERIMENT_CONFIG_DIR;
}

}  // namespace reefmap
