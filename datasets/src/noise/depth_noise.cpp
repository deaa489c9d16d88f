#include "reefmap/datasets/noise/depth_noise.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "reefmap/core/frame.h"
#include "reefmap/core/option_checks.h"

namespace reefmap {
namespace {

constexpr double kHalfPi = 1.57079632679489661923;

// Depth at (u, v) by bilinear interpolation; falls back to the nearest pixel next to a hole or
// an edge of the image, where interpolating would invent surfaces.
float SampleBilinear(const cv::Mat& depth, double u, double v) {
  const int u0 = static_cast<int>(std::floor(u)), v0 = static_cast<int>(std::floor(v));
  const int un = std::clamp(static_cast<int>(std::lround(u)), 0, depth.cols - 1);
  const int vn = std::clamp(static_cast<int>(std::lround(v)), 0, depth.rows - 1);
  if (u0 < 0 || v0 < 0 || u0 + 1 >= depth.cols || v0 + 1 >= depth.rows) return depth.at<float>(vn, un);
  const float a = depth.at<float>(v0, u0), b = depth.at<float>(v0, u0 + 1);
  const float c = depth.at<float>(v0 + 1, u0), d = depth.at<float>(v0 + 1, u0 + 1);
  if (!IsValidDepth(a) || !IsValidDepth(b) || !IsValidDepth(c) || !IsValidDepth(d)) {
    return depth.at<float>(vn, un);
  }
  const float tu = static_cast<float>(u - u0), tv = static_cast<float>(v - v0);
  return (a * (1 - tu) + b * tu) * (1 - tv) + (c * (1 - tu) + d * tu) * tv;
}

}  // namespace

Status DepthNoiseOptions::Validate() const {
  REEFMAP_RETURN_IF_ERROR(NonNegative(min_depth_m, "min_depth_m"));
  if (!(max_depth_m > min_depth_m)) return Status::Error("max_depth_m must be greater than min_depth_m");
  if (!(max_incidence_deg > 0.0 && max_incidence_deg <= 90.0)) {
    return Status::Error("max_incidence_deg must lie in (0, 90]");
  }
  for (auto [v, field] : {std::pair{axial_base_m, "axial_base_m"},
                          {axial_quadratic_m, "axial_quadratic_m"},
                          {axial_angle_m, "axial_angle_m"}, {lateral_base_px, "lateral_base_px"},
                          {lateral_angle_px, "lateral_angle_px"},
                          {disparity_sigma_px, "disparity_sigma_px"},
                          {jitter_sigma_px, "jitter_sigma_px"}, {focal_px, "focal_px"}}) {
    REEFMAP_RETURN_IF_ERROR(NonNegative(v, field));
  }
  if (!std::isfinite(axial_offset_m)) return Status::Error("axial_offset_m must be finite");
  if (!(baseline_m > 0.0) || !std::isfinite(baseline_m)) {
    return Status::Error("baseline_m must be finite and > 0");
  }
  if (subpixel_levels < 0) return Status::Error("subpixel_levels must be >= 0 (0 = no quantisation)");
  return Status::Ok();
}

cv::Mat ApplyDepthNoise(const cv::Mat& depth_m, const cv::Mat& normals_C,
                        const PinholeCamera& camera, const DepthNoiseOptions& o,
                        std::mt19937_64& rng, DepthNoiseSummary* summary) {
  o.Validate().WithContext("depth_noise.").ThrowIfError();
  if (depth_m.type() != CV_32FC1) throw InputError("depth noise: depth image must be CV_32FC1");
  if (depth_m.cols != camera.width || depth_m.rows != camera.height) {
    throw InputError("depth noise: depth image size differs from the camera");
  }
  const bool has_normals = !normals_C.empty();
  if (has_normals && (normals_C.type() != CV_32FC3 || normals_C.size() != depth_m.size())) {
    throw InputError("depth noise: normals must be CV_32FC3 of the depth image's size");
  }
  const double max_theta = o.max_incidence_deg * kHalfPi / 90.0;
  const double fb = (o.focal_px > 0.0 ? o.focal_px : std::abs(camera.fx)) * o.baseline_m;
  std::normal_distribution<double> gauss(0.0, 1.0);
  DepthNoiseSummary s;
  cv::Mat out(depth_m.size(), CV_32FC1, cv::Scalar(0));

  for (int v = 0; v < depth_m.rows; ++v) {
    const float* in_row = depth_m.ptr<float>(v);
    float* out_row = out.ptr<float>(v);
    for (int u = 0; u < depth_m.cols; ++u) {
      const float z_true = in_row[u];
      if (!IsValidDepth(z_true)) continue;
      ++s.valid_in;
      if (z_true < o.min_depth_m || z_true > o.max_depth_m) {
        ++s.dropped_range;
        continue;
      }
      double theta = 0.0;
      if (has_normals) {
        const cv::Vec3f n = normals_C.at<cv::Vec3f>(v, u);
        const Eigen::Vector3d ray = camera.RayZ1(u, v).normalized();
        const double cos_theta = std::abs(n[0] * ray.x() + n[1] * ray.y() + n[2] * ray.z());
        theta = std::acos(std::min(1.0, cos_theta));
      }
      if (theta > max_theta) {
        ++s.dropped_grazing;
        continue;
      }
      const double grazing = theta / (kHalfPi - theta);
      double z = z_true;
      switch (o.model) {
        case DepthNoiseModel::kNone:
          break;
        case DepthNoiseModel::kKinect: {
          const double sigma_l = o.lateral_base_px + o.lateral_angle_px * grazing;
          const int us = std::clamp(static_cast<int>(std::lround(u + sigma_l * gauss(rng))), 0, depth_m.cols - 1);
          const int vs = std::clamp(static_cast<int>(std::lround(v + sigma_l * gauss(rng))), 0, depth_m.rows - 1);
          const float z_lateral = depth_m.at<float>(vs, us);
          if (!IsValidDepth(z_lateral)) {
            z = 0.0;  // the displaced reading fell off the surface
            break;
          }
          const double dz = z_lateral - o.axial_offset_m;
          const double sigma_z = o.axial_base_m + o.axial_quadratic_m * dz * dz +
                                 o.axial_angle_m / std::sqrt(z_lateral) * grazing * grazing;
          z = z_lateral + sigma_z * gauss(rng);
          break;
        }
        case DepthNoiseModel::kStereo:
        case DepthNoiseModel::kIclNuim: {
          double z_sampled = z_true;
          if (o.model == DepthNoiseModel::kIclNuim) {
            const double du = o.jitter_sigma_px * gauss(rng), dv = o.jitter_sigma_px * gauss(rng);
            z_sampled = SampleBilinear(depth_m, u + du, v + dv);
            if (!IsValidDepth(static_cast<float>(z_sampled))) {
              z = 0.0;
              break;
            }
          }
          double d = fb / z_sampled + o.disparity_sigma_px * gauss(rng);
          if (o.subpixel_levels > 0) d = std::round(d * o.subpixel_levels) / o.subpixel_levels;
          z = d > 0.0 ? fb / d : 0.0;
          break;
        }
      }
      if (z > 0.0 && std::isfinite(z)) {
        out_row[u] = static_cast<float>(z);
        ++s.valid_out;
      }
    }
  }
  if (summary) *summary = s;
  return out;
}

}  // namespace reefmap
