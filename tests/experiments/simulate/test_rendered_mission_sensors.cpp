#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "reefmap/core/navigation/analytic_sensors.h"
#include "reefmap/datasets/scenes/diver.h"
#include "reefmap/datasets/scenes/scene_classes.h"
#include "reefmap/datasets/scenes/seabed.h"
#include "reefmap/experiments/simulate/rendered_mission_sensors.h"
#include "support/expect_error.h"

namespace reefmap {
namespace {

Scene FlatSeabed(double z) {
  FlatSeabedOptions o;
  o.size_x_m = 30.0;
  o.size_y_m = 30.0;
  o.depth_z_m = z;
  o.cell_m = 1.0;
  return BuildFlatSeabed(o, 1);
}

TEST(RenderedMissionSensors, DownwardPointsLieOnTheSeabedAndHonourStrideAndRange) {
  const Scene scene = FlatSeabed(-4.0);
  RenderedSensorsOptions o;
  o.add_depth_noise = false;
  o.downward_stride_px = 8;
  RenderedMissionSensors sensors(scene.mesh, nullptr, o, 1);
  const SE3d T_W_B = MakeSE3(Eigen::Matrix3d::Identity(), Eigen::Vector3d(1.0, 2.0, -1.0));
  std::vector<Eigen::Vector3d> cloud;
  sensors.DownwardPointCloud(T_W_B * o.rig.T_B_Cd, 0.0, &cloud);
  // 320×240 every 8 px: 40 × 30 samples, all on the plane 2.9 m below the camera.
  ASSERT_EQ(cloud.size(), 40u * 30u);
  for (const Eigen::Vector3d& p : cloud) ASSERT_NEAR(p.z(), -4.0, 1e-4);
  // The analytic sensor on the same terrain gives the same points (same sampling).
  AnalyticSensorsOptions ao;
  ao.rig = o.rig;
  ao.downward_stride_px = 8;
  ao.add_depth_noise = false;
  AnalyticSensors analytic(ao, [](double, double) { return -4.0; }, 1);
  std::vector<Eigen::Vector3d> reference;
  analytic.DownwardPointCloud(T_W_B * o.rig.T_B_Cd, 0.0, &reference);
  ASSERT_EQ(reference.size(), cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) ASSERT_LT((cloud[i] - reference[i]).norm(), 1e-3);
  // Out of range: nothing.
  o.max_range_m = 2.0;
  RenderedMissionSensors short_range(scene.mesh, nullptr, o, 1);
  short_range.DownwardPointCloud(T_W_B * o.rig.T_B_Cd, 0.0, &cloud);
  EXPECT_TRUE(cloud.empty());
}

TEST(RenderedMissionSensors, DepthNoiseFollowsTheSensorModelAndTheSeed) {
  const Scene scene = FlatSeabed(-4.0);
  RenderedSensorsOptions o;
  o.downward_stride_px = 2;
  o.depth_noise = PointNoiseOptions::Kinect();
  const SE3d T_W_Cd =
      MakeSE3(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.0, 0.0, 0.0)) * o.rig.T_B_Cd;
  RenderedMissionSensors a(scene.mesh, nullptr, o, 7), b(scene.mesh, nullptr, o, 7),
      c(scene.mesh, nullptr, o, 8);
  std::vector<Eigen::Vector3d> pa, pb, pc;
  a.DownwardPointCloud(T_W_Cd, 0.0, &pa);
  b.DownwardPointCloud(T_W_Cd, 0.0, &pb);
  c.DownwardPointCloud(T_W_Cd, 0.0, &pc);
  ASSERT_EQ(pa.size(), pb.size());
  for (std::size_t i = 0; i < pa.size(); ++i) ASSERT_EQ(pa[i], pb[i]);
  ASSERT_EQ(pa.size(), pc.size());
  EXPECT_NE(pa[10], pc[10]);
  // Along-ray noise on a nadir view is height noise of σz(z = 3.9 m) (Kinect model).
  double sum = 0.0, sum_sq = 0.0;
  for (const Eigen::Vector3d& p : pa) {
    const double e = p.z() + 4.0;
    sum += e;
    sum_sq += e * e;
  }
  const double n = static_cast<double>(pa.size());
  const double sigma = std::sqrt(sum_sq / n - (sum / n) * (sum / n));
  // Off-axis pixels have z-depth 3.9 too (a plane parallel to the image), so one σ for all.
  EXPECT_NEAR(sigma, o.depth_noise.DepthSigma(3.9), 0.1 * o.depth_noise.DepthSigma(3.9));
  EXPECT_NEAR(sum / n, 0.0, 5.0 * sigma / std::sqrt(n));
}

// The mission places the diver before the downward camera renders, so a diver swimming under
// the vehicle is in that step's elevation points (it used to be where the previous step's
// forward render had left it).
TEST(RenderedMissionSensors, PlacedDiverIsInTheDownwardPointsOfTheSameStep) {
  const Scene scene = FlatSeabed(-4.0);
  const Scene diver = BuildDiver(DiverOptions{}, 1);
  RenderedSensorsOptions o;
  o.add_depth_noise = false;
  o.downward_stride_px = 4;
  RenderedMissionSensors sensors(scene.mesh, &diver.mesh, o, 1);
  const SE3d T_W_Cd = MakeSE3(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.0, 0.0, -1.0)) *
                      o.rig.T_B_Cd;
  const auto points_above_seabed = [&] {
    std::vector<Eigen::Vector3d> cloud;
    sensors.DownwardPointCloud(T_W_Cd, 0.0, &cloud);
    return std::count_if(cloud.begin(), cloud.end(),
                         [](const Eigen::Vector3d& p) { return p.z() > -3.5; });
  };
  DiverState away, below;
  away.T_W_D = MakeSE3(Eigen::Matrix3d::Identity(), Eigen::Vector3d(10.0, 10.0, -3.0));
  below.T_W_D = MakeSE3(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.0, 0.0, -3.0));
  sensors.PlaceDiver(away);
  EXPECT_EQ(points_above_seabed(), 0);
  sensors.PlaceDiver(below);
  EXPECT_GT(points_above_seabed(), 50) << "the diver under the camera is seen at once";
  sensors.PlaceDiver(away);
  EXPECT_EQ(points_above_seabed(), 0);
}

