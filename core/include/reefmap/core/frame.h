#pragma once
// One RGB-D frame as every mapper receives it.

#include <cstdint>
#include <optional>
#include <string>

#include <opencv2/core.hpp>

#include "reefmap/core/geometry/pinhole_camera.h"
#include "reefmap/core/geometry/se3.h"

namespace reefmap {

// Depth values ≤ 0, NaN or inf mean "no measurement". Readers write 0 for missing depth;
// consumers must treat all three as invalid.
inline bool IsValidDepth(float z) { return z > 0.0f && z < 1e30f; }  // false for NaN and inf

struct Frame {
  std::size_t index = 0;       // position in the sequence (0-based, after association)
  double stamp = 0.0;          // seconds
  cv::Mat rgb;                 // CV_8UC3, RGB channel order (not OpenCV's BGR)
  cv::Mat depth_m;             // CV_32FC1, z-depth in metres along the optical axis; 0 = missing
  cv::Mat labels;              // optional CV_16UC1 class ids (segmentation input), kUnknownClassId = none
  cv::Mat probabilities;       // optional CV_32FC(n): per-pixel class probabilities in ClassList order
  cv::Mat gt_labels;           // optional CV_16UC1 ground-truth class ids (evaluation only)
  SE3d T_W_C = SE3d::Identity();  // camera-to-world pose the mapper should use
  bool has_pose = false;          // false when no pose is known for this stamp
  std::optional<SE3d> T_W_C_gt;   // exact pose when T_W_C comes from a drifting source
  std::string rgb_path, depth_path, labels_path;  // provenance, for error messages

  int width() const { return depth_m.cols; }
  int height() const { return depth_m.rows; }

  // Checks image types and sizes against the camera; the message names the frame and image.
  Status Validate(const PinholeCamera& camera) const;

  // A pose is present and finite (as is T_W_C_gt when set); the message names the frame.
  Status ValidatePose() const;

  // What every mapper requires before integrating: ValidatePose() and Validate().
  Status ValidateForIntegration(const PinholeCamera& camera) const;
};

}  // namespace reefmap
