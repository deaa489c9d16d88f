#pragma once
// Analytic test scene of the baseline suites: the horizontal plane z_W = kPlaneZ seen from
// above by a small camera at a few poses. Depth is ray-plane intersection, exact in float;
// pixels whose plane point has x_W < 0 are class 0 ("background"), the others class 1.

#include <cmath>
#include <limits>
#include <vector>

#include <Eigen/Geometry>

#include "reefmap/core/frame.h"
#include "reefmap/core/geometry/pinhole_camera.h"

namespace reefmap::testing {

// Off the voxel grid lines (multiples of 1, 2, 4, 5 cm) so no centre sits on the plane.
inline constexpr double kPlaneZ = 0.013;

inline PinholeCamera PlaneCamera() {
  PinholeCamera camera;
  camera.fx = 60.0;
  camera.fy = 60.0;
  camera.cx = 31.5;
  camera.cy = 23.5;
  camera.width = 64;
  camera.height = 48;
  return camera;
}

// Camera i of the scene: about 1 m above the plane looking straight down, shifted and tilted
// by a few degrees per frame. Camera z points along −z_W.
inline SE3d PlanePose(int i) {
  const Eigen::Matrix3d down = (Eigen::Matrix3d() << 1, 0, 0, 0, -1, 0, 0, 0, -1).finished();
  const double tilt = 0.04 * std::sin(1.3 * i);
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(tilt, Eigen::Vector3d::UnitX()).toRotationMatrix() *
      Eigen::AngleAxisd(-0.5 * tilt, Eigen::Vector3d::UnitY()).toRotationMatrix() * down;
  SE3d T = SE3d::Identity();
  T.linear() = R;
  T.translation() = Eigen::Vector3d(0.03 * std::cos(0.7 * i), 0.02 * std::sin(0.9 * i),
                                    1.0 + 0.02 * i);
  return T;
}

// Frame i: depth of the plane, labels and rgb by half, pose PlanePose(i).
inline Frame PlaneFrame(const PinholeCamera& camera, int i, bool with_labels = true) {
  Frame f;
  f.index = std::size_t(i);
  f.stamp = 0.1 * i;
  f.T_W_C = PlanePose(i);
  f.has_pose = true;
  f.depth_m = cv::Mat(camera.height, camera.width, CV_32FC1, cv::Scalar(0.0f));
  f.rgb = cv::Mat(camera.height, camera.width, CV_8UC3, cv::Scalar(0, 0, 0));
  if (with_labels) f.labels = cv::Mat(camera.height, camera.width, CV_16UC1, cv::Scalar(0));
  const Eigen::Matrix3d R = f.T_W_C.rotation();
  const Eigen::Vector3d o = f.T_W_C.translation();
  for (int v = 0; v < camera.height; ++v) {
    for (int u = 0; u < camera.width; ++u) {
      const Eigen::Vector3d r_W = R * camera.RayZ1(u, v);  // z_C = 1 along the ray
      const double t = (kPlaneZ - o.z()) / r_W.z();         // equals the z-depth
      if (!(t > 0.0)) continue;
      const Eigen::Vector3d p_W = o + t * r_W;
      f.depth_m.at<float>(v, u) = float(t);
      const bool right = p_W.x() >= 0.0;
      f.rgb.at<cv::Vec3b>(v, u) = right ? cv::Vec3b(20, 40, 220) : cv::Vec3b(120, 120, 120);
      if (with_labels) f.labels.at<std::uint16_t>(v, u) = right ? 1 : 0;
    }
  }
  return f;
}

// A frame without a single valid depth (zeros, NaN and inf), pose of frame i.
inline Frame EmptyFrame(const PinholeCamera& camera, int i) {
  Frame f = PlaneFrame(camera, i);
  for (int v = 0; v < camera.height; ++v) {
    for (int u = 0; u < camera.width; ++u) {
      const int kind = (u + v) % 3;
      f.depth_m.at<float>(v, u) = kind == 0   ? 0.0f
                                  : kind == 1 ? std::numeric_limits<float>::quiet_NaN()
                                              : std::numeric_limits<float>::infinity();
    }
  }
  return f;
}

// Inner rectangle every pose sees: |x| < 0.3, |y| < 0.2 (the camera footprint is ±0.53 × ±0.4 m).
inline bool InObservedRegion(const Eigen::Vector3f& p_W, float margin = 0.0f) {
  return std::abs(p_W.x()) < 0.3f - margin && std::abs(p_W.y()) < 0.2f - margin;
}

}  // namespace reefmap::testing
