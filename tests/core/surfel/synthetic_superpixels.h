#pragma once
// Ideal superpixels of a plane for surfel tests: the image is cut into square cells; each cell is
// one superpixel whose centre ray meets the plane n_W · p_W = offset_m. Lets the surfel pipeline
// be tested independently of SLIC.

#include <algorithm>
#include <cmath>

#include <opencv2/core.hpp>

#include "reefmap/core/frame.h"
#include "reefmap/core/geometry/pinhole_camera.h"
#include "reefmap/core/geometry/se3.h"
#include "reefmap/core/superpixel/superpixel.h"

namespace reefmap::testing {

inline SuperpixelImage MakePlaneSuperpixels(const PinholeCamera& camera, const SE3d& T_W_C,
                                            const Eigen::Vector3d& n_W, double offset_m,
                                            int cell_px = 8) {
  SuperpixelImage image;
  image.width = camera.width;
  image.height = camera.height;
  image.assignment.assign(static_cast<std::size_t>(camera.width) * camera.height, -1);
  const SE3d T_C_W = Inverse(T_W_C);
  // Plane in the camera frame: n_C · p_C = d_C.
  Eigen::Vector3d n_C = T_C_W.linear() * n_W.normalized();
  double d_C = offset_m / n_W.norm() + n_C.dot(T_C_W.translation());
  if (d_C > 0.0) {  // normal facing the camera: n_C · p_C < 0 for visible points
    n_C = -n_C;
    d_C = -d_C;
  }
  auto intersect = [&](double u, double v, Eigen::Vector3d* p) {
    const Eigen::Vector3d ray = camera.RayZ1(u, v);
    const double denom = n_C.dot(ray);
    if (std::abs(denom) < 1e-9) return false;
    const double t = d_C / denom;
    *p = ray * t;
    return t > 0.0;
  };
  for (int y0 = 0; y0 < camera.height; y0 += cell_px) {
    for (int x0 = 0; x0 < camera.width; x0 += cell_px) {
      const int x1 = std::min(x0 + cell_px, camera.width),
                y1 = std::min(y0 + cell_px, camera.height);
      const double uc = 0.5 * (x0 + x1 - 1), vc = 0.5 * (y0 + y1 - 1);
      Superpixel sp;
      Eigen::Vector3d p_C;
      if (!intersect(uc, vc, &p_C)) continue;
      double radius = 0.0;
      for (double u : {x0 - 0.5, x1 - 0.5}) {
        for (double v : {y0 - 0.5, y1 - 0.5}) {
          Eigen::Vector3d corner;
          if (intersect(u, v, &corner)) radius = std::max(radius, (corner - p_C).norm());
        }
      }
      sp.centre_px = Eigen::Vector2f(static_cast<float>(uc), static_cast<float>(vc));
      sp.mean_depth_m = static_cast<float>(p_C.z());
      sp.p_C = p_C.cast<float>();
      sp.n_C = n_C.cast<float>();
      sp.view_cos = static_cast<float>(std::abs(n_C.dot(p_C.normalized())));
      sp.radius_m = static_cast<float>(radius);
      sp.inlier_ratio = 1.0f;
      sp.num_pixels = sp.num_valid_depth = static_cast<std::uint32_t>((x1 - x0) * (y1 - y0));
      sp.r = static_cast<std::uint8_t>(x0 % 256);
      sp.g = static_cast<std::uint8_t>(y0 % 256);
      sp.b = 7;
      sp.valid = true;
      const auto index = static_cast<std::int32_t>(image.superpixels.size());
      image.superpixels.push_back(sp);
      for (int y = y0; y < y1; ++y) {
        for (int x = x0; x < x1; ++x)
          image.assignment[static_cast<std::size_t>(y) * camera.width + x] = index;
      }
    }
  }
  return image;
}

// A small camera for fast tests (default 160×120).
inline PinholeCamera SmallCamera(int width = 160, int height = 120) {
  PinholeCamera camera;
  camera.width = width;
  camera.height = height;
  camera.fx = camera.fy = 525.0 * width / 640.0;  // the 640×480 Kinect camera, scaled
  camera.cx = 0.5 * (width - 1);
  camera.cy = 0.5 * (height - 1);
  return camera;
}

// A frame for IntegrateSuperpixels: index, stamp (0.1 s per index) and pose; the depth image
// (all missing) only gives the camera size.
inline Frame PosedFrame(std::size_t index, const SE3d& T_W_C, const PinholeCamera& camera) {
  Frame f;
  f.index = index;
  f.stamp = 0.1 * static_cast<double>(index);
  f.T_W_C = T_W_C;
  f.has_pose = true;
  f.depth_m = cv::Mat(camera.height, camera.width, CV_32FC1, cv::Scalar(0.0f));
  return f;
}

// Camera pose T_W_C from its centre and orientation (identity: looking along +z_W).
inline SE3d Pose(const Eigen::Vector3d& position,
                 const Eigen::Matrix3d& R_W_C = Eigen::Matrix3d::Identity()) {
  return MakeSE3(R_W_C, position);
}

}  // namespace reefmap::testing
