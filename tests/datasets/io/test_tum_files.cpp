#include <gtest/gtest.h>

#include "reefmap/core/status.h"
#include "reefmap/datasets/io/association.h"
#include "reefmap/datasets/io/tum_files.h"
#include "support/expect_error.h"
#include "support/temp_dir.h"

namespace reefmap {
namespace {

using testing::ExpectInputError;
using testing::TempDir;
using testing::WriteTextFile;

TEST(TumIndex, ParsesCommentsBlankLinesAndCrLf) {
  TempDir dir;
  WriteTextFile(dir / "rgb.txt", "# color images\n\n1.0 rgb/a.png\r\n  # indented comment\n2.5 rgb/b.png\n");
  const auto entries = ReadTumIndex(dir / "rgb.txt");
  ASSERT_EQ(entries.size(), 2u);
  EXPECT_EQ(entries[1].stamp, 2.5);
  EXPECT_EQ(entries[0].path, "rgb/a.png");
}

TEST(TumIndex, DuplicateAndDecreasingStampsNameBothLines) {
  TempDir dir;
  WriteTextFile(dir / "a.txt", "1.0 x.png\n1.0 y.png\n");
  ExpectInputError([&] { ReadTumIndex(dir / "a.txt"); }, {"a.txt:2", "duplicates", "line 1"});
  WriteTextFile(dir / "b.txt", "# c\n2.0 x.png\n1.0 y.png\n");
  ExpectInputError([&] { ReadTumIndex(dir / "b.txt"); }, {"b.txt:3", "earlier", "line 2"});
}

TEST(TumIndex, BadNumbersAndMissingColumnsNameTheLine) {
  TempDir dir;
  WriteTextFile(dir / "a.txt", "1.0 x.png\nabc y.png\n");
  ExpectInputError([&] { ReadTumIndex(dir / "a.txt"); }, {"a.txt:2", "stamp", "abc"});
  WriteTextFile(dir / "b.txt", "1.0\n");
  ExpectInputError([&] { ReadTumIndex(dir / "b.txt"); }, {"b.txt:1", "at least 2 columns"});
  ExpectInputError([&] { ReadTumIndex(dir / "missing.txt"); }, {"missing.txt", "not found"});
}

TEST(TumTrajectory, RoundTripsAndRejectsBadQuaternions) {
  TempDir dir;
  std::vector<StampedPose> poses;
  for (int i = 0; i < 5; ++i) {
    poses.push_back({1.5 + i * 0.1,
                     MakeSE3(Eigen::AngleAxisd(0.3 * i, Eigen::Vector3d(1, 1, 0).normalized())
                                 .toRotationMatrix(),
                             Eigen::Vector3d(i, -i, 0.5 * i))});
  }
  WriteTumTrajectory(dir / "gt.txt", poses);
  const auto back = ReadTumTrajectory(dir / "gt.txt");
  ASSERT_EQ(back.size(), poses.size());
  for (std::size_t i = 0; i < poses.size(); ++i) {
    EXPECT_NEAR(back[i].stamp, poses[i].stamp, 1e-6);
    EXPECT_NEAR((back[i].T.matrix() - poses[i].T.matrix()).norm(), 0.0, 1e-8);
  }
  WriteTextFile(dir / "nan.txt", "1.0 0 0 0 0 0 0 1\n2.0 0 nan 0 0 0 0 1\n");
  ExpectInputError([&] { ReadTumTrajectory(dir / "nan.txt"); }, {"nan.txt:2", "ty"});
  WriteTextFile(dir / "norm.txt", "1.0 0 0 0 0 0 0 1\n2.0 0 0 0 0.5 0 0 0.5\n");
  ExpectInputError([&] { ReadTumTrajectory(dir / "norm.txt"); }, {"norm.txt:2", "unit quaternion"});
  WriteTextFile(dir / "short.txt", "1.0 0 0 0 0 0 1\n");
  ExpectInputError([&] { ReadTumTrajectory(dir / "short.txt"); }, {"short.txt:1", "8 columns"});
}

TEST(Association, MatchesAssociatePyOnJitteredStamps) {
  // rgb at 30 Hz; depth lagging 4 ms with ±3 ms jitter, one depth dropped, one extra.
  std::vector<double> rgb, depth;
  for (int i = 0; i < 30; ++i) rgb.push_back(100.0 + i / 30.0);
  for (int i = 0; i < 31; ++i) {
    if (i == 10) continue;
    depth.push_back(100.0 + i / 30.0 + 0.004 + ((i % 2) ? 0.003 : -0.003));
  }
  const auto m = AssociateStamps(rgb, depth, 0.02);
  ASSERT_EQ(m.size(), 29u);  // rgb 10 has no partner within 20 ms (neighbours are taken)
  for (const auto& [i, j] : m) {
    EXPECT_LT(std::abs(rgb[i] - depth[j]), 0.0071);
    EXPECT_NE(i, 10u);
  }
  for (std::size_t k = 1; k < m.size(); ++k) {
    EXPECT_LT(m[k - 1].first, m[k].first);
    EXPECT_LT(m[k - 1].second, m[k].second);
  }
}

TEST(Association, GreedyByDifferenceAndOneToOne) {
  // Two a stamps compete for b = 1.0; the closer one (1.004) wins, 0.99 stays unmatched.
  const auto m = AssociateStamps({0.99, 1.004}, {1.0}, 0.02);
  ASSERT_EQ(m.size(), 1u);
  EXPECT_EQ(m[0], (std::pair<std::size_t, std::size_t>(1, 0)));
  EXPECT_TRUE(AssociateStamps({1.0}, {1.03}, 0.02).empty());
  EXPECT_EQ(AssociateStamps({1.0}, {1.03}, 0.05).size(), 1u);
}

TEST(PoseInterpolator, InterpolatesClampsAndRefusesGaps) {
  const SE3d A = MakeSE3(Eigen::Matrix3d::Identity(), {0, 0, 0});
  const SE3d B = MakeSE3(Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()).toRotationMatrix(), {1, 0, 0});
  PoseInterpolationOptions o;
  o.max_extrapolation_s = 0.02;
  o.max_gap_s = 0.5;
  const PoseInterpolator interp({{1.0, A}, {1.2, B}, {5.0, A}}, o);
  const auto quarter = interp.At(1.05);
  ASSERT_TRUE(quarter.has_value());
  EXPECT_NEAR(quarter->translation().x(), 0.25, 1e-12);
  EXPECT_NEAR(RotationAngleRad(*quarter), 0.1, 1e-12);
  EXPECT_TRUE(interp.At(0.99).has_value());     // within extrapolation tolerance
  EXPECT_FALSE(interp.At(0.97).has_value());    // beyond it
  EXPECT_FALSE(interp.At(3.0).has_value());     // inside a 3.8 s gap
  ASSERT_TRUE(interp.At(1.2).has_value());      // exact sample next to a gap
  EXPECT_NEAR((interp.At(1.2)->matrix() - B.matrix()).norm(), 0.0, 1e-12);
}

}  // namespace
}  // namespace reefmap
