#pragma once
// Analytic stand-in for rendered sensors, for tests and fast parameter studies.
//
// Downward camera: one ray per `downward_stride_px` pixels, intersected with the terrain height
// function by ray marching and bisection, with Gaussian depth noise from the elevation map's
// sensor model. Forward camera: the diver is an ellipsoid (body-frame semi-axes) rasterised
// exactly by ray–ellipsoid intersection; it is hidden when the terrain blocks the line of sight
// to its centre. Everything else in the forward image is open water (background label, depth 0):
// the terrain is not drawn there, so eq. 3.1's centre lines only see the diver.

#include <cstdint>
#include <random>

#include "reefmap/core/navigation/elevation_map.h"
#include "reefmap/core/navigation/mission_sensors.h"
#include "reefmap/core/navigation/terrain.h"

namespace reefmap {

struct AnalyticSensorsOptions {
  SensorRig rig;                  // cameras and mounting
  int downward_stride_px = 8;     // sample every n-th pixel of the downward camera
  double max_range_m = 8.0;       // downward rays end here, metres
  double march_step_m = 0.1;      // ray-marching step before bisection, metres
  PointNoiseOptions depth_noise;  // σ(z) of the downward points
  bool add_depth_noise = true;    // false: exact terrain points
  Eigen::Vector3d diver_semi_axes_m{0.9, 0.35, 0.25};  // diver ellipsoid, body x/y/z, metres
  std::uint16_t diver_class_id = 1;                    // label of diver pixels
  std::uint16_t background_class_id = 0;               // label of every other pixel

  Status Validate() const;
};

class AnalyticSensors : public MissionSensors {
 public:
  // options must Validate(); the generator is seeded by the caller and owned here.
  AnalyticSensors(const AnalyticSensorsOptions& options, TerrainHeightFn terrain,
                  std::uint64_t seed);

  const SensorRig& rig() const override { return options_.rig; }
  void DownwardPointCloud(const SE3d& T_W_Cd, double t_s,
                          std::vector<Eigen::Vector3d>* points_W) override;
  void ForwardImages(const SE3d& T_W_Cf, const DiverState& diver, double t_s, cv::Mat* labels,
                     cv::Mat* depth_m) override;

  // First terrain intersection along origin + t·direction, t ∈ (0, max_t]; false if none.
  bool IntersectTerrain(const Eigen::Vector3d& origin_W, const Eigen::Vector3d& direction_W,
                        double max_t, double* t) const;

 private:
  AnalyticSensorsOptions options_;
  TerrainHeightFn terrain_;
  std::mt19937_64 rng_;
};

}  // namespace reefmap
