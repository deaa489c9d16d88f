#pragma once
// Options of the OctoMap baseline (Hornung et al. 2013): probabilistic occupancy in an octree,
// updated by ray casting each frame's point cloud.

#include "reefmap/core/semantics/semantic_options.h"
#include "reefmap/core/status.h"

namespace reefmap {

struct OctoMapMapperOptions {
  double resolution_m = 0.05;  // edge of a leaf voxel (octree depth 16)
  // Rays are cut at this range: the first max_range_m are marked free and no endpoint is
  // inserted (OctoMap's maxrange). (0, 1000] m.
  double max_range_m = 5.0;
  double min_depth_m = 0.1;    // depths below are ignored (sensor minimum range)
  int pixel_stride = 1;        // every n-th pixel in u and v becomes a ray
  // Discretised update (insertPointCloud's `discretize`): one ray per endpoint voxel instead of
  // per point — much faster for dense depth images, same map up to sub-voxel ray differences.
  bool discretize = true;
  // Inverse sensor model and clamping of OctoMap's defaults (octomap_server).
  double prob_hit = 0.7;             // p(occupied | endpoint), in (0.5, 1)
  double prob_miss = 0.4;            // p(occupied | traversed), in (0, 0.5)
  double clamping_min = 0.1192;      // lower occupancy clamp, in (0, occupancy_threshold)
  double clamping_max = 0.971;       // upper occupancy clamp, in (occupancy_threshold, 1)
  double occupancy_threshold = 0.5;  // a voxel is occupied above this probability
  SemanticOptions semantics;         // per-voxel label fusion of endpoint pixels (thesis §4.4)

  // Checks every field; the message names it.
  Status Validate() const;
};

}  // namespace reefmap
