#include "reefmap/core/navigation/diver_detector.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "reefmap/core/option_checks.h"

namespace reefmap {

Status DiverDetectorOptions::Validate() const {
  if (min_pixels < 1) return Status::Error("min_pixels must be >= 1");
  REEFMAP_RETURN_IF_ERROR(NonNegative(box_noise_sigma_px, "box_noise_sigma_px"));
  if (!(miss_probability >= 0.0 && miss_probability <= 1.0))
    return Status::Error("miss_probability must be in [0, 1]");
  if (!(false_positive_probability >= 0.0 && false_positive_probability <= 1.0))
    return Status::Error("false_positive_probability must be in [0, 1]");
  if (false_positive_min_size_px < 1 || false_positive_max_size_px < false_positive_min_size_px)
    return Status::Error(
        "false_positive_min_size_px must be >= 1 and <= false_positive_max_size_px");
  REEFMAP_RETURN_IF_ERROR(Positive(max_depth_m, "max_depth_m"));
  if (!std::isfinite(surface_to_centre_m))
    return Status::Error("surface_to_centre_m must be finite");
  return Status::Ok();
}

namespace {

void CheckImages(const cv::Mat& labels, const cv::Mat& depth_m, const PinholeCamera& camera) {
  auto size = [](const cv::Mat& m) {
    return std::to_string(m.cols) + "x" + std::to_string(m.rows);
  };
  const std::string expected = std::to_string(camera.width) + "x" + std::to_string(camera.height);
  if (labels.type() != CV_16UC1) throw InputError("diver detector: label image must be CV_16UC1");
  if (depth_m.type() != CV_32FC1)
    throw InputError("diver detector: depth image must be CV_32FC1 metres");
  if (labels.cols != camera.width || labels.rows != camera.height)
    throw InputError("diver detector: label image is " + size(labels) + ", camera is " + expected);
  if (depth_m.cols != camera.width || depth_m.rows != camera.height)
    throw InputError("diver detector: depth image is " + size(depth_m) + ", camera is " + expected);
}

}  // namespace

int CentreLineMean(const cv::Mat& depth_m, const PinholeCamera& camera, const SE3d& T_W_C,
                   const BoundingBox& box, double max_depth_m, double surface_to_centre_m,
                   Eigen::Vector3d* mean_W, const cv::Mat* mask_labels,
                   std::uint16_t mask_class_id) {
  if (box.empty()) return 0;
  const int uc = (box.x_min + box.x_max) / 2;
  const int vc = (box.y_min + box.y_max) / 2;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  int n = 0;
  auto add = [&](int u, int v) {
    const float z = depth_m.at<float>(v, u);
    if (!(z > 0.0f) || !(z <= max_depth_m)) return;
    if (mask_labels && mask_labels->at<std::uint16_t>(v, u) != mask_class_id) return;
    sum += camera.BackProject(u, v, z);
    ++n;
  };
  for (int v = box.y_min; v <= box.y_max; ++v) add(uc, v);
  for (int u = box.x_min; u <= box.x_max; ++u) {
    if (u != uc) add(u, vc);  // the centre pixel belongs to both lines but is one point
  }
  if (n == 0) return 0;
  const Eigen::Vector3d mean_C = sum / n;
  *mean_W = T_W_C * (mean_C + surface_to_centre_m * mean_C.normalized());
  return n;
}

DiverDetection DetectDiver(const cv::Mat& labels, const cv::Mat& depth_m,
                           const PinholeCamera& camera, const SE3d& T_W_C,
                           const DiverDetectorOptions& options, std::mt19937_64* rng) {
  CheckImages(labels, depth_m, camera);
  DiverDetection det;
  BoundingBox box;
  box.x_min = labels.cols;
  box.y_min = labels.rows;
  for (int v = 0; v < labels.rows; ++v) {
    const std::uint16_t* row = labels.ptr<std::uint16_t>(v);
    for (int u = 0; u < labels.cols; ++u) {
      if (row[u] != options.diver_class_id) continue;
      ++det.diver_pixels;
      box.x_min = std::min(box.x_min, u);
      box.x_max = std::max(box.x_max, u);
      box.y_min = std::min(box.y_min, v);
      box.y_max = std::max(box.y_max, v);
    }
  }
  // Every random draw happens every frame, so the stream (and thus a mission) does not depend on
  // which branch was taken earlier.
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::normal_distribution<double> normal(0.0, 1.0);
  const double miss_draw = uniform(*rng);
  const double fp_draw = uniform(*rng);
  double edge_noise[4];
  for (double& e : edge_noise) e = normal(*rng) * options.box_noise_sigma_px;
  const double fp_u = uniform(*rng), fp_v = uniform(*rng), fp_w = uniform(*rng),
               fp_h = uniform(*rng);

  const bool visible = det.diver_pixels >= options.min_pixels;
  if (visible && miss_draw >= options.miss_probability) {
    det.detected = true;
  } else if (!visible && fp_draw < options.false_positive_probability) {
    det.detected = true;
    det.false_positive = true;
    const int span = options.false_positive_max_size_px - options.false_positive_min_size_px;
    const int w = std::min(labels.cols, options.false_positive_min_size_px +
                                            static_cast<int>(std::floor(fp_w * (span + 1))));
    const int h = std::min(labels.rows, options.false_positive_min_size_px +
                                            static_cast<int>(std::floor(fp_h * (span + 1))));
    box.x_min =
        std::min(labels.cols - w, static_cast<int>(std::floor(fp_u * (labels.cols - w + 1))));
    box.y_min =
        std::min(labels.rows - h, static_cast<int>(std::floor(fp_v * (labels.rows - h + 1))));
    box.x_max = box.x_min + w - 1;
    box.y_max = box.y_min + h - 1;
  }
  if (!det.detected) return det;

  auto noisy = [&](int value, double noise, int limit) {
    return std::clamp(static_cast<int>(std::lround(value + noise)), 0, limit - 1);
  };
  det.box.x_min = noisy(box.x_min, edge_noise[0], labels.cols);
  det.box.x_max = noisy(box.x_max, edge_noise[1], labels.cols);
  det.box.y_min = noisy(box.y_min, edge_noise[2], labels.rows);
  det.box.y_max = noisy(box.y_max, edge_noise[3], labels.rows);
  if (det.box.empty()) std::swap(det.box.x_min, det.box.x_max);
  if (det.box.empty()) std::swap(det.box.y_min, det.box.y_max);
  det.num_points = CentreLineMean(depth_m, camera, T_W_C, det.box, options.max_depth_m,
                                  options.surface_to_centre_m, &det.p_W,
                                  // A false positive's "mask" is its whole box.
                                  options.centre_line_pixels == CentreLinePixels::kDiverMask &&
                                          !det.false_positive
                                      ? &labels
                                      : nullptr,
                                  options.diver_class_id);
  det.has_measurement = det.num_points > 0;
  return det;
}

}  // namespace reefmap
