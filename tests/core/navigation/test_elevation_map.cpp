#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "reefmap/core/navigation/elevation_map.h"

namespace reefmap {
namespace {

ElevationMapOptions SmallMap() {
  ElevationMapOptions o;
  o.resolution_m = 0.1;
  o.length_m = 4.0;  // 40 × 40 cells
  o.min_variance_m2 = 1e-8;
  return o;
}

TEST(ElevationMap, FusionMatchesEquation23OnHandComputedCases) {
  ElevationMap map(SmallMap());
  ElevationUpdateSummary summary;
  ASSERT_TRUE(map.FuseHeight(0.35, -0.25, 1.0, 0.04, &summary));
  EXPECT_EQ(summary.initialised, 1u);
  // ĥ⁺ = (0.01·1.0 + 0.04·1.2) / 0.05 = 1.16, σ⁺ = 0.04·0.01 / 0.05 = 0.008.
  ASSERT_TRUE(map.FuseHeight(0.35, -0.25, 1.2, 0.01, &summary));
  HeightQuery c = map.Cell(map.CellIndex(0.35), map.CellIndex(-0.25));
  ASSERT_TRUE(c.valid);
  EXPECT_NEAR(c.height_m, 1.16, 1e-12);
  EXPECT_NEAR(c.variance_m2, 0.008, 1e-12);
  // ĥ⁺ = (0.008·1.16 + 0.008·1.1) / 0.016 = 1.13, σ⁺ = 0.004.
  ASSERT_TRUE(map.FuseHeight(0.31, -0.29, 1.1, 0.008, &summary));
  c = map.Cell(map.CellIndex(0.35), map.CellIndex(-0.25));
  EXPECT_NEAR(c.height_m, 1.13, 1e-12);
  EXPECT_NEAR(c.variance_m2, 0.004, 1e-12);
  EXPECT_EQ(summary.fused, 2u);
}

TEST(ElevationMap, GateRejectsLowerOutliersAndHigherSurfaceTakesOver) {
  ElevationMapOptions o = SmallMap();
  o.multi_height_noise_m2 = 1e-4;
  ElevationMap map(o);
  map.FuseHeight(0.05, 0.05, 0.0, 0.01);  // σh = 0.1
  ElevationUpdateSummary summary;
  // 0.3 below = 3σ > 2.5: dropped, variance inflated by the multi-height noise.
  map.FuseHeight(0.05, 0.05, -0.3, 0.01, &summary);
  HeightQuery c = map.Cell(0, 0);
  EXPECT_EQ(summary.rejected_lower, 1u);
  EXPECT_DOUBLE_EQ(c.height_m, 0.0);
  EXPECT_NEAR(c.variance_m2, 0.01 + 1e-4, 1e-15);
  // 0.2 below = 2σ: inside the gate, fused.
  map.FuseHeight(0.05, 0.05, -0.2, 0.01, &summary);
  EXPECT_EQ(summary.fused, 1u);
  EXPECT_LT(map.Cell(0, 0).height_m, -0.05);
  // Far above: the cell takes the higher surface over.
  map.FuseHeight(0.05, 0.05, 2.0, 0.02, &summary);
  c = map.Cell(0, 0);
  EXPECT_EQ(summary.taken_over, 1u);
  EXPECT_DOUBLE_EQ(c.height_m, 2.0);
  EXPECT_DOUBLE_EQ(c.variance_m2, 0.02);
}

TEST(ElevationMap, VarianceStaysWithinBounds) {
  ElevationMapOptions o = SmallMap();
  o.min_variance_m2 = 1e-3;
  o.max_variance_m2 = 0.5;
  ElevationMap map(o);
  map.FuseHeight(0.0, 0.0, 1.0, 10.0);
  EXPECT_DOUBLE_EQ(map.Cell(0, 0).variance_m2, 0.5);
  for (int i = 0; i < 200; ++i) map.FuseHeight(0.0, 0.0, 1.0, 0.01);
  EXPECT_DOUBLE_EQ(map.Cell(0, 0).variance_m2, 1e-3);
}

TEST(ElevationMap, IntegrateUsesSensorVarianceModel) {
  ElevationMapOptions o = SmallMap();
  o.noise = PointNoiseOptions::Kinect();
  ElevationMap map(o);
  // Camera 2 m above the origin looking straight down: world z variance = σz(2)².
  const SE3d T_W_S = MakeSE3(Eigen::Vector3d(1, -1, -1).asDiagonal(), Eigen::Vector3d(0, 0, 2));
  const ElevationUpdateSummary s =
      map.Integrate({Eigen::Vector3d(0.05, 0.05, 0.0), Eigen::Vector3d(0.0, 0.0, 3.0)}, T_W_S);
  EXPECT_EQ(s.initialised, 1u);
  EXPECT_EQ(s.outside, 1u);  // the second point is behind the camera
  const double sigma = 0.0012 + 0.0019 * (2.0 - 0.4) * (2.0 - 0.4);
  EXPECT_NEAR(map.Cell(0, 0).variance_m2, sigma * sigma, 1e-15);
  // A camera looking horizontally (optical axis along world x) sees height error laterally.
  ElevationMap side(o);
  const SE3d T_W_H = MakeSE3((Eigen::Matrix3d() << 0, 0, 1, -1, 0, 0, 0, -1, 0).finished(),
                             Eigen::Vector3d(-2, 0, 0));
  side.Integrate({Eigen::Vector3d(0.05, 0.05, 0.05)}, T_W_H);
  const double lateral = 0.0014 * 2.05;
  EXPECT_NEAR(side.Cell(0, 0).variance_m2, lateral * lateral, 1e-12);
}

TEST(ElevationMap, WindowShiftKeepsWorldFixedCellsWithoutCopying) {
  ElevationMap map(SmallMap());
  map.MoveTo(0.0, 0.0);
  map.FuseHeight(1.05, 1.55, 3.0, 0.01);   // stays in the window after the move
  map.FuseHeight(-1.85, 0.05, 7.0, 0.01);  // leaves the window
  const std::int64_t kx = map.CellIndex(1.05), ky = map.CellIndex(1.55);
  const double* slot_before = map.SlotAddress(kx, ky);
  map.MoveTo(0.8, 0.3);
  HeightQuery kept = map.Cell(kx, ky);
  ASSERT_TRUE(kept.valid);
  EXPECT_DOUBLE_EQ(kept.height_m, 3.0);
  EXPECT_EQ(map.SlotAddress(kx, ky), slot_before);
  EXPECT_DOUBLE_EQ(*map.SlotAddress(kx, ky), 3.0);
  EXPECT_FALSE(map.Cell(map.CellIndex(-1.85), 0).valid);
  // Moving back does not resurrect the cell that left: its slot was cleared when reused.
  map.MoveTo(0.0, 0.0);
  EXPECT_FALSE(map.Cell(map.CellIndex(-1.85), 0).valid);
  EXPECT_TRUE(map.Cell(kx, ky).valid);
  // Cells entering the window start empty even though their slot held data before.
  int valid = 0;
  for (std::int64_t iy = map.start_iy(); iy < map.start_iy() + map.cells_per_side(); ++iy)
    for (std::int64_t ix = map.start_ix(); ix < map.start_ix() + map.cells_per_side(); ++ix)
      valid += map.Cell(ix, iy).valid;
  EXPECT_EQ(valid, 1);
  // A jump larger than the window clears everything.
  map.MoveTo(100.0, -50.0);
  EXPECT_FALSE(map.Cell(kx, ky).valid);
  EXPECT_FALSE(map.Height(100.0, -50.0).valid);
}

TEST(ElevationMap, SnapshotUnrollsTheCircularBufferInWorldOrder) {
  ElevationMap map(SmallMap());
  map.MoveTo(0.0, 0.0);
  map.MoveTo(0.83, -0.41);  // the window's origin no longer sits at slot 0
  // Heights fused at world points come back in the cell that contains them.
  const double points[][3] = {{0.85, -0.35, 1.5}, {-1.05, 1.45, -2.0}, {2.6, -2.27, 0.25}};
  for (const auto& p : points) ASSERT_TRUE(map.FuseHeight(p[0], p[1], p[2], 0.01));
  const ElevationGrid g = map.Snapshot();
  ASSERT_EQ(g.cells_per_side, 40);
  ASSERT_EQ(g.height_m.size(), 1600u);
  int observed = 0;
  for (double h : g.height_m) observed += std::isfinite(h);
  EXPECT_EQ(observed, 3);
  for (const auto& p : points) {
    const int col = static_cast<int>(std::floor((p[0] - g.x_min_m) / g.resolution_m));
    const int row = static_cast<int>(std::floor((p[1] - g.y_min_m) / g.resolution_m));
    ASSERT_GE(col, 0);
    ASSERT_LT(col, 40);
    ASSERT_GE(row, 0);
    ASSERT_LT(row, 40);
    EXPECT_DOUBLE_EQ(g.height_m[row * 40 + col], p[2]) << p[0] << ", " << p[1];
  }
  // The window is centred on the cell of the last MoveTo.
  EXPECT_NEAR(g.x_min_m + 20 * g.resolution_m, 0.8, 1e-9);
  EXPECT_NEAR(g.y_min_m + 20 * g.resolution_m, -0.5, 1e-9);
}

TEST(ElevationMap, BilinearInterpolationIsExactOnAPlane) {
  ElevationMap map(SmallMap());
  map.MoveTo(0.3, -0.2);
  auto plane = [](double x, double y) { return 0.3 * x - 0.7 * y + 1.5; };
  for (std::int64_t iy = map.start_iy(); iy < map.start_iy() + map.cells_per_side(); ++iy)
    for (std::int64_t ix = map.start_ix(); ix < map.start_ix() + map.cells_per_side(); ++ix)
      map.FuseHeight(map.CellCentre(ix), map.CellCentre(iy),
                     plane(map.CellCentre(ix), map.CellCentre(iy)), 0.01);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> coord(-1.5, 1.5);
  for (int i = 0; i < 500; ++i) {
    const double x = 0.3 + coord(rng), y = -0.2 + coord(rng);
    const HeightQuery q = map.Height(x, y);
    ASSERT_TRUE(q.valid) << x << ", " << y;
    EXPECT_NEAR(q.height_m, plane(x, y), 1e-9) << x << ", " << y;
  }
  EXPECT_FALSE(map.Height(10.0, 0.0).valid);
}

TEST(ElevationMap, QueryFallsBackToObservedNeighboursAndFlagsEmptyRegions) {
  ElevationMap map(SmallMap());
  EXPECT_FALSE(map.Height(0.0, 0.0).valid);
  map.FuseHeight(0.05, 0.05, 2.0, 0.01);
  const HeightQuery q = map.Height(0.08, 0.02);
  ASSERT_TRUE(q.valid);
  EXPECT_DOUBLE_EQ(q.height_m, 2.0);
  EXPECT_FALSE(map.Height(0.5, 0.5).valid);
}

TEST(ElevationMap, OptionsValidateNameTheField) {
  ElevationMapOptions o;
  EXPECT_TRUE(o.Validate().ok());
  o.mahalanobis_gate = 0.0;
  EXPECT_NE(o.Validate().message().find("mahalanobis_gate"), std::string::npos);
  o = ElevationMapOptions();
  o.noise.stereo_baseline_m = -1.0;
  EXPECT_NE(o.Validate().message().find("noise.stereo_baseline_m"), std::string::npos);
  o = ElevationMapOptions();
  o.max_variance_m2 = o.min_variance_m2 / 2;
  EXPECT_NE(o.Validate().message().find("max_variance_m2"), std::string::npos);
  PointNoiseModel m;
  EXPECT_TRUE(ParsePointNoiseModel("kinect", &m).ok());
  EXPECT_EQ(m, PointNoiseModel::kKinect);
  EXPECT_TRUE(ParsePointNoiseModel(ToString(PointNoiseModel::kStereo), &m).ok());
  EXPECT_EQ(m, PointNoiseModel::kStereo);
  EXPECT_FALSE(ParsePointNoiseModel("lidar", &m).ok());
}

TEST(ElevationMap, StereoNoiseGrowsQuadraticallyWithDepth) {
  const PointNoiseOptions stereo = PointNoiseOptions::Stereo();
  EXPECT_NEAR(stereo.DepthSigma(2.0) / stereo.DepthSigma(1.0), 4.0, 1e-12);
  EXPECT_NEAR(stereo.DepthSigma(1.0), 0.2 / (350.0 * 0.12), 1e-15);
}

}  // namespace
}  // namespace reefmap
