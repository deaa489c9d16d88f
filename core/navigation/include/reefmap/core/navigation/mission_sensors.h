#pragma once
// The sensor interface of the closed-loop mission: a downward camera feeding the elevation map
// and a forward camera feeding the diver detector (thesis §3.4: two stereo cameras).
//
// The mission runner only sees this interface, so the analytic implementation in
// analytic_sensors.h (for tests and fast studies) and a raycast renderer (datasets/render) are
// interchangeable. Calls happen once per control step, never per pixel.

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <vector>

#include "reefmap/core/geometry/pinhole_camera.h"
#include "reefmap/core/geometry/se3.h"
#include "reefmap/core/navigation/diver_path.h"
#include "reefmap/core/status.h"

namespace reefmap {

// Camera intrinsics and mounting on the AUV body (x forward, y left, z up).
struct SensorRig {
  PinholeCamera forward_camera{240.0, 240.0, 159.5, 119.5, 320, 240};   // diver detection
  PinholeCamera downward_camera{240.0, 240.0, 159.5, 119.5, 320, 240};  // elevation map
  // Forward camera: optical axis (camera z) along body x, image u along −body y, v along −body z.
  SE3d T_B_Cf = MakeSE3((Eigen::Matrix3d() << 0, 0, 1, -1, 0, 0, 0, -1, 0).finished(),
                        Eigen::Vector3d(0.2, 0.0, 0.0));
  // Downward camera: optical axis along −body z, image u along −body y, v along −body x.
  SE3d T_B_Cd = MakeSE3((Eigen::Matrix3d() << 0, -1, 0, -1, 0, 0, 0, 0, -1).finished(),
                        Eigen::Vector3d(0.0, 0.0, -0.1));

  Status Validate() const;
};

class MissionSensors {
 public:
  virtual ~MissionSensors() = default;

  virtual const SensorRig& rig() const = 0;

  // Moves the diver for the measurements that follow, so that every camera of the step sees it
  // where it is (a rendered scene shows it in the downward camera too). Sensors without a
  // diver model ignore it; ForwardImages places the diver it is given as well.
  virtual void PlaceDiver(const DiverState& /*diver*/) {}

  // World-frame points measured by the downward camera at pose T_W_Cd at time t.
  virtual void DownwardPointCloud(const SE3d& T_W_Cd, double t_s,
                                  std::vector<Eigen::Vector3d>* points_W) = 0;

  // Forward camera images at pose T_W_Cf with the diver at `diver`: labels CV_16UC1 (diver
  // pixels carry the detector's diver class id), depth CV_32FC1 metres (0 = no return). Sizes
  // are rig().forward_camera's.
  virtual void ForwardImages(const SE3d& T_W_Cf, const DiverState& diver, double t_s,
                             cv::Mat* labels, cv::Mat* depth_m) = 0;
};

}  // namespace reefmap
