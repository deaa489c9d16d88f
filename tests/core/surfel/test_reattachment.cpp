// Eq. 4.3's S_i ← S_iⁿ: fusing a surfel with an observation made in a later keyframe re-attaches
// the surfel to that keyframe, so that a pose-graph correction of the later keyframe moves it.
// The correction is given here (keyframe 0 the anchor, keyframe 1 moved), so the test pins the
// re-attachment whatever the optimiser computes.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <map>
#include <vector>

#include "core/surfel/synthetic_superpixels.h"
#include "reefmap/core/posegraph/surfel_deformation.h"
#include "reefmap/core/surfel/association.h"
#include "reefmap/core/surfel/surfel_fusion.h"

namespace reefmap {
namespace {

using testing::MakePlaneSuperpixels;
using testing::Pose;
using testing::SmallCamera;

TEST(SurfelReattachment, SurfelFusedInALaterKeyframeMovesWithThatKeyframeAfterOptimisation) {
  const PinholeCamera camera = SmallCamera();
  // The plane z_W = 2 m seen from two keyframes 0.6 m apart: about three quarters of keyframe
  // 0's surfels are seen again from keyframe 1.
  const Eigen::Vector3d n_W(0.0, 0.0, -1.0);
  const double offset_m = -2.0;
  const SE3d T_W_K0 = Pose(Eigen::Vector3d(0.0, 0.0, 0.0));
  const SE3d T_W_K1 = Pose(Eigen::Vector3d(0.6, 0.0, 0.0));
  const SurfelFusionOptions options;
  SurfelMap map;
  SurfelAssociation association;

  const SuperpixelImage view0 = MakePlaneSuperpixels(camera, T_W_K0, n_W, offset_m, 8);
  AssociateSurfels(map, view0, camera, T_W_K0, options, &association);
  ASSERT_GT(InitialiseSurfels(association, view0, T_W_K0, 0, options, &map), 100u);

  const SuperpixelImage view1 = MakePlaneSuperpixels(camera, T_W_K1, n_W, offset_m, 8);
  AssociateSurfels(map, view1, camera, T_W_K1, options, &association);
  std::vector<SurfelObservation> fused;
  FuseAssociatedSurfels(association, view1, T_W_K1, 1, options, &map, &fused);

  std::map<SurfelSlot, Eigen::Vector3f> p_before, n_before;
  map.ForEachLive([&](SurfelSlot slot, const Surfel& s) {
    p_before[slot] = s.p_W;
    n_before[slot] = s.n_W;
  });
  std::map<SurfelSlot, bool> was_fused;
  for (const SurfelObservation& o : fused) {
    ASSERT_FALSE(o.created);
    was_fused[o.slot] = true;
  }
  ASSERT_GT(was_fused.size(), 50u);
  ASSERT_GT(p_before.size(), was_fused.size() + 20) << "some surfels must be keyframe 0's alone";

  // The optimisation's outcome: keyframe 1 corrected by 3° and a few centimetres.
  const SE3d correction =
      MakeSE3(Eigen::AngleAxisd(3.0 * M_PI / 180.0, Eigen::Vector3d(0.2, 1.0, 0.1).normalized())
                  .toRotationMatrix(),
              Eigen::Vector3d(0.04, -0.02, 0.01));
  const std::vector<SE3d> before = {T_W_K0, T_W_K1};
  const std::vector<SE3d> after = {T_W_K0, correction * T_W_K1};
  EXPECT_EQ(DeformSurfels(before, after, &map), was_fused.size());

  std::size_t checked = 0;
  map.ForEachLive([&](SurfelSlot slot, const Surfel& s) {
    const bool moved_with_keyframe_1 = was_fused.count(slot) > 0;
    EXPECT_EQ(s.keyframe, moved_with_keyframe_1 ? 1u : 0u) << "slot " << slot;
    const Eigen::Vector3d p = p_before[slot].cast<double>();
    const Eigen::Vector3d n = n_before[slot].cast<double>();
    const Eigen::Vector3d expected_p = moved_with_keyframe_1 ? correction * p : p;
    const Eigen::Vector3d expected_n = moved_with_keyframe_1 ? correction.linear() * n : n;
    EXPECT_LT((s.p_W.cast<double>() - expected_p).norm(), 1e-5) << "slot " << slot;
    EXPECT_LT((s.n_W.cast<double>() - expected_n).norm(), 1e-5) << "slot " << slot;
    ++checked;
  });
  EXPECT_EQ(checked, p_before.size());
}

}  // namespace
}  // namespace reefmap
