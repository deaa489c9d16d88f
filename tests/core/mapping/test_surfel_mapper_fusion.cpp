// Eq. 4.3 inside the surfel mapper: a surfel fused in a later keyframe is re-attached to it
// (S_i ← S_iⁿ), and its semantic state combines its own evidence with that of the new
// observation (thesis §4.4, eq. 4.10), checked against values computed by hand.

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/surfel/synthetic_superpixels.h"
#include "reefmap/core/mapping/surfel_mapper.h"
#include "support/fixtures.h"

namespace reefmap {
namespace {

using testing::MakePlaneSuperpixels;
using testing::PosedFrame;
using testing::Pose;
using testing::SmallCamera;

// The plane z_W = 2 m, camera looking along +z_W.
SuperpixelImage PlaneView(const PinholeCamera& camera, const SE3d& T_W_C) {
  return MakePlaneSuperpixels(camera, T_W_C, Eigen::Vector3d(0.0, 0.0, -1.0), -2.0, 8);
}

TEST(SurfelMapperFusion, SurfelsFusedAfterANewKeyframeAreAttachedToIt) {
  const PinholeCamera camera = SmallCamera();
  SurfelMapperOptions options;
  options.keyframes.min_translation_m = 0.3;
  SurfelMapper mapper(camera, ClassList(), options);
  const SE3d T0 = Pose(Eigen::Vector3d(0.0, 0.0, 0.0));
  const SE3d T1 = Pose(Eigen::Vector3d(0.4, 0.0, 0.0));
  ASSERT_TRUE(
      mapper.IntegrateSuperpixels(PosedFrame(0, T0, camera), PlaneView(camera, T0)).status.ok());
  ASSERT_EQ(mapper.current_keyframe(), 0u);
  ASSERT_TRUE(
      mapper.IntegrateSuperpixels(PosedFrame(1, T1, camera), PlaneView(camera, T1)).status.ok());
  ASSERT_EQ(mapper.current_keyframe(), 1u) << "0.4 m of motion must start keyframe 1";
  std::size_t fused = 0;
  for (const SurfelObservation& o : mapper.last_observations()) {
    const Surfel& s = mapper.surfel_map()[o.slot];
    EXPECT_EQ(s.keyframe, 1u) << "slot " << o.slot << (o.created ? " (created)" : " (fused)");
    if (o.created) continue;
    ++fused;
    EXPECT_EQ(s.created_keyframe, 0u);
    EXPECT_EQ(s.count, 2u);
  }
  EXPECT_GT(fused, 50u);
}

// A survey over the plane: lane 1 flies x = 0 … 4 m at y = 0 (one keyframe per 0.4 m), then the
// camera starts lane 2 at x = 0, y = 0.6 m: a view that half overlaps lane 1's first views, whose
// keyframes are 11 hops back in the graph and beyond the loop detector's 0.5 m. Returns the
// surfels that lane 2's first frame created, and how many it fused.
struct LaneStart {
  std::size_t created = 0;
  std::size_t fused = 0;
  std::size_t loop_closures = 0;
};
LaneStart SecondLaneStart(double local_map_radius_m) {
  const PinholeCamera camera = SmallCamera();  // 2.4 × 1.8 m of the plane at 2 m
  SurfelMapperOptions options;
  options.keyframes.min_translation_m = 0.3;
  options.local_map_hops = 3;
  options.local_map_radius_m = local_map_radius_m;
  SurfelMapper mapper(camera, ClassList(), options);
  std::size_t index = 0;
  for (int i = 0; i <= 10; ++i) {
    const SE3d T = Pose(Eigen::Vector3d(0.4 * i, 0.0, 0.0));
    EXPECT_TRUE(mapper.IntegrateSuperpixels(PosedFrame(index++, T, camera), PlaneView(camera, T))
                    .status.ok());
  }
  const SE3d T = Pose(Eigen::Vector3d(0.0, 0.6, 0.0));
  EXPECT_TRUE(mapper.IntegrateSuperpixels(PosedFrame(index++, T, camera), PlaneView(camera, T))
                  .status.ok());
  LaneStart out;
  for (const SurfelObservation& o : mapper.last_observations()) ++(o.created ? out.created : out.fused);
  out.loop_closures = mapper.summary().loop_closures;
  return out;
}

TEST(SurfelMapperFusion, ALocalMapRadiusFusesTheNeighbouringLaneInsteadOfDuplicatingIt) {
  const LaneStart graph_only = SecondLaneStart(0.0);
  const LaneStart nearby = SecondLaneStart(3.0);
  EXPECT_EQ(graph_only.loop_closures, 0u);
  EXPECT_EQ(nearby.loop_closures, 0u);
  // The graph alone (3 hops) has deactivated lane 1's start: every superpixel makes a new surfel.
  EXPECT_EQ(graph_only.fused, 0u);
  EXPECT_GT(graph_only.created, 200u);
  // Keyframes within 3 m (lane 1's first eight) bring their surfels back; a surfel belongs to the
  // last keyframe that fused it, up to x = 2.4 m for the surfels at x ≤ 1.2 m, so a radius of the
  // footprint's size would miss most. The overlapping two thirds of the view (y from −0.3 to 0.9
  // of −0.3 to 1.5 m) fuse, the rest is new.
  EXPECT_GT(nearby.fused, graph_only.created / 2);
  EXPECT_LT(nearby.created, graph_only.created / 2);
}

// Every pixel of the frame labelled `id`.
Frame LabelledFrame(std::size_t index, const PinholeCamera& camera, std::uint16_t id) {
  Frame f = PosedFrame(index, SE3d::Identity(), camera);
  f.labels = cv::Mat(camera.height, camera.width, CV_16UC1, cv::Scalar(id));
  return f;
}

// Binary log-odds (the thesis' model, p_hit 0.95, prior 0) with class of interest blue_object.
// Each fusion adds ±ln 19 to the surfel's log-odds: after the measurements 1, 1, 0, 0 the
// probability of blue_object is 19/20, 361/362, 19/20 and 1/2.
TEST(SurfelMapperFusion, FusedSurfelCombinesItsEvidenceWithTheNewObservation) {
  const PinholeCamera camera = SmallCamera();
  SurfelMapper mapper(camera, testing::TwoClasses(), SurfelMapperOptions());
  const SuperpixelImage view = PlaneView(camera, SE3d::Identity());
  struct Step {
    std::uint16_t measured;
    std::uint16_t label;
    double confidence;
  };
  const Step steps[] = {{1, 1, 19.0 / 20.0},
                        {1, 1, 361.0 / 362.0},
                        {0, 1, 19.0 / 20.0},
                        {0, 0, 0.5}};  // p = 1/2 exactly reports the rest class
  std::size_t frame = 0;
  std::size_t expected_count = 0;
  for (const Step& step : steps) {
    ASSERT_TRUE(mapper.IntegrateSuperpixels(LabelledFrame(frame++, camera, step.measured), view)
                    .status.ok());
    ++expected_count;
    const MapCloud cloud = mapper.ExportCloud();
    ASSERT_EQ(cloud.elements.size(), view.superpixels.size()) << "the view must fuse, not add";
    for (const MapElement& e : cloud.elements) {
      ASSERT_EQ(e.label, step.label) << "after frame " << frame - 1;
      ASSERT_NEAR(e.confidence, step.confidence, 1e-5) << "after frame " << frame - 1;
    }
    for (SurfelSlot slot : mapper.surfel_map().active_slots()) {
      ASSERT_EQ(mapper.surfel_map()[slot].count, expected_count);
    }
  }
}

}  // namespace
}  // namespace reefmap
