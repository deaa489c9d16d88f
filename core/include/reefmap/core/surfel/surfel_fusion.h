#pragma once
// Surfel fusion (thesis eq. 4.3) and initialisation of new surfels from unmatched superpixels.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "reefmap/core/geometry/se3.h"
#include "reefmap/core/superpixel/superpixel.h"
#include "reefmap/core/surfel/association.h"
#include "reefmap/core/surfel/surfel_fusion_options.h"
#include "reefmap/core/surfel/surfel_map.h"

namespace reefmap {

// One surfel updated or created from one superpixel in the current frame: what per-surfel state
// kept in parallel arrays (e.g. semantics, from the superpixel's pixels) needs to follow fusion.
struct SurfelObservation {
  SurfelSlot slot = 0;
  std::int32_t superpixel = -1;  // index into SuperpixelImage::superpixels
  bool created = false;          // true: new surfel (InitialiseSurfels), false: fused (eq. 4.3)
};

struct FusionCounts {
  std::size_t fused = 0;               // surfels updated by eq. 4.3
  std::size_t removed_free_space = 0;  // freed as free-space violations
  std::size_t down_weighted = 0;       // down-weighted as free-space violations
};

// Fuses every matched active surfel with its superpixel by eq. 4.3: weighted mean of position
// and normal (normal re-normalised), S_w += S_w^n, S_t += 1, S_r = min, colour and keyframe from
// the new observation (the surfel is re-attached to `keyframe`). Then applies the free-space
// policy. `association` must come from AssociateSurfels on the same map, image and pose.
// Appends the fused (slot, superpixel) pairs to `observations` when it is not null.
FusionCounts FuseAssociatedSurfels(const SurfelAssociation& association,
                                   const SuperpixelImage& image, const SE3d& T_W_C,
                                   KeyframeId keyframe, const SurfelFusionOptions& options,
                                   SurfelMap* map,
                                   std::vector<SurfelObservation>* observations = nullptr);

// Creates one surfel (count 1, weight S_w^n) per usable superpixel that no surfel matched.
// Returns the number created; appends them to `observations` when it is not null.
std::size_t InitialiseSurfels(const SurfelAssociation& association, const SuperpixelImage& image,
                              const SE3d& T_W_C, KeyframeId keyframe,
                              const SurfelFusionOptions& options, SurfelMap* map,
                              std::vector<SurfelObservation>* observations = nullptr);

}  // namespace reefmap
