#include "reefmap/core/navigation/position_controller.h"

#include <cmath>

#include "reefmap/core/option_checks.h"

namespace reefmap {

Status PositionControllerOptions::Validate() const {
  if (!kp_Npm.allFinite() || (kp_Npm.array() < 0.0).any())
    return Status::Error("kp_Npm must be finite and >= 0");
  if (!kd_Nspm.allFinite() || (kd_Nspm.array() < 0.0).any())
    return Status::Error("kd_Nspm must be finite and >= 0");
  if (!std::isfinite(roll_rad)) return Status::Error("roll_rad must be finite");
  if (!(max_pitch_rad > 0.0 && max_pitch_rad <= M_PI / 2))
    return Status::Error("max_pitch_rad must be in (0, pi/2]");
  REEFMAP_RETURN_IF_ERROR(Positive(min_force_N, "min_force_N"));
  return Status::Ok();
}

Eigen::Matrix3d DesiredAttitude(const Eigen::Vector3d& force_W, double thrust_N,
                                const Eigen::Matrix3d& R_W_B,
                                const PositionControllerOptions& options) {
  const double f_norm = force_W.norm();
  if (f_norm < options.min_force_N) return R_W_B;
  double sign = thrust_N < 0.0 ? -1.0 : 1.0;  // eq. 3.6
  if (options.thrust_sign == ThrustSign::kHorizontalForce) {
    const Eigen::Vector2d f_h = force_W.head<2>();
    const Eigen::Vector2d b1_h = R_W_B.col(0).head<2>();
    // Nearly vertical f (or a vertical nose): the horizontal sign is noise; keep eq. 3.6's.
    if (f_h.norm() > 0.1 * f_norm && b1_h.norm() > 1e-3) sign = f_h.dot(b1_h) < 0.0 ? -1.0 : 1.0;
  }
  Eigen::Vector3d b1 = sign * force_W / f_norm;
  const double c = std::cos(options.roll_rad), s = std::sin(options.roll_rad);
  const double horizontal = b1.head<2>().norm();
  if (std::atan2(std::abs(b1.z()), horizontal) > options.max_pitch_rad) {
    Eigen::Vector2d heading = b1.head<2>();
    if (horizontal < 1e-9) heading = R_W_B.col(0).head<2>();
    if (heading.norm() < 1e-9) heading = Eigen::Vector2d(1.0, 0.0);
    heading.normalize();
    const double cp = std::cos(options.max_pitch_rad), sp = std::sin(options.max_pitch_rad);
    b1 = Eigen::Vector3d(cp * heading.x(), cp * heading.y(), std::copysign(sp, b1.z()));
  }
  Eigen::Vector3d b2_ref(0.0, c, s);  // eq. 3.7
  if (options.heading_aligned_roll_reference) {
    Eigen::Vector2d heading(b1.x(), b1.y());
    if (heading.norm() < 1e-6) heading = R_W_B.col(0).head<2>();
    if (heading.norm() < 1e-6) heading = Eigen::Vector2d(1.0, 0.0);
    heading.normalize();
    b2_ref = Eigen::Vector3d(-heading.y() * c, heading.x() * c, s);
  }
  Eigen::Vector3d b3 = b1.cross(b2_ref);
  if (b3.norm() < 1e-9) {
    // b₁ ∥ b₂,ref: take b₂ from the current attitude instead.
    b3 = b1.cross(R_W_B.col(1));
    if (b3.norm() < 1e-9) b3 = b1.cross(R_W_B.col(2));
  }
  b3.normalize();                           // eq. 3.8
  const Eigen::Vector3d b2 = b3.cross(b1);  // eq. 3.9
  Eigen::Matrix3d R;
  R.col(0) = b1;
  R.col(1) = b2;
  R.col(2) = b3;
  return R;
}

PositionControlOutput ComputePositionControl(const Eigen::Vector3d& p_target_W,
                                             const Eigen::Vector3d& v_target_W,
                                             const AuvState& state,
                                             const PositionControllerOptions& options) {
  PositionControlOutput out;
  const Eigen::Vector3d e_pos = p_target_W - state.p_W;
  const Eigen::Vector3d e_vel = v_target_W - state.VelocityWorld();
  out.force_W =
      options.kp_Npm.cwiseProduct(e_pos) + options.kd_Nspm.cwiseProduct(e_vel);  // eq. 3.4
  const Eigen::Matrix3d R_W_B = state.q_W_B.toRotationMatrix();
  out.thrust_N = (R_W_B.transpose() * out.force_W).x();  // eq. 3.5
  out.R_W_des = DesiredAttitude(out.force_W, out.thrust_N, R_W_B, options);
  return out;
}

}  // namespace reefmap
