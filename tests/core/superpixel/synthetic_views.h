#pragma once
// Analytically rendered RGB-D views for the superpixel tests: planes, a sphere, textures.

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "reefmap/core/geometry/pinhole_camera.h"

namespace reefmap::testing {

inline PinholeCamera SmallCamera(int width = 160, int height = 120, double f = 150.0) {
  PinholeCamera camera;
  camera.fx = f;
  camera.fy = f;
  camera.width = width;
  camera.height = height;
  camera.cx = (width - 1) / 2.0;
  camera.cy = (height - 1) / 2.0;
  return camera;
}

// Depth of the plane n·p = offset seen through every pixel; 0 where the ray misses it.
inline cv::Mat RenderPlaneDepth(const PinholeCamera& camera, const Eigen::Vector3d& normal,
                                double offset) {
  cv::Mat depth(camera.height, camera.width, CV_32FC1);
  for (int y = 0; y < camera.height; ++y) {
    for (int x = 0; x < camera.width; ++x) {
      const double t = offset / normal.dot(camera.RayZ1(x, y));
      depth.at<float>(y, x) = t > 0.0 && std::isfinite(t) ? static_cast<float>(t) : 0.0f;
    }
  }
  return depth;
}

// Overwrites `depth` with the nearer hit of a sphere; `on_sphere` (CV_8U) marks those pixels.
inline void RenderSphere(const PinholeCamera& camera, const Eigen::Vector3d& centre, double radius,
                         cv::Mat* depth, cv::Mat* on_sphere) {
  *on_sphere = cv::Mat::zeros(camera.height, camera.width, CV_8UC1);
  for (int y = 0; y < camera.height; ++y) {
    for (int x = 0; x < camera.width; ++x) {
      const Eigen::Vector3d r = camera.RayZ1(x, y);
      // |t·r − c|² = R²  →  a t² − 2 b t + c = 0
      const double a = r.squaredNorm();
      const double b = r.dot(centre);
      const double c = centre.squaredNorm() - radius * radius;
      const double disc = b * b - a * c;
      if (disc < 0.0) continue;
      const double t = (b - std::sqrt(disc)) / a;
      if (t <= 0.0) continue;
      depth->at<float>(y, x) = static_cast<float>(t);
      on_sphere->at<std::uint8_t>(y, x) = 1;
    }
  }
}

// RGB image of vertical stripes (period in pixels) with mild per-pixel noise from `seed`.
inline cv::Mat StripeTexture(int width, int height, int period_px, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int> noise(-3, 3);
  cv::Mat rgb(height, width, CV_8UC3);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const int base = (x / period_px) % 2 == 0 ? 90 : 160;
      const int v = base + noise(rng);
      rgb.at<cv::Vec3b>(y, x) = cv::Vec3b(v, v + 10, v - 10);
    }
  }
  return rgb;
}

// Fully random colours: a hard case for the assignment (many near-ties and close calls).
inline cv::Mat RandomTexture(int width, int height, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int> value(0, 255);
  cv::Mat rgb(height, width, CV_8UC3);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      rgb.at<cv::Vec3b>(y, x) = cv::Vec3b(value(rng), value(rng), value(rng));
    }
  }
  return rgb;
}

// Adds N(0, sigma) noise to every valid depth and replaces a fraction by gross outliers.
inline void AddDepthNoise(cv::Mat* depth, double sigma_m, double outlier_fraction,
                          double outlier_offset_m, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, sigma_m);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int y = 0; y < depth->rows; ++y) {
    for (int x = 0; x < depth->cols; ++x) {
      float& z = depth->at<float>(y, x);
      if (!(z > 0.0f)) continue;
      z = static_cast<float>(z + noise(rng));
      if (unit(rng) < outlier_fraction) z = static_cast<float>(z + outlier_offset_m);
    }
  }
}

}  // namespace reefmap::testing
