#pragma once
// Data association of the active surfels with the superpixels of one frame (thesis §4.3.1):
// every active surfel is projected into the frame (frustum and depth-range tests) and matched to
// the superpixel covering its pixel if it passes the depth gate (disparity-error tolerance) and
// the normal gate. Surfels far in front of the measured surface are reported as free-space
// violations. Surfels a measurement contradicts (in view, at a usable superpixel, not behind the
// measured surface, yet unmatched) are listed as contradicted; free-space violations are among them.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "reefmap/core/geometry/pinhole_camera.h"
#include "reefmap/core/geometry/se3.h"
#include "reefmap/core/superpixel/superpixel.h"
#include "reefmap/core/surfel/surfel_fusion_options.h"
#include "reefmap/core/surfel/surfel_map.h"

namespace reefmap {

struct SurfelAssociation {
  // One entry per SurfelMap::active_slots() entry at association time: the matched superpixel
  // index, or −1. Valid until the map's active set changes.
  std::vector<std::int32_t> match;
  std::vector<std::uint8_t> superpixel_usable;    // per superpixel: IsUsableSuperpixel()
  std::vector<std::uint8_t> superpixel_matched;   // per superpixel: some surfel matched it
  std::vector<SurfelSlot> free_space_violations;  // empty when the policy is kIgnore
  std::vector<SurfelSlot> contradicted;           // in view, not occluded, failed a gate
  std::size_t num_in_view = 0;                    // active surfels inside frustum and depth range
  std::size_t num_matched = 0;                    // active surfels matched to a superpixel
  std::size_t num_usable_superpixels = 0;
  std::size_t num_matched_superpixels = 0;

  // Fraction of usable superpixels explained by the map (1 when there are none).
  double OverlapRatio() const {
    return num_usable_superpixels == 0
               ? 1.0
               : static_cast<double>(num_matched_superpixels) / num_usable_superpixels;
  }
};

// A superpixel that may be fused or turned into a surfel: valid, finite plane, unit normal,
// depth within [min_depth_m, max_depth_m] and a positive radius.
bool IsUsableSuperpixel(const Superpixel& superpixel, const SurfelFusionOptions& options);

// Associates map.active_slots() with `image` seen from camera pose T_W_C. `out` is reused
// between frames to avoid allocations. The surfels are projected on up to `num_threads` threads
// (0 = the calling thread's default, core/parallelism.h); the result does not depend on it.
void AssociateSurfels(const SurfelMap& map, const SuperpixelImage& image,
                      const PinholeCamera& camera, const SE3d& T_W_C,
                      const SurfelFusionOptions& options, SurfelAssociation* out,
                      int num_threads = 1);

}  // namespace reefmap
