#include "reefmap/core/surfel/surfel_map.h"

#include <algorithm>
#include <cassert>

namespace reefmap {
namespace {
const std::vector<SurfelSlot> kNoSlots;
}  // namespace

SurfelSlot SurfelMap::Allocate(const Surfel& surfel) {
  assert(surfel.keyframe != kNoKeyframe);
  SurfelSlot slot;
  if (!free_.empty()) {
    slot = free_.back();
    free_.pop_back();
    surfels_[slot] = surfel;
  } else {
    slot = static_cast<SurfelSlot>(surfels_.size());
    surfels_.push_back(surfel);
    state_.push_back(kFree);
    list_index_.push_back(0);
  }
  state_[slot] = kActive;
  AppendToList(slot, &active_);
  for (SlotObserver* o : observers_) o->OnAllocate(slot);
  return slot;
}

void SurfelMap::Free(SurfelSlot slot) {
  assert(IsLive(slot));
  if (state_[slot] == kActive) {
    RemoveFromList(slot, &active_);
  } else {
    RemoveFromList(slot, &InactiveList(surfels_[slot].keyframe));
  }
  state_[slot] = kFree;
  free_.push_back(slot);
  for (SlotObserver* o : observers_) o->OnFree(slot);
}

const std::vector<SurfelSlot>& SurfelMap::inactive_slots(KeyframeId keyframe) const {
  return keyframe < inactive_.size() ? inactive_[keyframe] : kNoSlots;
}

ActivationChange SurfelMap::UpdateActiveKeyframes(const std::vector<KeyframeId>& local_keyframes) {
  ActivationChange change;
  for (KeyframeId k : local_keyframes) {
    if (k >= is_local_.size()) is_local_.resize(k + 1, 0);
    is_local_[k] = 1;
  }
  const auto local = [&](KeyframeId k) { return k < is_local_.size() && is_local_[k] != 0; };
  // Move out first, iterating backwards so that swap-removal only touches visited entries.
  for (std::size_t i = active_.size(); i-- > 0;) {
    const SurfelSlot slot = active_[i];
    const KeyframeId k = surfels_[slot].keyframe;
    if (local(k)) continue;
    RemoveFromList(slot, &active_);
    state_[slot] = kInactive;
    AppendToList(slot, &InactiveList(k));
    ++change.deactivated;
  }
  for (KeyframeId k : local_keyframes) {
    is_local_[k] = 0;
    if (k >= inactive_.size()) continue;
    for (SurfelSlot slot : inactive_[k]) {
      state_[slot] = kActive;
      AppendToList(slot, &active_);
      ++change.reactivated;
    }
    inactive_[k].clear();
  }
  return change;
}

void SurfelMap::AddObserver(SlotObserver* observer) { observers_.push_back(observer); }

void SurfelMap::RemoveObserver(SlotObserver* observer) {
  observers_.erase(std::remove(observers_.begin(), observers_.end(), observer), observers_.end());
}

std::size_t SurfelMap::BytesPerSlot() {
  return sizeof(Surfel) + sizeof(State) + sizeof(std::uint32_t) + sizeof(SurfelSlot);
}

std::size_t SurfelMap::MemoryBytes() const {
  std::size_t bytes = surfels_.capacity() * sizeof(Surfel) + state_.capacity() * sizeof(State) +
                      list_index_.capacity() * sizeof(std::uint32_t) +
                      (free_.capacity() + active_.capacity()) * sizeof(SurfelSlot) +
                      inactive_.capacity() * sizeof(std::vector<SurfelSlot>);
  for (const auto& list : inactive_) bytes += list.capacity() * sizeof(SurfelSlot);
  return bytes;
}

void SurfelMap::RemoveFromList(SurfelSlot slot, std::vector<SurfelSlot>* list) {
  const std::uint32_t i = list_index_[slot];
  assert(i < list->size() && (*list)[i] == slot);
  const SurfelSlot last = list->back();
  (*list)[i] = last;
  list_index_[last] = i;
  list->pop_back();
}

void SurfelMap::AppendToList(SurfelSlot slot, std::vector<SurfelSlot>* list) {
  list_index_[slot] = static_cast<std::uint32_t>(list->size());
  list->push_back(slot);
}

std::vector<SurfelSlot>& SurfelMap::InactiveList(KeyframeId keyframe) {
  if (keyframe >= inactive_.size()) inactive_.resize(keyframe + 1);
  return inactive_[keyframe];
}

}  // namespace reefmap
