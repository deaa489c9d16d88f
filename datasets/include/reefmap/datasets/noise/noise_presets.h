#pragma once
// Depth-sensor noise presets shipped in third_party_configs/noise/*.yaml (kinect_v1,
// realsense_d435, zed2_stereo, icl_nuim). Each key is a DepthNoiseOptions field; omitted keys
// keep their defaults.

#include <optional>
#include <string>
#include <vector>

#include "reefmap/datasets/noise/depth_noise.h"
#include "reefmap/datasets/noise/segmentation_noise.h"

namespace reefmap {

// `name_or_file` is a YAML file or a preset name under third_party_configs/noise/. Throws
// InputError naming the file, line and key for an unknown key, a wrong type, an unknown model or
// an invalid value.
DepthNoiseOptions LoadDepthNoisePreset(const std::string& name_or_file);

// Segmentation-noise presets, by name:
//   none      no noise (labels/ = gt_labels/)
//   cnn_like  errors like a CNN's on these scenes (per-frame mIoU about 0.6–0.8): confusion
//             between similar classes in patches that persist over frames, wandering
//             boundaries, and false blobs of a random class that live several frames and drift.
//             Its similar-class groups name the room's and the reef's classes.
// Returns nullopt for an unknown name.
std::optional<SegmentationNoiseOptions> SegmentationNoisePreset(const std::string& name);
std::vector<std::string> SegmentationNoisePresetNames();

}  // namespace reefmap
