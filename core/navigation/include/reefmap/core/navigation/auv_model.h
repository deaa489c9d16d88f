#pragma once
// Under-actuated AUV rigid body like HippoCampus (Hackbarth et al. 2015; hydrodynamic values
// after Duecker et al. 2018, rounded), integrated with RK4.
//
// Frames: world z up (see terrain.h); body x forward along the thrust axis, y left, z up.
// Translational dynamics in the body frame with a diagonal mass matrix M = m + added mass:
//   M v̇ + ω × (M v) = [thrust, 0, 0]ᵀ + Rᵀ[0, 0, buoyancy − weight]ᵀ − D_lin v − D_quad |v|∘v,
// ṗ = R v, Ṙ = R [ω×]. Thrust acts along body x only (the planar propellers of HippoCampus).
// The attitude controller of Duecker et al. is modelled as a first-order loop: the body rate
// is ω = log(Rᵀ R_des) / τ (saturated at max_rate_radps), so the attitude reaches the commanded
// one with time constant τ. Torques and roll/yaw coupling of the real vehicle are not modelled.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "reefmap/core/geometry/se3.h"
#include "reefmap/core/status.h"

namespace reefmap {

struct AuvModelOptions {
  double mass_kg = 1.47;                                  // rigid-body mass, kg (HippoCampus)
  Eigen::Vector3d added_mass_kg{1.11, 2.8, 2.8};          // −X_u̇, −Y_v̇, −Z_ẇ, kg
  Eigen::Vector3d linear_damping_Nspm{4.03, 6.22, 6.22};  // −X_u, −Y_v, −Z_w, N·s/m
  Eigen::Vector3d quadratic_damping_Ns2pm2{1.0, 5.0, 5.0};  // −X_u|u|, −Y_v|v|, −Z_w|w|, N·s²/m²
  double net_buoyancy_N = 0.0;            // buoyancy minus weight along world +z, N (0: neutral)
  double attitude_time_constant_s = 0.3;  // τ of the first-order attitude loop, seconds
  double max_rate_radps = 3.0;            // body-rate limit of the attitude loop, rad/s
  double max_forward_thrust_N = 5.0;      // actuator limit along +body x, N
  double max_reverse_thrust_N = 3.0;      // actuator limit along −body x, N (propellers reverse)

  Status Validate() const;
};

struct AuvState {
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();              // position, world, metres
  Eigen::Vector3d v_B = Eigen::Vector3d::Zero();              // velocity, body frame, m/s
  Eigen::Quaterniond q_W_B = Eigen::Quaterniond::Identity();  // attitude, body to world

  Eigen::Vector3d VelocityWorld() const { return q_W_B * v_B; }
  SE3d T_W_B() const { return MakeSE3(q_W_B.toRotationMatrix(), p_W); }
};

struct AuvCommand {
  double thrust_N = 0.0;                                  // along body x (clamped to the limits)
  Eigen::Matrix3d R_W_des = Eigen::Matrix3d::Identity();  // desired attitude, body to world
};

class AuvModel {
 public:
  using StateVector = Eigen::Matrix<double, 10, 1>;  // p (3), v_B (3), q (w, x, y, z)

  explicit AuvModel(const AuvModelOptions& options);  // options must Validate()
  const AuvModelOptions& options() const { return options_; }

  // Advances the state by dt with the command held constant (one RK4 step; callers take
  // steps of at most ~0.05 s). The thrust is clamped to the actuator limits first.
  AuvState Step(const AuvState& state, const AuvCommand& command, double dt_s) const;

  // ẋ of the packed state for a given (clamped) thrust and desired attitude.
  StateVector Derivative(const StateVector& x, double thrust_N,
                         const Eigen::Matrix3d& R_W_des) const;

  double ClampThrust(double thrust_N) const;

  static StateVector Pack(const AuvState& s);
  static AuvState Unpack(const StateVector& x);

 private:
  AuvModelOptions options_;
  Eigen::Vector3d mass_total_;
};

}  // namespace reefmap
