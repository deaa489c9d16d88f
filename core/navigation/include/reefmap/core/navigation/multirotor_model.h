#pragma once
// Multirotor model for NMPC (thesis eq. 2.2 in the reduced form of Kamel et al. 2016 that the
// thesis' NMPC uses).
//
// State x = (p, v, φ, θ, ψ) ∈ R⁹ (world frame z up, Z-Y-X Euler angles), input
// u = (φ_cmd, θ_cmd, T_cmd): commanded roll and pitch (rad) and collective thrust (N). The
// low-level attitude controller is a first-order response, as in Kamel et al.:
//   ṗ = v
//   v̇ = (R(φ, θ, ψ)·[0, 0, T] − D·v) / m + [0, 0, −g]      (eq. 2.2 with F_aero = D·v)
//   φ̇ = (k_φ·φ_cmd − φ) / τ_φ,   θ̇ = (k_θ·θ_cmd − θ) / τ_θ,   ψ̇ = 0 (yaw held)
// The dynamics are templated on the scalar so Ceres can differentiate them automatically.

#include <Eigen/Core>
#include <cmath>

#include "reefmap/core/status.h"

namespace reefmap {

struct MultirotorModelOptions {
  double mass_kg = 1.5;                      // m, kg (3DR Iris, the thesis' quadrotor)
  double gravity_mps2 = 9.81;                // g, m/s²
  Eigen::Vector3d drag_Nspm{0.1, 0.1, 0.2};  // D = diag, linear aerodynamic drag, N·s/m
  double roll_time_constant_s = 0.2;         // τ_φ of the attitude response, seconds
  double pitch_time_constant_s = 0.2;        // τ_θ, seconds
  double roll_gain = 1.0;                    // k_φ (steady-state roll / commanded roll)
  double pitch_gain = 1.0;                   // k_θ

  Status Validate() const;
  double HoverThrustN() const { return mass_kg * gravity_mps2; }
};

using MultirotorState = Eigen::Matrix<double, 9, 1>;  // p, v, φ, θ, ψ
using MultirotorInput = Eigen::Vector3d;              // φ_cmd, θ_cmd, T_cmd

// ẋ = f(x, u) for any scalar type T (double or ceres::Jet).
template <typename T>
void MultirotorDerivative(const MultirotorModelOptions& o, const T* x, const T* u, T* dx) {
  using std::cos;
  using std::sin;
  const T& phi = x[6];
  const T& theta = x[7];
  const T& psi = x[8];
  // Third column of R = Rz(ψ)·Ry(θ)·Rx(φ): the body z axis in the world.
  const T cphi = cos(phi), sphi = sin(phi), cth = cos(theta), sth = sin(theta);
  const T cpsi = cos(psi), spsi = sin(psi);
  const T zx = cpsi * sth * cphi + spsi * sphi;
  const T zy = spsi * sth * cphi - cpsi * sphi;
  const T zz = cth * cphi;
  const T inv_m = T(1.0 / o.mass_kg);
  dx[0] = x[3];
  dx[1] = x[4];
  dx[2] = x[5];
  dx[3] = (zx * u[2] - T(o.drag_Nspm.x()) * x[3]) * inv_m;
  dx[4] = (zy * u[2] - T(o.drag_Nspm.y()) * x[4]) * inv_m;
  dx[5] = (zz * u[2] - T(o.drag_Nspm.z()) * x[5]) * inv_m - T(o.gravity_mps2);
  dx[6] = (T(o.roll_gain) * u[0] - phi) / T(o.roll_time_constant_s);
  dx[7] = (T(o.pitch_gain) * u[1] - theta) / T(o.pitch_time_constant_s);
  dx[8] = T(0.0);
}

// One RK4 step of length dt with u held constant; x and x_next may not alias.
template <typename T>
void MultirotorRk4Step(const MultirotorModelOptions& o, const T* x, const T* u, double dt,
                       T* x_next) {
  T k1[9], k2[9], k3[9], k4[9], tmp[9];
  MultirotorDerivative(o, x, u, k1);
  for (int i = 0; i < 9; ++i) tmp[i] = x[i] + T(0.5 * dt) * k1[i];
  MultirotorDerivative(o, tmp, u, k2);
  for (int i = 0; i < 9; ++i) tmp[i] = x[i] + T(0.5 * dt) * k2[i];
  MultirotorDerivative(o, tmp, u, k3);
  for (int i = 0; i < 9; ++i) tmp[i] = x[i] + T(dt) * k3[i];
  MultirotorDerivative(o, tmp, u, k4);
  for (int i = 0; i < 9; ++i)
    x_next[i] = x[i] + T(dt / 6.0) * (k1[i] + T(2.0) * k2[i] + T(2.0) * k3[i] + k4[i]);
}

// Advances a state by dt (split into steps of at most max_substep_s) with u held constant.
MultirotorState SimulateMultirotor(const MultirotorModelOptions& o, const MultirotorState& x,
                                   const MultirotorInput& u, double dt,
                                   double max_substep_s = 0.01);

}  // namespace reefmap
