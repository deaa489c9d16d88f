#pragma once
// Slot-indexed surfel storage with a free list and active / inactive sets.
//
// Parallel-array rule: every live surfel has a slot index that stays the same for its whole life,
// whatever happens to it (fusion, deformation, deactivation). Per-surfel state kept elsewhere
// (e.g. the semantic distribution) lives in an array indexed by slot, sized to capacity(), and
// is reset when a SlotObserver is told that a slot was allocated. Freed slots are reused (LIFO).
//
// Active set: the surfels attached to keyframes of the current local map; only these take part in
// association and fusion. Surfels of other keyframes sit in inactive lists attached to their
// keyframe and return to the active set when that keyframe re-enters the local map. Their data
// never moves in memory; only their membership changes, so moving costs O(surfels moved).

#include <cstddef>
#include <cstdint>
#include <vector>

#include "reefmap/core/surfel/surfel.h"

namespace reefmap {

using SurfelSlot = std::uint32_t;

// Notified when a slot starts or stops holding a surfel, so that parallel arrays can follow.
class SlotObserver {
 public:
  virtual ~SlotObserver() = default;
  virtual void OnAllocate(SurfelSlot slot) = 0;
  virtual void OnFree(SurfelSlot slot) = 0;
};

// Surfels moved by one UpdateActiveKeyframes() call.
struct ActivationChange {
  std::size_t deactivated = 0;  // active → inactive (keyframe left the local map)
  std::size_t reactivated = 0;  // inactive → active (keyframe re-entered)
};

class SurfelMap {
 public:
  // Stores `surfel` (which must be attached to a keyframe) in a free slot and makes it active.
  SurfelSlot Allocate(const Surfel& surfel);
  // Releases a live slot (active or inactive) for reuse.
  void Free(SurfelSlot slot);

  bool IsLive(SurfelSlot slot) const { return slot < state_.size() && state_[slot] != kFree; }
  bool IsActive(SurfelSlot slot) const { return slot < state_.size() && state_[slot] == kActive; }

  Surfel& operator[](SurfelSlot slot) { return surfels_[slot]; }
  const Surfel& operator[](SurfelSlot slot) const { return surfels_[slot]; }

  std::size_t size() const { return surfels_.size() - free_.size(); }  // live surfels
  std::size_t capacity() const { return surfels_.size(); }             // slots ever used
  bool empty() const { return size() == 0; }

  // Slots of active surfels, in no particular order; invalidated by Allocate/Free/Update.
  const std::vector<SurfelSlot>& active_slots() const { return active_; }
  // Slots of inactive surfels attached to `keyframe` (empty when none).
  const std::vector<SurfelSlot>& inactive_slots(KeyframeId keyframe) const;
  std::size_t num_inactive() const { return size() - active_.size(); }

  // Makes exactly the surfels attached to `local_keyframes` active. Cost is
  // O(active + reactivated surfels + local keyframes), independent of the size of the whole map.
  ActivationChange UpdateActiveKeyframes(const std::vector<KeyframeId>& local_keyframes);

  // Calls f(slot, surfel) for every live surfel (active and inactive), in slot order.
  template <typename F>
  void ForEachLive(F&& f) {
    for (SurfelSlot s = 0; s < surfels_.size(); ++s) {
      if (state_[s] != kFree) f(s, surfels_[s]);
    }
  }
  template <typename F>
  void ForEachLive(F&& f) const {
    for (SurfelSlot s = 0; s < surfels_.size(); ++s) {
      if (state_[s] != kFree) f(s, surfels_[s]);
    }
  }

  // Not owned; must outlive the map or be removed first.
  void AddObserver(SlotObserver* observer);
  void RemoveObserver(SlotObserver* observer);

  // Bytes held per slot (surfel + bookkeeping) and in total (capacity, lists, free list).
  static std::size_t BytesPerSlot();
  std::size_t MemoryBytes() const;

 private:
  enum State : std::uint8_t { kFree = 0, kActive = 1, kInactive = 2 };

  void RemoveFromList(SurfelSlot slot, std::vector<SurfelSlot>* list);
  void AppendToList(SurfelSlot slot, std::vector<SurfelSlot>* list);
  std::vector<SurfelSlot>& InactiveList(KeyframeId keyframe);

  std::vector<Surfel> surfels_;            // indexed by slot
  std::vector<State> state_;               // indexed by slot
  std::vector<std::uint32_t> list_index_;  // position of the slot in active_ or its inactive list
  std::vector<SurfelSlot> free_;
  std::vector<SurfelSlot> active_;
  std::vector<std::vector<SurfelSlot>> inactive_;  // indexed by keyframe
  std::vector<SlotObserver*> observers_;
  std::vector<std::uint8_t>
      is_local_;  // scratch mask for UpdateActiveKeyframes, all zero between calls
};

}  // namespace reefmap
