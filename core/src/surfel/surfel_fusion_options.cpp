#include "reefmap/core/surfel/surfel_fusion_options.h"

#include <cmath>

#include "reefmap/core/option_checks.h"

namespace reefmap {

Status SurfelFusionOptions::Validate() const {
  REEFMAP_RETURN_IF_ERROR(Positive(min_depth_m, "min_depth_m"));
  if (!(std::isfinite(max_depth_m) && max_depth_m > min_depth_m)) {
    return Status::Error("max_depth_m must be finite and > min_depth_m");
  }
  REEFMAP_RETURN_IF_ERROR(Positive(disparity_error_px, "disparity_error_px"));
  REEFMAP_RETURN_IF_ERROR(Positive(baseline_m, "baseline_m"));
  REEFMAP_RETURN_IF_ERROR(NonNegative(min_depth_tolerance_m, "min_depth_tolerance_m"));
  if (!(max_normal_angle_deg > 0.0f && max_normal_angle_deg <= 180.0f)) {
    return Status::Error("max_normal_angle_deg must be in (0, 180]");
  }
  if (!(free_space_tolerance_factor >= 1.0f && std::isfinite(free_space_tolerance_factor))) {
    return Status::Error("free_space_tolerance_factor must be >= 1");
  }
  if (!(free_space_down_weight_factor > 0.0f && free_space_down_weight_factor < 1.0f)) {
    return Status::Error("free_space_down_weight_factor must be in (0, 1)");
  }
  return Status::Ok();
}

}  // namespace reefmap
