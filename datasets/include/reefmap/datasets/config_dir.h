#pragma once
// Location of the shipped presets (camera intrinsics, noise models, baseline defaults).

#include <filesystem>
#include <string>

namespace reefmap {

// $REEFMAP_CONFIG_DIR if set, else the source tree's third_party_configs/ fixed at build time.
std::filesystem::path ThirdPartyConfigDir();

// Resolves a preset reference: an existing file path is returned as is; otherwise `name` is
// looked up as <ThirdPartyConfigDir()>/<category>/<name>.yaml. Throws InputError naming both
// places when neither exists.
std::filesystem::path ResolvePreset(const std::string& category, const std::string& name);

}  // namespace reefmap
