#include "reefmap/core/navigation/auv_model.h"

#include <algorithm>
#include <cmath>

#include "reefmap/core/navigation/rk4.h"
#include "reefmap/core/option_checks.h"

namespace reefmap {

Status AuvModelOptions::Validate() const {
  REEFMAP_RETURN_IF_ERROR(Positive(mass_kg, "mass_kg"));
  if (!added_mass_kg.allFinite() || (added_mass_kg.array() < 0.0).any())
    return Status::Error("added_mass_kg must be finite and >= 0");
  if (!linear_damping_Nspm.allFinite() || (linear_damping_Nspm.array() < 0.0).any())
    return Status::Error("linear_damping_Nspm must be finite and >= 0");
  if (!quadratic_damping_Ns2pm2.allFinite() || (quadratic_damping_Ns2pm2.array() < 0.0).any())
    return Status::Error("quadratic_damping_Ns2pm2 must be finite and >= 0");
  if (!std::isfinite(net_buoyancy_N)) return Status::Error("net_buoyancy_N must be finite");
  REEFMAP_RETURN_IF_ERROR(Positive(attitude_time_constant_s, "attitude_time_constant_s"));
  REEFMAP_RETURN_IF_ERROR(Positive(max_rate_radps, "max_rate_radps"));
  REEFMAP_RETURN_IF_ERROR(NonNegative(max_forward_thrust_N, "max_forward_thrust_N"));
  REEFMAP_RETURN_IF_ERROR(NonNegative(max_reverse_thrust_N, "max_reverse_thrust_N"));
  return Status::Ok();
}

AuvModel::AuvModel(const AuvModelOptions& options)
    : options_(options),
      mass_total_(options.mass_kg * Eigen::Vector3d::Ones() + options.added_mass_kg) {}

double AuvModel::ClampThrust(double thrust_N) const {
  return std::clamp(thrust_N, -options_.max_reverse_thrust_N, options_.max_forward_thrust_N);
}

AuvModel::StateVector AuvModel::Pack(const AuvState& s) {
  StateVector x;
  x << s.p_W, s.v_B, s.q_W_B.w(), s.q_W_B.x(), s.q_W_B.y(), s.q_W_B.z();
  return x;
}

AuvState AuvModel::Unpack(const StateVector& x) {
  AuvState s;
  s.p_W = x.segment<3>(0);
  s.v_B = x.segment<3>(3);
  s.q_W_B = Eigen::Quaterniond(x(6), x(7), x(8), x(9)).normalized();
  return s;
}

AuvModel::StateVector AuvModel::Derivative(const StateVector& x, double thrust_N,
                                           const Eigen::Matrix3d& R_W_des) const {
  const Eigen::Vector3d v = x.segment<3>(3);
  const Eigen::Quaterniond q = Eigen::Quaterniond(x(6), x(7), x(8), x(9)).normalized();
  const Eigen::Matrix3d R = q.toRotationMatrix();

  // First-order attitude loop: body rate along the rotation vector of the attitude error.
  const Eigen::AngleAxisd error(R.transpose() * R_W_des);
  Eigen::Vector3d omega = error.angle() * error.axis() / options_.attitude_time_constant_s;
  const double rate = omega.norm();
  if (rate > options_.max_rate_radps) omega *= options_.max_rate_radps / rate;

  const Eigen::Vector3d Mv = mass_total_.cwiseProduct(v);
  const Eigen::Vector3d force =
      Eigen::Vector3d(thrust_N, 0.0, 0.0) +
      R.transpose() * Eigen::Vector3d(0.0, 0.0, options_.net_buoyancy_N) -
      options_.linear_damping_Nspm.cwiseProduct(v) -
      options_.quadratic_damping_Ns2pm2.cwiseProduct(v.cwiseAbs().cwiseProduct(v));
  const Eigen::Vector3d v_dot = (force - omega.cross(Mv)).cwiseQuotient(mass_total_);

  // q̇ = ½ q ⊗ (0, ω).
  const Eigen::Quaterniond q_dot_half =
      q * Eigen::Quaterniond(0.0, omega.x(), omega.y(), omega.z());
  StateVector dx;
  dx.segment<3>(0) = R * v;
  dx.segment<3>(3) = v_dot;
  dx(6) = 0.5 * q_dot_half.w();
  dx(7) = 0.5 * q_dot_half.x();
  dx(8) = 0.5 * q_dot_half.y();
  dx(9) = 0.5 * q_dot_half.z();
  return dx;
}

AuvState AuvModel::Step(const AuvState& state, const AuvCommand& command, double dt_s) const {
  const double thrust = ClampThrust(command.thrust_N);
  const StateVector x = Pack(state);
  const StateVector next = Rk4Step(
      x, dt_s, [&](const StateVector& s) { return Derivative(s, thrust, command.R_W_des); });
  return Unpack(next);
}

}  // namespace reefmap
