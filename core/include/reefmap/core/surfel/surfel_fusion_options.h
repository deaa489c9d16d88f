#pragma once
// Thresholds of surfel data association and fusion (thesis §4.3.1, eq. 4.3; Wang et al. 2019).

#include <optional>
#include <string>

#include "reefmap/core/status.h"
#include "reefmap/core/enum_names.h"

namespace reefmap {

// Weight S_w^n of a new observation in eq. 4.3.
enum class FusionWeight {
  kInverseSquareDepth,  // "inverse_square_depth": min(1/z², 1), Wang et al. 2019
  kUnit,                // "unit": 1, a plain running mean
};
template <>
struct EnumNames<FusionWeight> {
  static constexpr const char* kWhat = "fusion weight";
  static constexpr EnumNameEntry<FusionWeight> kTable[] = {
      {FusionWeight::kInverseSquareDepth, "inverse_square_depth"},
      {FusionWeight::kUnit, "unit"},
  };
};

// What happens to a surfel seen far in front of the measured surface (the camera sees through it).
enum class FreeSpacePolicy {
  kRemove,      // "remove": the surfel is freed
  kDownWeight,  // "down_weight": its weight is multiplied by free_space_down_weight_factor
  kIgnore,      // "ignore": no free-space reasoning
};
template <>
struct EnumNames<FreeSpacePolicy> {
  static constexpr const char* kWhat = "free-space policy";
  static constexpr EnumNameEntry<FreeSpacePolicy> kTable[] = {
      {FreeSpacePolicy::kRemove, "remove"},
      {FreeSpacePolicy::kDownWeight, "down_weight"},
      {FreeSpacePolicy::kIgnore, "ignore"},
  };
};

struct SurfelFusionOptions {
  float min_depth_m = 0.1f;   // superpixels and surfels nearer than this are ignored
  float max_depth_m = 10.0f;  // superpixels and surfels farther than this are ignored
  // Depth gate: |z_surfel − z_measured| ≤ max(min_depth_tolerance_m,
  // disparity_error_px · z² / (baseline_m · |fx|)), the depth error of a one-pixel disparity
  // error of a stereo / structured-light sensor.
  float disparity_error_px = 1.0f;      // assumed disparity error, pixels
  float baseline_m = 0.075f;            // sensor baseline, metres (Kinect-like)
  float min_depth_tolerance_m = 0.02f;  // floor of the depth gate, metres
  // Normal gate: the largest angle between a surfel's normal and an observation's that still
  // fuses (the thesis asks only for a "similar" normal). 60 degrees, measured by
  // experiments/configs/ablation_fusion.yaml: at 30 the normals of superpixels fitted to noisy
  // depth (Kinect, ZED 2 at reef range) wander past the gate and most surfels are never fused;
  // 89 gains more on exact poses but fuses drifted views on drifting ones (drift.yaml).
  float max_normal_angle_deg = 60.0f;
  FusionWeight weight = FusionWeight::kInverseSquareDepth;  // S_w^n of eq. 4.3
  FreeSpacePolicy free_space = FreeSpacePolicy::kRemove;
  // A surfel is a free-space violation when it lies more than this many depth-gate tolerances
  // in front of the measured surface at its pixel.
  float free_space_tolerance_factor = 3.0f;
  float free_space_down_weight_factor = 0.5f;  // weight multiplier for kDownWeight, in (0, 1)

  Status Validate() const;

  // Depth-gate tolerance at z-depth z for focal length |fx| = focal_px.
  float DepthTolerance(float z_m, float focal_px) const {
    const float t = disparity_error_px * z_m * z_m / (baseline_m * focal_px);
    return t > min_depth_tolerance_m ? t : min_depth_tolerance_m;
  }
  // S_w^n of eq. 4.3 for an observation at z-depth z.
  float ObservationWeight(float z_m) const {
    if (weight == FusionWeight::kUnit) return 1.0f;
    const float w = 1.0f / (z_m * z_m);
    return w < 1.0f ? w : 1.0f;
  }
};

}  // namespace reefmap
