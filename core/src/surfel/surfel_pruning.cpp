#include "reefmap/core/surfel/surfel_pruning.h"

#include <vector>

namespace reefmap {

std::string ToString(PruningRule rule) {
  return rule == PruningRule::kRarelySeen ? "rarely_seen" : "contradicted";
}

std::optional<PruningRule> ParsePruningRule(const std::string& name) {
  if (name == "rarely_seen") return PruningRule::kRarelySeen;
  if (name == "contradicted") return PruningRule::kContradicted;
  return std::nullopt;
}

SurfelPruningOptions SurfelPruningOptions::Wang2019() {
  SurfelPruningOptions o;
  o.rule = PruningRule::kRarelySeen;
  o.min_observations = 3;
  o.window_keyframes = 5;
  return o;
}

Status SurfelPruningOptions::Validate() const {
  if (rule != PruningRule::kRarelySeen && rule != PruningRule::kContradicted) {
    return Status::Error("rule must be rarely_seen or contradicted");
  }
  if (min_observations < 1) return Status::Error("min_observations must be >= 1");
  if (min_contradictions < 1 || min_contradictions > 255) {
    return Status::Error("min_contradictions must be in 1..255 (the per-surfel count saturates at 255)");
  }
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
