#include <cmath>

#include <gtest/gtest.h>

#include "reefmap/core/geometry/se3.h"

namespace reefmap {
namespace {

SE3d RotZ(double angle, const Eigen::Vector3d& t) {
  return MakeSE3(Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ()).toRotationMatrix(), t);
}

TEST(SE3, ComposeMatchesHandComputedPoint) {
  // T_A_B: rotate 90° about z, then translate (1, 0, 0). T_B_C: translate (0, 2, 0).
  const SE3d T_A_B = RotZ(M_PI / 2, {1, 0, 0});
  const SE3d T_B_C = RotZ(0.0, {0, 2, 0});
  const Eigen::Vector3d p_C(1, 0, 0);
  // p_B = (1, 2, 0); p_A = Rz(90°)·(1, 2, 0) + (1, 0, 0) = (−2, 1, 0) + (1, 0, 0) = (−1, 1, 0).
  const Eigen::Vector3d p_A = Compose(T_A_B, T_B_C) * p_C;
  EXPECT_NEAR((p_A - Eigen::Vector3d(-1, 1, 0)).norm(), 0.0, 1e-12);
}

TEST(SE3, InverseUndoesThePose) {
  const SE3d T = MakeSE3(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix(),
                         {0.3, -1.2, 4.0});
  const SE3d I = Inverse(T) * T;
  EXPECT_NEAR((I.matrix() - Eigen::Matrix4d::Identity()).norm(), 0.0, 1e-12);
  EXPECT_NEAR((Inverse(T).matrix() - T.matrix().inverse()).norm(), 0.0, 1e-12);
}

TEST(SE3, InterpolateHalfwayHalvesAngleAndTranslation) {
  const SE3d T0 = RotZ(0.0, {0, 0, 0});
  const SE3d T1 = RotZ(1.0, {2, 4, -6});
  const SE3d mid = Interpolate(T0, T1, 0.5);
  EXPECT_NEAR(RotationAngleRad(mid), 0.5, 1e-12);
  EXPECT_NEAR((mid.translation() - Eigen::Vector3d(1, 2, -3)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((Interpolate(T0, T1, 0.0).matrix() - T0.matrix()).norm(), 0.0, 1e-12);
  EXPECT_NEAR((Interpolate(T0, T1, 1.0).matrix() - T1.matrix()).norm(), 0.0, 1e-12);
}

TEST(SE3, InterpolateTakesTheShortestArc) {
  // 170° and −170° about z are 20° apart; the midpoint is 180°, not 0°.
  const SE3d mid = Interpolate(RotZ(170.0 * M_PI / 180, {0, 0, 0}),
                               RotZ(-170.0 * M_PI / 180, {0, 0, 0}), 0.5);
  EXPECT_NEAR(RotationAngleRad(mid), M_PI, 1e-9);
}

TEST(SE3, TumOrderIsQxQyQzQw) {
  // 90° about x: q = (sin 45°, 0, 0, cos 45°) in (qx qy qz qw).
  const double s = std::sqrt(0.5);
  const SE3d T = FromTum(1, 2, 3, s, 0, 0, s);
  EXPECT_NEAR((T * Eigen::Vector3d(0, 1, 0) - Eigen::Vector3d(1, 2, 4)).norm(), 0.0, 1e-12);
  const auto tum = ToTum(T);
  EXPECT_NEAR(tum[3], s, 1e-12);
  EXPECT_NEAR(tum[6], s, 1e-12);
  EXPECT_NEAR(tum[0], 1.0, 0.0);
}

TEST(SE3, ToTumRoundTripsAndKeepsQwNonNegative) {
  const SE3d T = MakeSE3(Eigen::AngleAxisd(3.0, Eigen::Vector3d(0, 1, 1).normalized()).toRotationMatrix(),
                         {-1, 0.5, 2});
  const auto tum = ToTum(T);
  EXPECT_GE(tum[6], 0.0);
  EXPECT_NEAR((FromTum(tum).matrix() - T.matrix()).norm(), 0.0, 1e-12);
}

TEST(SE3, QuaternionNormErrorAndFiniteness) {
  EXPECT_NEAR(QuaternionNormError(0, 0, 0, 1), 0.0, 0.0);
  EXPECT_NEAR(QuaternionNormError(0, 0, 0, 2), 1.0, 1e-15);
  SE3d T = SE3d::Identity();
  EXPECT_TRUE(IsFinite(T));
  T.translation().x() = std::nan("");
  EXPECT_FALSE(IsFinite(T));
}

TEST(SE3, RotationAngleIsAccurateForTinyAngles) {
  EXPECT_NEAR(RotationAngleRad(RotZ(1e-7, {0, 0, 0})), 1e-7, 1e-15);
}

}  // namespace
}  // namespace reefmap
