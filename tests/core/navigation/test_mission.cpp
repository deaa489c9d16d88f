#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "reefmap/core/navigation/analytic_sensors.h"
#include "reefmap/core/navigation/mission.h"

namespace reefmap {
namespace {

const TerrainHeightFn kFlat = [](double, double) { return -5.0; };

DiverMissionOptions ShortMission() {
  DiverMissionOptions o;
  o.duration_s = 60.0;
  o.metrics_start_s = 30.0;
  o.diver.max_duration_s = 60.0;
  o.detector.box_noise_sigma_px = 1.0;
  // The analytic diver is 1.8 m long: eq. 3.1 sees its tail ~0.7 m before its centre.
  o.detector.surface_to_centre_m = 0.6;
  return o;
}

AnalyticSensorsOptions Sensors() {
  AnalyticSensorsOptions s;
  s.depth_noise = PointNoiseOptions::Stereo();
  s.downward_stride_px = 16;  // 300 rays per frame keep the suite fast
  return s;
}

DiverMissionResult RunMission(const DiverMissionOptions& o, const TerrainHeightFn& terrain,
                              std::uint64_t seed) {
  AnalyticSensors sensors(Sensors(), terrain, seed);
  std::mt19937_64 rng(seed + 1);
  return RunDiverMission(o, terrain, &sensors, &rng);
}

TEST(AnalyticSensors, DownwardPointsLieOnTheTerrainAndTheDiverIsRasterised) {
  const TerrainHeightFn wavy = [](double x, double y) {
    return -5.0 + 0.5 * std::sin(0.5 * x) + 0.1 * y;
  };
  AnalyticSensorsOptions so = Sensors();
  so.add_depth_noise = false;
  AnalyticSensors sensors(so, wavy, 1);
  const SE3d T_W_B = MakeSE3(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.3, 0.1, -3.0));
  std::vector<Eigen::Vector3d> cloud;
  sensors.DownwardPointCloud(T_W_B * so.rig.T_B_Cd, 0.0, &cloud);
  ASSERT_EQ(cloud.size(), 20u * 15u);
  for (const Eigen::Vector3d& p : cloud) ASSERT_NEAR(p.z(), wavy(p.x(), p.y()), 1e-5);
  // Diver 3 m ahead of the forward camera: labelled pixels have the ellipsoid's depth.
  DiverState diver;
  const SE3d T_W_Cf = T_W_B * so.rig.T_B_Cf;
  diver.T_W_D =
      MakeSE3(Eigen::Matrix3d::Identity(), T_W_Cf.translation() + Eigen::Vector3d(3.0, 0, 0));
  cv::Mat labels, depth;
  sensors.ForwardImages(T_W_Cf, diver, 0.0, &labels, &depth);
  const PinholeCamera& cam = so.rig.forward_camera;
  // Centre pixel sees the ellipsoid's near tip along its x axis: depth 3 − 0.9.
  EXPECT_EQ(labels.at<std::uint16_t>(120, 160), 1);
  EXPECT_NEAR(depth.at<float>(120, 160), 2.1, 1e-3);
  // Extent: lateral semi-axis 0.35 m at 3 m ≈ 240·0.35/3 = 28 px either side.
  int diver_px = cv::countNonZero(labels == 1);
  EXPECT_GT(diver_px, 1500);
  EXPECT_EQ(labels.at<std::uint16_t>(120, 160 + 40), 0);
  EXPECT_EQ(labels.at<std::uint16_t>(120, 160 + 25), 1);
  EXPECT_EQ(depth.at<float>(10, 10), 0.0f);
  EXPECT_EQ(cam.width, labels.cols);
  // Terrain between camera and diver hides it.
  diver.T_W_D.translation() = Eigen::Vector3d(T_W_Cf.translation().x() + 3.0, 0.1, -6.0);
  sensors.ForwardImages(T_W_Cf, diver, 0.0, &labels, &depth);
  EXPECT_EQ(cv::countNonZero(labels == 1), 0);
}

TEST(DiverMission, FlatTerrainKeepsAltitudeAndFollowsTheDiver) {
  const DiverMissionResult r = RunMission(ShortMission(), kFlat, 5);
  const DiverMissionMetrics& m = r.metrics;
  EXPECT_EQ(m.steps, 1200u);
  EXPECT_LT(m.altitude_max_error_m, 0.1);  // steady state, t ≥ 30 s
  EXPECT_LT(m.altitude_rmse_m, 0.05);
  EXPECT_LT(m.tracker_rmse_m, 0.5);
  EXPECT_GT(m.diver_in_view_fraction, 0.5);
  EXPECT_LT(m.following_distance_rmse_m, 1.0);
  // The robot's y follows the diver's sinusoid (thesis Fig. 3.8): correlated and moving.
  const DiverMissionSample& last = r.samples.back();
  EXPECT_GT(last.T_W_B.translation().x(), 8.0);
  EXPECT_NEAR(last.T_W_B.translation().z(), -5.0 + 1.75, 0.1);
}

TEST(DiverMission, SinusoidalTerrainMeetsTheIssueTargets) {
  // Terrain ±1 m along x and ±0.5 m along y; diver on y = 2·sin(0.2x) (thesis Fig. 3.10).
  const TerrainHeightFn wavy = [](double x, double y) {
    return -5.0 + std::sin(0.3 * x) + 0.5 * std::sin(0.2 * y);
  };
  DiverMissionOptions o = ShortMission();
  o.diver.amplitude_m = 2.0;
  o.metrics_start_s = 20.0;
  const DiverMissionMetrics m = RunMission(o, wavy, 3).metrics;
  EXPECT_LT(m.altitude_rmse_m, 0.15);
  EXPECT_LT(m.tracker_rmse_m, 0.5);
  EXPECT_LT(m.following_distance_rmse_m, 1.0);
}

TEST(DiverMission, ThesisTrackerPresetDoesNotFollowTheDiver) {
  // Same mission with the published filter: K ≈ 0 freezes the track at the first detection,
  // so the robot parks behind that point while the diver swims away.
  DiverMissionOptions o = ShortMission();
  o.tracker = DiverTrackerOptions::ForPreset(TrackerPreset::kThesis);
  const DiverMissionResult r = RunMission(o, kFlat, 5);
  EXPECT_GT(r.metrics.tracker_rmse_m, 5.0);
  EXPECT_GT(r.metrics.following_distance_rmse_m, 5.0);
  const Eigen::Vector3d first_track = r.samples.front().track_W;
  EXPECT_LT((r.samples.back().track_W - first_track).norm(), 0.05);
}

TEST(DiverMission, SameSeedSameMissionDifferentSeedDifferentMission) {
  DiverMissionOptions o = ShortMission();
  o.duration_s = 20.0;
  o.metrics_start_s = 10.0;
  o.detector.miss_probability = 0.1;
  const DiverMissionResult a = RunMission(o, kFlat, 8), b = RunMission(o, kFlat, 8),
                           c = RunMission(o, kFlat, 9);
  ASSERT_EQ(a.samples.size(), b.samples.size());
  bool differs = false;
  for (std::size_t k = 0; k < a.samples.size(); ++k) {
    ASSERT_EQ(a.samples[k].T_W_B.matrix(), b.samples[k].T_W_B.matrix()) << k;
    ASSERT_EQ(a.samples[k].detection.detected, b.samples[k].detection.detected);
    ASSERT_EQ(a.samples[k].track_W, b.samples[k].track_W);
    differs |= a.samples[k].T_W_B.matrix() != c.samples[k].T_W_B.matrix();
  }
  EXPECT_TRUE(differs);
  EXPECT_EQ(a.metrics.altitude_rmse_m, b.metrics.altitude_rmse_m);
}

TEST(DiverMission, ImpossibleParametersGiveClearErrors) {
  auto message = [](const DiverMissionOptions& o, const TerrainHeightFn& terrain) {
    try {
      RunMission(o, terrain, 1);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  DiverMissionOptions o = ShortMission();
  o.trajectory.terrain_distance_m = -1.0;
  EXPECT_NE(message(o, kFlat).find("trajectory.terrain_distance_m"), std::string::npos);
  o = ShortMission();
  o.dt_s = 0.0;
  EXPECT_NE(message(o, kFlat).find("dt_s"), std::string::npos);
  o = ShortMission();
  o.diver.height_above_terrain_m = -0.5;
  EXPECT_NE(message(o, kFlat).find("diver.height_above_terrain_m"), std::string::npos);
  o = ShortMission();
  o.tracker.dt_s = 0.1;
  EXPECT_NE(message(o, kFlat).find("tracker.dt_s"), std::string::npos);
  o = ShortMission();
  const TerrainHeightFn island = [](double x, double) {
    return x < 5.0 ? -5.0 : std::numeric_limits<double>::quiet_NaN();
  };
  EXPECT_NE(message(o, island).find("no terrain under the diver path"), std::string::npos);
  // A robot start off the terrain is reported by name.
  o = ShortMission();
  o.robot_start_W.x() = -30.0;
  const TerrainHeightFn east = [](double x, double) {
    return x > -20.0 ? -5.0 : std::numeric_limits<double>::quiet_NaN();
  };
  EXPECT_NE(message(o, east).find("no terrain under robot_start_W"), std::string::npos);
  o = ShortMission();
  o.robot_start_W.z() = -6.0;
  EXPECT_NE(message(o, kFlat).find("below the terrain"), std::string::npos);
}

}  // namespace
}  // namespace reefmap
