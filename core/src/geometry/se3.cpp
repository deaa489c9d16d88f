#include "reefmap/core/geometry/se3.h"

#include <algorithm>
#include <cmath>

namespace reefmap {

SE3d Inverse(const SE3d& T_A_B) {
  SE3d T_B_A = SE3d::Identity();
  T_B_A.linear() = T_A_B.linear().transpose();
  T_B_A.translation() = -(T_B_A.linear() * T_A_B.translation());
  return T_B_A;
}

SE3d Interpolate(const SE3d& T0, const SE3d& T1, double alpha) {
  const Eigen::Quaterniond q0(T0.linear());
  const Eigen::Quaterniond q1(T1.linear());
  SE3d T = SE3d::Identity();
  T.linear() = q0.slerp(alpha, q1).normalized().toRotationMatrix();
  T.translation() = (1.0 - alpha) * T0.translation() + alpha * T1.translation();
  return T;
}

SE3d FromTum(double tx, double ty, double tz, double qx, double qy, double qz, double qw) {
  SE3d T = SE3d::Identity();
  T.linear() = Eigen::Quaterniond(qw, qx, qy, qz).normalized().toRotationMatrix();
  T.translation() = Eigen::Vector3d(tx, ty, tz);
  return T;
}

SE3d FromTum(const std::array<double, 7>& t) {
  return FromTum(t[0], t[1], t[2], t[3], t[4], t[5], t[6]);
}

std::array<double, 7> ToTum(const SE3d& T) {
  Eigen::Quaterniond q(T.linear());
  q.normalize();
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();
  const Eigen::Vector3d& t = T.translation();
  return {t.x(), t.y(), t.z(), q.x(), q.y(), q.z(), q.w()};
}

double QuaternionNormError(double qx, double qy, double qz, double qw) {
  return std::abs(std::sqrt(qx * qx + qy * qy + qz * qz + qw * qw) - 1.0);
}

bool IsFinite(const SE3d& T) { return T.matrix().allFinite(); }

double RotationAngleRad(const SE3d& T) {
  // 2·atan2(|v|, |w|) stays accurate near 0 and π, unlike acos of the trace.
  const Eigen::Quaterniond q(T.linear());
  return 2.0 * std::atan2(q.vec().norm(), std::abs(q.w()));
}

SE3d Orthonormalized(const SE3d& T) {
  SE3d out = T;
  out.linear() = Eigen::Quaterniond(T.linear()).normalized().toRotationMatrix();
  return out;
}

SE3d MakeSE3(const Eigen::Matrix3d& R, const Eigen::Vector3d& t) {
  SE3d T = SE3d::Identity();
  T.linear() = R;
  T.translation() = t;
  return T;
}

}  // namespace reefmap
