#include <cmath>
#include <set>

#include <gtest/gtest.h>

#include "reefmap/datasets/trajectory/scripted_paths.h"
#include "support/expect_error.h"
#include "support/temp_dir.h"

namespace reefmap {
namespace {

void ExpectValidRotations(const Trajectory& t) {
  for (const StampedPose& p : t) {
    const Eigen::Matrix3d R = p.T.rotation();
    ASSERT_TRUE((R * R.transpose()).isApprox(Eigen::Matrix3d::Identity(), 1e-9));
    ASSERT_NEAR(R.determinant(), 1.0, 1e-9);
  }
}

TEST(LookAt, LooksAtTheTargetWithImageUpUp) {
  const SE3d T = LookAt({1, 2, 3}, {4, 6, 3}, Eigen::Vector3d::UnitZ());
  EXPECT_TRUE(T.rotation().col(2).isApprox(Eigen::Vector3d(0.6, 0.8, 0.0), 1e-12));
  EXPECT_TRUE(T.rotation().col(1).isApprox(-Eigen::Vector3d::UnitZ(), 1e-12));  // image y is down
  EXPECT_TRUE(T.translation().isApprox(Eigen::Vector3d(1, 2, 3)));
}

TEST(ScriptedPaths, LoopReturnsExactlyToItsStart) {
  LoopOptions o;
  const Trajectory loop = MakeLoop(o);
  ASSERT_GT(loop.size(), 10u);
  EXPECT_TRUE(loop.back().T.matrix() == loop.front().T.matrix());
  ExpectValidRotations(loop);
  const double step = o.timing.speed_mps / o.timing.frame_rate_hz;
  for (std::size_t i = 1; i < loop.size(); ++i) {
    EXPECT_NEAR((loop[i].T.translation() - loop[i - 1].T.translation()).norm(), step, 0.01 * step);
    EXPECT_NEAR(loop[i].stamp - loop[i - 1].stamp, 0.1, 1e-12);
    // Pitched down by pitch_down_deg below the horizon.
    EXPECT_NEAR(-loop[i].T.rotation()(2, 2), std::sin(o.pitch_down_deg * M_PI / 180.0), 1e-9);
  }
}

TEST(ScriptedPaths, LawnmowerCoversTheAreaAtFixedAltitudeLookingDown) {
  LawnmowerOptions o;
  o.x_min_m = -4;
  o.x_max_m = 4;
  o.y_min_m = -3;
  o.y_max_m = 3;
  o.line_spacing_m = 2.0;
  const Trajectory t = MakeLawnmower(o);
  ExpectValidRotations(t);
  const double step = o.timing.speed_mps / o.timing.frame_rate_hz;
  const double length = 4 * 8.0 + 3 * 2.0;  // four lines and three transits
  EXPECT_EQ(t.size(), static_cast<std::size_t>(std::floor(length / step + 1e-6)) + 1);
  std::set<double> lines;
  for (std::size_t i = 0; i < t.size(); ++i) {
    const Eigen::Vector3d p = t[i].T.translation();
    EXPECT_NEAR(p.z(), o.altitude_z_m, 1e-12);
    EXPECT_TRUE(t[i].T.rotation().col(2).isApprox(-Eigen::Vector3d::UnitZ(), 1e-12));
    EXPECT_GE(p.x(), o.x_min_m - 1e-9);
    EXPECT_LE(p.x(), o.x_max_m + 1e-9);
    if (i > 0) {
      EXPECT_LE((p - t[i - 1].T.translation()).norm(), step + 1e-9);
    }
    if (std::abs(p.x()) < 1.0) lines.insert(std::round(p.y() * 1000) / 1000);
  }
  EXPECT_EQ(lines, (std::set<double>{-3.0, -1.0, 1.0, 3.0}));
}

TEST(ScriptedPaths, OrbitKeepsItsRadiusAndLooksAtTheCentre) {
  OrbitOptions o;
  o.centre_m = {1.0, -2.0, 0.5};
  const Trajectory t = MakeOrbit(o);
  ExpectValidRotations(t);
  EXPECT_TRUE(t.back().T.translation().isApprox(t.front().T.translation(), 1e-9));
  for (const StampedPose& p : t) {
    const Eigen::Vector3d d = p.T.translation() - o.centre_m;
    EXPECT_NEAR(std::hypot(d.x(), d.y()), o.radius_m, 1e-9);
    EXPECT_NEAR(d.z(), o.height_above_m, 1e-9);
    EXPECT_TRUE(p.T.rotation().col(2).isApprox(-d.normalized(), 1e-9));
  }
}

TEST(ScriptedPaths, StraightLineEndsAtItsEnd) {
  StraightLineOptions o;
  o.timing.speed_mps = 1.0;
  const Trajectory t = MakeStraightLine(o);
  EXPECT_EQ(t.size(), 101u);
  EXPECT_TRUE(t.back().T.translation().isApprox(o.end_m, 1e-9));
  EXPECT_TRUE(t.front().T.translation().isApprox(o.start_m, 1e-12));
}

TEST(ScriptedPaths, InvalidOptionsNameTheField) {
  using testing::ExpectInputError;
  LoopOptions loop;
  loop.radius_m = 0;
  ExpectInputError([&] { MakeLoop(loop); }, {"trajectory.loop.radius_m"});
  LawnmowerOptions mower;
  mower.timing.frame_rate_hz = -1;
  ExpectInputError([&] { MakeLawnmower(mower); }, {"trajectory.lawnmower.timing.frame_rate_hz"});
  StraightLineOptions line;
  line.end_m = line.start_m + Eigen::Vector3d(0, 0, 1);
  ExpectInputError([&] { MakeStraightLine(line); }, {"trajectory.straight_line.end_m"});
  OrbitOptions orbit;
  orbit.revolutions = 0;
  ExpectInputError([&] { MakeOrbit(orbit); }, {"trajectory.orbit.revolutions"});
}

TEST(ScriptedPaths, TrajectoriesRoundTripThroughTumFiles) {
  testing::TempDir dir;
  const Trajectory loop = MakeLoop(LoopOptions{});
  WriteTumTrajectory(dir / "loop.txt", loop);
  const Trajectory back = ReadTumTrajectory(dir / "loop.txt");
  ASSERT_EQ(back.size(), loop.size());
  for (std::size_t i = 0; i < loop.size(); ++i) {
    EXPECT_NEAR(back[i].stamp, loop[i].stamp, 1e-6);
    EXPECT_TRUE(back[i].T.isApprox(loop[i].T, 1e-7));
  }
}

}  // namespace
}  // namespace reefmap
