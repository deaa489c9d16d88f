#include "reefmap/datasets/noise/pose_drift.h"

#include <cmath>

namespace reefmap {

Status PoseDriftOptions::Validate() const {
  if (!(translation_sigma_m_per_sqrt_m >= 0.0) || !std::isfinite(translation_sigma_m_per_sqrt_m)) {
    return Status::Error("translation_sigma_m_per_sqrt_m must be finite and >= 0");
  }
  if (!(yaw_sigma_rad_per_sqrt_m >= 0.0) || !std::isfinite(yaw_sigma_rad_per_sqrt_m)) {
    return Status::Error("yaw_sigma_rad_per_sqrt_m must be finite and >= 0");
  }
  return Status::Ok();
}

Trajectory ApplyPoseDrift(const Trajectory& gt, const PoseDriftOptions& o, std::mt19937_64& rng) {
  o.Validate().WithContext("pose_drift.").ThrowIfError();
  Trajectory out = gt;
  if (gt.empty()) return out;
  std::normal_distribution<double> gauss(0.0, 1.0);
  double yaw = 0.0;
  Eigen::Vector3d position = gt.front().T.translation();
  for (std::size_t i = 1; i < gt.size(); ++i) {
    const Eigen::Vector3d step = gt[i].T.translation() - gt[i - 1].T.translation();
    const double root = std::sqrt(step.norm());
    yaw += o.yaw_sigma_rad_per_sqrt_m * root * gauss(rng);
    const Eigen::Matrix3d Rz = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    const Eigen::Vector3d noise(gauss(rng), gauss(rng), gauss(rng));
    position += Rz * step + o.translation_sigma_m_per_sqrt_m * root * noise;
    out[i].T = MakeSE3(Rz * gt[i].T.rotation(), position);
  }
  return out;
}

}  // namespace reefmap
