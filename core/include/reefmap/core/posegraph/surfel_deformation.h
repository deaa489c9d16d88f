#pragma once
// Moves surfels with their keyframes after pose-graph optimisation: a surfel attached to keyframe
// k is transformed by T_W_K_new[k] · T_W_K_old[k]⁻¹ (position and normal).

#include <cstddef>
#include <vector>

#include "reefmap/core/geometry/se3.h"
#include "reefmap/core/surfel/surfel_map.h"

namespace reefmap {

// Applies the per-keyframe correction to every live surfel (active and inactive). Both vectors
// are indexed by keyframe id and have the same size; surfels of keyframes beyond it stay put.
// Returns the number of surfels moved.
std::size_t DeformSurfels(const std::vector<SE3d>& T_W_K_old, const std::vector<SE3d>& T_W_K_new,
                          SurfelMap* map);

}  // namespace reefmap
