#pragma once
#include <filesystem>

namespace reefmap {
// $REEFMAP_EXPERIMENT_DIR if set, else the source tree's experiments/configs/.
std::filesystem::path ExperimentConfigDir();
}  // namespace reefmap
