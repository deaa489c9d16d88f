#pragma once
// Pinhole camera model without distortion.
//
// Pixel coordinates (u, v) have their origin at the centre of the top-left pixel, u to the right,
// v down. A point p_C in the camera frame projects to u = fx·x/z + cx, v = fy·y/z + cy. A negative
// fy is legal: ICL-NUIM uses fy = −480 because its camera frame has y pointing up.

#include <Eigen/Core>

#include "reefmap/core/status.h"

namespace reefmap {

struct PinholeCamera {
  double fx = 525.0;  // focal length along u, pixels (must be non-zero)
  double fy = 525.0;  // focal length along v, pixels (non-zero; negative for y-up frames)
  double cx = 319.5;  // principal point u, pixels
  double cy = 239.5;  // principal point v, pixels
  int width = 640;    // image width, pixels
  int height = 480;   // image height, pixels

  Status Validate() const;

  // Projects p_C (z > 0 required; returns false otherwise) to pixel coordinates.
  bool Project(const Eigen::Vector3d& p_C, Eigen::Vector2d* uv) const {
    if (!(p_C.z() > 0.0)) return false;
    const double inv_z = 1.0 / p_C.z();
    *uv = Eigen::Vector2d(fx * p_C.x() * inv_z + cx, fy * p_C.y() * inv_z + cy);
    return true;
  }

  // Back-projects pixel (u, v) with z-depth z (metres) into the camera frame.
  Eigen::Vector3d BackProject(double u, double v, double z) const {
    return Eigen::Vector3d((u - cx) / fx * z, (v - cy) / fy * z, z);
  }

  // Direction of the ray through pixel (u, v), scaled so that its z component is 1.
  Eigen::Vector3d RayZ1(double u, double v) const { return BackProject(u, v, 1.0); }

  // True if (u, v) lies inside the image, i.e. rounds to a valid pixel index.
  bool InImage(const Eigen::Vector2d& uv) const {
    return uv.x() > -0.5 && uv.y() > -0.5 && uv.x() < width - 0.5 && uv.y() < height - 0.5;
  }

  // Converts a Euclidean ray length (camera centre to surface) to z-depth for pixel (u, v).
  double RangeToDepth(double u, double v, double range) const {
    return range / RayZ1(u, v).norm();
  }

  // Same camera for an image scaled by `factor` (e.g. 0.5 for half resolution).
  PinholeCamera Scaled(double factor) const;

  bool operator==(const PinholeCamera& o) const {
    return fx == o.fx && fy == o.fy && cx == o.cx && cy == o.cy && width == o.width &&
           height == o.height;
  }
};

}  // namespace reefmap
