#pragma once
// Removal of unstable surfels: those seen fewer than N times within M keyframes of their creation
// are most likely noise or moving objects (Wang et al. 2019).

#include <cstddef>
#include <cstdint>

#include "reefmap/core/status.h"
#include "reefmap/core/surfel/surfel_map.h"

namespace reefmap {

struct SurfelPruningOptions {
  std::uint32_t min_observations = 3;  // N: a surfel needs at least this count (S_t) …
  std::uint32_t window_keyframes = 5;  // M: … once this many keyframes passed since its creation

  Status Validate() const;

  bool IsUnstable(const Surfel& s, KeyframeId current_keyframe) const {
    return s.count < min_observations && current_keyframe >= s.created_keyframe &&
           current_keyframe - s.created_keyframe >= window_keyframes;
  }
};

// Frees the unstable active surfels; cost O(active surfels). Returns the number freed.
std::size_t PruneUnstableActiveSurfels(KeyframeId current_keyframe,
                                       const SurfelPruningOptions& options, SurfelMap* map);

// Frees the unstable surfels of the whole map (active and inactive), e.g. in Finish().
std::size_t PruneUnstableSurfels(KeyframeId current_keyframe, const SurfelPruningOptions& options,
                                 SurfelMap* map);

}  // namespace reefmap
