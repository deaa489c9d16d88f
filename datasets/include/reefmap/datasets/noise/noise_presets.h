#pragma once
// Depth-sensor noise presets shipped in third_party_configs/noise/*.yaml (kinect_v1,
// realsense_d435, zed2_stereo, icl_nuim). Each key is a DepthNoiseOptions field; omitted keys
// keep their defaults.

#include <string>

#include "reefmap/datasets/noise/depth_noise.h"

namespace reefmap {

// `name_or_file` is a YAML file or a preset name under third_party_configs/noise/. Throws
// InputError naming the file, line and key for an unknown key, a wrong type, an unknown model or
// an invalid value.
DepthNoiseOptions LoadDepthNoisePreset(const std::string& name_or_file);

}  // namespace reefmap
