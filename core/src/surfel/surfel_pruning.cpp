#include "reefmap/core/surfel/surfel_pruning.h"

#include <vector>

namespace reefmap {

Status SurfelPruningOptions::Validate() const {
  if (min_observations < 1) return Status::Error("min_observations must be >= 1");
  return Status::Ok();
}

std::size_t PruneUnstableActiveSurfels(KeyframeId current_keyframe,
                                       const SurfelPruningOptions& options, SurfelMap* map) {
  std::vector<SurfelSlot> doomed;
  for (SurfelSlot slot : map->active_slots()) {
    if (options.IsUnstable((*map)[slot], current_keyframe)) doomed.push_back(slot);
  }
  for (SurfelSlot slot : doomed) map->Free(slot);
  return doomed.size();
}

std::size_t PruneUnstableSurfels(KeyframeId current_keyframe, const SurfelPruningOptions& options,
                                 SurfelMap* map) {
  std::vector<SurfelSlot> doomed;
  map->ForEachLive([&](SurfelSlot slot, const Surfel& s) {
    if (options.IsUnstable(s, current_keyframe)) doomed.push_back(slot);
  });
  for (SurfelSlot slot : doomed) map->Free(slot);
  return doomed.size();
}

}  // namespace reefmap
