#include <gtest/gtest.h>

#include <cmath>

#include "reefmap/core/navigation/diver_path.h"

namespace reefmap {
namespace {

const TerrainHeightFn kSlope = [](double x, double y) { return -5.0 + 0.1 * x + 0.05 * y; };

TEST(DiverPath, SinusoidFollowsCurveAtConstantSpeed) {
  DiverPathOptions o;
  o.amplitude_m = 2.0;
  o.angular_frequency_radpm = 0.2;
  o.speed_mps = 0.3;
  o.height_above_terrain_m = 1.5;
  o.max_duration_s = 200.0;
  const DiverPath path(o);
  Eigen::Vector3d prev = path.At(0.0, kSlope).T_W_D.translation();
  for (double t = 0.5; t <= 150.0; t += 0.5) {
    const DiverState s = path.At(t, kSlope);
    const Eigen::Vector3d p = s.T_W_D.translation();
    EXPECT_NEAR(p.y(), 2.0 * std::sin(0.2 * p.x()), 1e-6) << t;
    EXPECT_NEAR(p.z(), kSlope(p.x(), p.y()) + 1.5, 1e-12);
    // Chord over 0.5 s ≤ arc = 0.15 m, and within the curvature bound (κ ≤ Aω² = 0.08).
    const double chord = (p - prev).head<2>().norm();
    EXPECT_LE(chord, 0.15 + 1e-6);
    EXPECT_GT(chord, 0.15 * (1.0 - 1e-3));
    EXPECT_NEAR(s.velocity_W.head<2>().norm(), 0.3, 1e-3);
    // Heading along the tangent dy/dx = Aω·cos(ωx).
    const double yaw = std::atan2(s.T_W_D.linear()(1, 0), s.T_W_D.linear()(0, 0));
    EXPECT_NEAR(yaw, std::atan(0.4 * std::cos(0.2 * p.x())), 1e-3);
    prev = p;
  }
}

TEST(DiverPath, WaypointsAreFollowedAndTheDiverStopsAtTheEnd) {
  DiverPathOptions o;
  o.kind = DiverPathKind::kWaypoints;
  o.waypoints_xy_m = {Eigen::Vector2d(0, 0), Eigen::Vector2d(3, 0), Eigen::Vector2d(3, 4)};
  o.speed_mps = 1.0;
  const DiverPath path(o);
  EXPECT_DOUBLE_EQ(path.length_m(), 7.0);
  const TerrainHeightFn flat = [](double, double) { return -4.0; };
  EXPECT_LT((path.At(1.5, flat).T_W_D.translation() - Eigen::Vector3d(1.5, 0, -2.25)).norm(),
            1e-12);
  EXPECT_LT((path.At(5.0, flat).T_W_D.translation() - Eigen::Vector3d(3, 2, -2.25)).norm(), 1e-12);
  EXPECT_LT((path.At(50.0, flat).T_W_D.translation() - Eigen::Vector3d(3, 4, -2.25)).norm(), 1e-12);
  const Eigen::Matrix3d R = path.At(5.0, flat).T_W_D.linear();
  EXPECT_NEAR(R(0, 0), 0.0, 1e-12);  // heading +y on the second leg
  EXPECT_NEAR(R(1, 0), 1.0, 1e-12);
}

TEST(DiverPath, OptionsRejectImpossibleValues) {
  DiverPathOptions o;
  o.height_above_terrain_m = -1.0;
  EXPECT_NE(o.Validate().message().find("height_above_terrain_m"), std::string::npos);
  o = DiverPathOptions();
  o.kind = DiverPathKind::kWaypoints;
  o.waypoints_xy_m = {Eigen::Vector2d(0, 0)};
  EXPECT_NE(o.Validate().message().find("waypoints_xy_m"), std::string::npos);
  DiverPathKind k;
  EXPECT_TRUE(ParseEnum("waypoints", &k).ok());
  EXPECT_EQ(k, DiverPathKind::kWaypoints);
  EXPECT_FALSE(ParseEnum("spiral", &k).ok());
}

}  // namespace
}  // namespace reefmap