TEST(RenderedMissionSensors, ForwardCameraSeesTheDiverWithItsClassAndTerrainHidesIt) {
  const Scene scene = FlatSeabed(-4.0);
  const Scene diver = BuildDiver(DiverOptions{}, 1);
  RenderedSensorsOptions o;
  RenderedMissionSensors sensors(scene.mesh, &diver.mesh, o, 1);
  const SE3d T_W_B = MakeSE3(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.0, 0.0, -2.0));
  const SE3d T_W_Cf = T_W_B * o.rig.T_B_Cf;
  DiverState d;
  d.T_W_D = MakeSE3(Eigen::Matrix3d::Identity(), Eigen::Vector3d(4.0, 0.0, -2.0));
  cv::Mat labels, depth;
  sensors.ForwardImages(T_W_Cf, d, 0.0, &labels, &depth);
  ASSERT_EQ(labels.type(), CV_16UC1);
  ASSERT_EQ(depth.type(), CV_32FC1);
  const int diver_px = cv::countNonZero(labels == scene_classes::kDiver);
  EXPECT_GT(diver_px, 300);
  // Seen from behind: the nearest diver pixels are the fins, ~1 m behind the hips at 4 m.
  double min_depth = 1e9;
  for (int v = 0; v < depth.rows; ++v)
    for (int u = 0; u < depth.cols; ++u)
      if (labels.at<std::uint16_t>(v, u) == scene_classes::kDiver)
        min_depth = std::min(min_depth, static_cast<double>(depth.at<float>(v, u)));
  EXPECT_GT(min_depth, 2.4);
  EXPECT_LT(min_depth, 3.9);
  // The seabed is in the lower part of the image, with its class.
  EXPECT_EQ(labels.at<std::uint16_t>(235, 160), scene_classes::kSand);
  // Diver buried below the seabed: not visible.
  d.T_W_D.translation().z() = -6.0;
  sensors.ForwardImages(T_W_Cf, d, 0.0, &labels, &depth);
  EXPECT_EQ(cv::countNonZero(labels == scene_classes::kDiver), 0);
  EXPECT_EQ(sensors.renders(), 2u);
}

TEST(RenderedMissionSensors, TerrainIsTheTopSurfaceAndBadOptionsAreRejected) {
  const Scene scene = FlatSeabed(-4.0);
  RenderedSensorsOptions o;
  RenderedMissionSensors sensors(scene.mesh, nullptr, o, 1);
  const TerrainHeightFn terrain = sensors.Terrain();
  EXPECT_NEAR(terrain(3.3, -2.1), -4.0, 1e-5);
  EXPECT_TRUE(std::isnan(terrain(100.0, 0.0)));
  // A camera inside the scene (under the seabed, looking at its back faces): the vehicle hit it.
  std::vector<Eigen::Vector3d> cloud;
  const SE3d under = MakeSE3(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.0, 0.0, -5.0));
  testing::ExpectInputError([&] { sensors.DownwardPointCloud(under * o.rig.T_B_Cd * MakeSE3(
                                      Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix(),
                                      Eigen::Vector3d::Zero()), 12.5, &cloud); },
                            {"downward camera at t = 12.5", "hit the scene"});
  o.downward_stride_px = 0;
  testing::ExpectInputError([&] { RenderedMissionSensors bad(scene.mesh, nullptr, o, 1); },
                            {"sensors.downward_stride_px"});
}

}  // namespace
}  // namespace reefmap
