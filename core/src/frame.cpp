#include "reefmap/core/frame.h"

#include <sstream>

namespace reefmap {
namespace {

Status CheckImage(const cv::Mat& image, const char* name, int expected_type, bool any_channels,
                  const PinholeCamera& camera, std::size_t index) {
  std::ostringstream msg;
  msg << "frame " << index << ": " << name << " image ";
  if (image.cols != camera.width || image.rows != camera.height) {
    msg << "is " << image.cols << "x" << image.rows << ", camera expects " << camera.width << "x"
        << camera.height;
    return Status::Error(msg.str());
  }
  const bool type_ok = any_channels ? image.depth() == CV_MAT_DEPTH(expected_type)
                                    : image.type() == expected_type;
  if (!type_ok) {
    msg << "has OpenCV type " << image.type() << ", expected " << expected_type;
    return Status::Error(msg.str());
  }
  return Status::Ok();
}

}  // namespace

Status Frame::Validate(const PinholeCamera& camera) const {
  if (depth_m.empty()) return Status::Error("frame " + std::to_string(index) + ": no depth image");
  Status s = CheckImage(depth_m, "depth", CV_32FC1, false, camera, index);
  if (s.ok() && !rgb.empty()) s = CheckImage(rgb, "rgb", CV_8UC3, false, camera, index);
  if (s.ok() && !labels.empty()) s = CheckImage(labels, "labels", CV_16UC1, false, camera, index);
  if (s.ok() && !gt_labels.empty()) {
    s = CheckImage(gt_labels, "gt_labels", CV_16UC1, false, camera, index);
  }
  if (s.ok() && !probabilities.empty()) {
    s = CheckImage(probabilities, "probabilities", CV_32FC1, true, camera, index);
  }
  if (s.ok() && has_pose && !IsFinite(T_W_C)) {
    s = Status::Error("frame " + std::to_string(index) + ": pose T_W_C is not finite");
  }
  return s;
}

Status Frame::ValidatePose() const {
  const std::string where = "frame " + std::to_string(index) + ": ";
  if (!has_pose) return Status::Error(where + "no pose (has_pose is false)");
  if (!IsFinite(T_W_C)) return Status::Error(where + "pose T_W_C is not finite");
  if (T_W_C_gt && !IsFinite(*T_W_C_gt)) {
    return Status::Error(where + "ground-truth pose T_W_C_gt is not finite");
  }
  return Status::Ok();
}

Status Frame::ValidateForIntegration(const PinholeCamera& camera) const {
  const Status pose = ValidatePose();
  return pose.ok() ? Validate(camera) : pose;
}

}  // namespace reefmap
