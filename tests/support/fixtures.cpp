#include "support/fixtures.h"

#include <cmath>

namespace reefmap::testing {

SE3d SyntheticPose(double t) {
  const double a = 0.5 * t;
  const Eigen::Matrix3d R =
      (Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitX()))
          .toRotationMatrix();
  return MakeSE3(R, Eigen::Vector3d(std::cos(a), std::sin(a), 0.2 * t));
}

Frame StripedPlaneFrame(const PinholeCamera& camera, float depth_m, int stripe_px,
                        std::size_t index, const SE3d& T_W_C) {
  Frame f;
  f.index = index;
  f.stamp = 0.1 * static_cast<double>(index);
  f.T_W_C = T_W_C;
  f.has_pose = true;
  f.depth_m = cv::Mat(camera.height, camera.width, CV_32FC1, cv::Scalar(depth_m));
  f.rgb = cv::Mat(camera.height, camera.width, CV_8UC3);
  for (int y = 0; y < camera.height; ++y) {
    for (int x = 0; x < camera.width; ++x) {
      const std::uint8_t v = (x / stripe_px) % 2 ? 200 : 60;
      f.rgb.at<cv::Vec3b>(y, x) = cv::Vec3b(v, 100, 255 - v);
    }
  }
  return f;
}

ClassList TwoClasses() {
  return ClassList({{0, "background", 120, 120, 120}, {1, "blue_object", 20, 40, 220}});
}

PinholeCamera HalfKinectCamera() {
  PinholeCamera camera;
  camera.width = 320;
  camera.height = 240;
  camera.fx = camera.fy = 262.5;
  camera.cx = 159.5;
  camera.cy = 119.5;
  return camera;
}

Frame MakeSyntheticFrame(const PinholeCamera& camera, std::size_t index, double stamp,
                         const std::vector<std::uint16_t>& class_ids) {
  Frame f;
  f.index = index;
  f.stamp = stamp;
  f.rgb = cv::Mat(camera.height, camera.width, CV_8UC3);
  f.depth_m = cv::Mat(camera.height, camera.width, CV_32FC1);
  if (!class_ids.empty()) f.labels = cv::Mat(camera.height, camera.width, CV_16UC1);
  for (int v = 0; v < camera.height; ++v) {
    for (int u = 0; u < camera.width; ++u) {
      f.rgb.at<cv::Vec3b>(v, u) = cv::Vec3b(static_cast<uchar>((u * 4 + index) % 256),
                                            static_cast<uchar>((v * 5) % 256),
                                            static_cast<uchar>((u + v + 7 * index) % 256));
      const double z = 1.0 + 0.01 * u + 0.005 * v + 0.1 * static_cast<double>(index);
      f.depth_m.at<float>(v, u) = static_cast<float>(std::round(z * 5000.0) / 5000.0);
      if (!class_ids.empty()) {
        f.labels.at<std::uint16_t>(v, u) = class_ids[(u / 8 + v / 8 + index) % class_ids.size()];
      }
    }
  }
  f.depth_m.at<float>(0, 0) = 0.0f;  // one missing pixel
  f.T_W_C = SyntheticPose(stamp);
  f.has_pose = true;
  return f;
}

}  // namespace reefmap::testing
