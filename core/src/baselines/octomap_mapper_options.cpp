#include "reefmap/core/baselines/octomap_mapper_options.h"

#include <cmath>
#include <string>

namespace reefmap {

Status OctoMapMapperOptions::Validate() const {
  if (!(resolution_m > 0.0) || !std::isfinite(resolution_m)) {
    return Status::Error("resolution_m must be > 0, got " + std::to_string(resolution_m));
  }
  if (!(max_range_m > 0.0 && max_range_m <= 1000.0)) {
    return Status::Error("max_range_m must be in (0, 1000] m, got " + std::to_string(max_range_m));
  }
  if (!(min_depth_m >= 0.0 && min_depth_m < max_range_m)) {
    return Status::Error("min_depth_m must be in [0, max_range_m), got " +
                         std::to_string(min_depth_m));
  }
  if (pixel_stride < 1) {
    return Status::Error("pixel_stride must be ≥ 1, got " + std::to_string(pixel_stride));
  }
  if (!(prob_hit > 0.5 && prob_hit < 1.0)) {
    return Status::Error("prob_hit must be in (0.5, 1), got " + std::to_string(prob_hit));
  }
  if (!(prob_miss > 0.0 && prob_miss < 0.5)) {
    return Status::Error("prob_miss must be in (0, 0.5), got " + std::to_string(prob_miss));
  }
  if (!(occupancy_threshold > 0.0 && occupancy_threshold < 1.0)) {
    return Status::Error("occupancy_threshold must be in (0, 1), got " +
                         std::to_string(occupancy_threshold));
  }
  if (!(clamping_min > 0.0 && clamping_min < occupancy_threshold)) {
    return Status::Error("clamping_min must be in (0, occupancy_threshold), got " +
                         std::to_string(clamping_min));
  }
  if (!(clamping_max > occupancy_threshold && clamping_max < 1.0)) {
    return Status::Error("clamping_max must be in (occupancy_threshold, 1), got " +
                         std::to_string(clamping_max));
  }
  return semantics.Validate().WithContext("semantics.");
}

}  // namespace reefmap
