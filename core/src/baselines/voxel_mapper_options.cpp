#include "reefmap/core/baselines/voxel_mapper_options.h"

#include <cmath>
#include <string>

namespace reefmap {

Status VoxelMapperOptions::Validate() const {
  if (!(voxel_size_m > 0.0f) || !std::isfinite(voxel_size_m)) {
    return Status::Error("voxel_size_m must be > 0, got " + std::to_string(voxel_size_m));
  }
  if (!(truncation_distance_m >= voxel_size_m) || !std::isfinite(truncation_distance_m)) {
    return Status::Error("truncation_distance_m (" + std::to_string(truncation_distance_m) +
                         ") must be at least one voxel (voxel_size_m = " +
                         std::to_string(voxel_size_m) + ")");
  }
  if (!(max_weight > 0.0f)) {
    return Status::Error("max_weight must be > 0, got " + std::to_string(max_weight));
  }
  if (!(min_depth_m >= 0.0f)) {
    return Status::Error("min_depth_m must be ≥ 0, got " + std::to_string(min_depth_m));
  }
  if (!(max_depth_m > 0.0f && max_depth_m <= 1000.0f)) {
    return Status::Error("max_depth_m must be in (0, 1000] m, got " + std::to_string(max_depth_m));
  }
  if (!(max_depth_m > min_depth_m)) {
    return Status::Error("max_depth_m (" + std::to_string(max_depth_m) +
                         ") must exceed min_depth_m (" + std::to_string(min_depth_m) + ")");
  }
  if (allocation_pixel_stride < 1) {
    return Status::Error("allocation_pixel_stride must be ≥ 1, got " +
                         std::to_string(allocation_pixel_stride));
  }
  if (!(min_surface_weight >= 0.0f)) {
    return Status::Error("min_surface_weight must be ≥ 0, got " +
                         std::to_string(min_surface_weight));
  }
  if (!(semantic_band_voxels >= 0.0f)) {
    return Status::Error("semantic_band_voxels must be ≥ 0 (0: the truncation band), got " +
                         std::to_string(semantic_band_voxels));
  }
  return semantics.Validate().WithContext("semantics.");
}

}  // namespace reefmap
