#pragma once
// Removal of unstable surfels, once window_keyframes keyframes have passed since a surfel's
// creation and it has fewer than min_observations fused observations (S_t). Two rules decide
// which of those go:
//   rarely_seen   every one of them (Wang et al. 2019: N = 3 observations within M = 5
//                 keyframes, kept as the preset Wang2019()). It also removes correct surface that
//                 the camera saw only once or twice, e.g. a reef survey's single pass over a
//                 patch, so completeness falls with the view count rather than with noise.
//   contradicted  only those that the measurements contradicted at least min_contradictions
//                 times (Surfel::contradictions: in view and not occluded, yet in front of the
//                 measured surface or at odds with its normal). A surfel nobody saw again is
//                 kept; one that later views disagree with goes. Free-space violations beyond
//                 the fusion's free-space band are handled by SurfelFusionOptions::free_space.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

#include "reefmap/core/status.h"
#include "reefmap/core/surfel/surfel_map.h"

namespace reefmap {

enum class PruningRule {
  kRarelySeen,    // "rarely_seen"
  kContradicted,  // "contradicted"
};
std::string ToString(PruningRule rule);
std::optional<PruningRule> ParsePruningRule(const std::string& name);

struct SurfelPruningOptions {
  PruningRule rule = PruningRule::kContradicted;
  std::uint32_t min_observations = 3;    // N: a surfel needs at least this count (S_t) …
  std::uint32_t window_keyframes = 5;    // M: … once this many keyframes passed since its creation
  std::uint32_t min_contradictions = 2;  // kContradicted: … unless fewer views contradicted it

  // Wang et al. 2019's rule and constants (the thesis follows that paper's pipeline).
  static SurfelPruningOptions Wang2019();

  Status Validate() const;

  bool IsUnstable(const Surfel& s, KeyframeId current_keyframe) const {
    if (s.count >= min_observations || current_keyframe < s.created_keyframe ||
        current_keyframe - s.created_keyframe < window_keyframes) {
      return false;
    }
    return rule == PruningRule::kRarelySeen || s.contradictions >= min_contradictions;
  }
};

// Frees the unstable active surfels; cost O(active surfels). Returns the number freed.
std::size_t PruneUnstableActiveSurfels(KeyframeId current_keyframe,
                                       const SurfelPruningOptions& options, SurfelMap* map);

// Frees the unstable surfels of the whole map (active and inactive), e.g. in Finish().
std::size_t PruneUnstableSurfels(KeyframeId current_keyframe, const SurfelPruningOptions& options,
                                 SurfelMap* map);

}  // namespace reefmap
