#include <algorithm>
#include <vector>

#include <gtest/gtest.h>

#include "reefmap/core/surfel/surfel_map.h"

namespace reefmap {
namespace {

Surfel MakeSurfel(float x, KeyframeId keyframe) {
  Surfel s;
  s.p_W = Eigen::Vector3f(x, 2.0f * x, 3.0f);
  s.n_W = Eigen::Vector3f(0.0f, 0.0f, -1.0f);
  s.radius_m = 0.01f * x;
  s.weight = x;
  s.count = static_cast<std::uint32_t>(x);
  s.keyframe = s.last_update_keyframe = s.created_keyframe = keyframe;
  return s;
}

bool SameSurfel(const Surfel& a, const Surfel& b) {
  return a.p_W == b.p_W && a.n_W == b.n_W && a.radius_m == b.radius_m && a.weight == b.weight &&
         a.count == b.count && a.keyframe == b.keyframe;
}

class RecordingObserver : public SlotObserver {
 public:
  void OnAllocate(SurfelSlot slot) override { allocated.push_back(slot); }
  void OnFree(SurfelSlot slot) override { freed.push_back(slot); }
  std::vector<SurfelSlot> allocated, freed;
};

TEST(SurfelMap, FreedSlotsAreReusedAndObserversFollow) {
  SurfelMap map;
  RecordingObserver observer;
  map.AddObserver(&observer);
  const SurfelSlot a = map.Allocate(MakeSurfel(1, 0));
  const SurfelSlot b = map.Allocate(MakeSurfel(2, 0));
  const SurfelSlot c = map.Allocate(MakeSurfel(3, 0));
  EXPECT_EQ(map.size(), 3u);
  map.Free(b);
  EXPECT_FALSE(map.IsLive(b));
  EXPECT_EQ(map.size(), 2u);
  const SurfelSlot d = map.Allocate(MakeSurfel(4, 0));
  EXPECT_EQ(d, b) << "the freed slot must be reused before the array grows";
  EXPECT_EQ(map.capacity(), 3u);
  EXPECT_TRUE(SameSurfel(map[d], MakeSurfel(4, 0)));
  EXPECT_TRUE(SameSurfel(map[a], MakeSurfel(1, 0)));
  EXPECT_TRUE(SameSurfel(map[c], MakeSurfel(3, 0)));
  EXPECT_EQ(observer.allocated, (std::vector<SurfelSlot>{a, b, c, b}));
  EXPECT_EQ(observer.freed, (std::vector<SurfelSlot>{b}));
  std::vector<SurfelSlot> active = map.active_slots();
  std::sort(active.begin(), active.end());
  EXPECT_EQ(active, (std::vector<SurfelSlot>{0, 1, 2}));
  map.RemoveObserver(&observer);
}

TEST(SurfelMap, InactiveStorageMoveOutMoveInPreservesSurfels) {
  SurfelMap map;
  std::vector<SurfelSlot> slots;
  std::vector<Surfel> originals;
  for (int i = 0; i < 30; ++i) {
    originals.push_back(MakeSurfel(static_cast<float>(i + 1), static_cast<KeyframeId>(i % 3)));
    slots.push_back(map.Allocate(originals.back()));
  }
  ActivationChange change = map.UpdateActiveKeyframes({2});
  EXPECT_EQ(change.deactivated, 20u);
  EXPECT_EQ(change.reactivated, 0u);
  EXPECT_EQ(map.active_slots().size(), 10u);
  EXPECT_EQ(map.num_inactive(), 20u);
  EXPECT_EQ(map.inactive_slots(0).size(), 10u);
  EXPECT_EQ(map.inactive_slots(1).size(), 10u);
  EXPECT_TRUE(map.inactive_slots(2).empty());
  for (SurfelSlot s : map.active_slots()) EXPECT_EQ(map[s].keyframe, 2u);
  for (SurfelSlot s : map.inactive_slots(0)) EXPECT_FALSE(map.IsActive(s));

  // Freeing an inactive surfel works and keeps its keyframe's list consistent.
  map.Free(slots[0]);
  EXPECT_EQ(map.inactive_slots(0).size(), 9u);

  change = map.UpdateActiveKeyframes({0, 1});
  EXPECT_EQ(change.deactivated, 10u);
  EXPECT_EQ(change.reactivated, 19u);
  EXPECT_EQ(map.inactive_slots(2).size(), 10u);
  change = map.UpdateActiveKeyframes({0, 1, 2});
  EXPECT_EQ(change.reactivated, 10u);
  EXPECT_EQ(map.active_slots().size(), 29u);
  EXPECT_EQ(map.num_inactive(), 0u);
  for (int i = 1; i < 30; ++i) {
    ASSERT_TRUE(map.IsActive(slots[i]));
    EXPECT_TRUE(SameSurfel(map[slots[i]], originals[i])) << "surfel " << i << " changed";
  }
  std::vector<SurfelSlot> active = map.active_slots();
  std::sort(active.begin(), active.end());
  EXPECT_TRUE(std::adjacent_find(active.begin(), active.end()) == active.end())
      << "a slot appears twice in the active set";
}

TEST(SurfelMap, MemoryAccountingGrowsWithSurfels) {
  SurfelMap map;
  const std::size_t empty_bytes = map.MemoryBytes();
  for (int i = 0; i < 1000; ++i) map.Allocate(MakeSurfel(1.0f, 0));
  EXPECT_GE(map.MemoryBytes(), empty_bytes + 1000 * sizeof(Surfel));
  EXPECT_GE(SurfelMap::BytesPerSlot(), sizeof(Surfel));
}

}  // namespace
}  // namespace reefmap
