#pragma once
// Constant-velocity Kalman filter for the diver position (thesis §3.5.2, eqs. 3.2–3.3).
//
// State X = [p, v] ∈ R⁶ (world frame), A = [I dt·I; 0 I], H = [I 0]. Predict (eq. 3.2):
// X̃ = A X, P̃ = A P Aᵀ + Q. Update (eq. 3.3): z̃ = z̄ − H X̃, Z = H P̃ Hᵀ + R, K = P̃ Hᵀ Z⁻¹,
// X = X̃ + K z̃, P = P̃ − K Z Kᵀ. (The thesis prints P̃ − K Z P̃, which is not dimensionally
// consistent; K Z Kᵀ = K H P̃ is the standard form it stands for.) Without a measurement the filter
// only predicts, which carries the track through the blind periods when pitching moves the
// forward camera off the diver. The state is initialised from the first measurement (p = z̄,
// v = 0).
//
// Analysis of the thesis parameters (preset "thesis": P0 = 0, Q = 1e-13·I, R = I, dt = 0.05):
// starting from P0 = 0 the covariance only grows by Q each step. After k steps the position
// variance is ≈ k·ε + (k³dt²/3)·ε (the second term from the velocity variance k·ε integrated
// through A), with ε = 1e-13 and R = 1 m², so the gain is K ≈ P̃ ≈ 1e-13·k³·dt²/3: after 1200
// steps (60 s at 20 Hz) ‖K‖_F ≈ 2.5e-7, after 2400 steps (120 s) ≈ 2e-6 (test
// DiverTracker.ThesisPresetGainStaysNearZero). The estimate therefore stays at the first
// measurement (it moves < 5 cm while the diver swims 30 m) and the velocity stays ≈ 0: the filter
// is a frozen first detection, not a smoother. In the closed loop (test
// DiverMission.ThesisTrackerPresetDoesNotFollowTheDiver) the robot parks behind the first
// detection; over 120 s the track error is ≈ 16 m RMSE against ≈ 0.15 m for the tuned preset.
//
// The default preset "tuned" uses the discrete white-noise-acceleration model
// Q = q·[dt³/3·I, dt²/2·I; dt²/2·I, dt·I] with acceleration spectral density q, R from the
// measurement scatter of eq. 3.1 (≈ 0.3 m standard deviation: box noise, and the centre lines
// seeing different parts of the diver as the viewpoint changes), and P0 = diag(R, σv0²·I) from
// the first measurement, so the gain settles at a steady-state value that tracks a diver moving
// at 0.25 m/s with small lag (< 0.2 m RMSE on the thesis' sinusoid with σ = 0.2 m measurements)
// and keeps a usable velocity for predicting through blind periods (< 0.5 m after 4 s).

#include <Eigen/Core>
#include <string>

#include "reefmap/core/status.h"
#include "reefmap/core/enum_names.h"

namespace reefmap {

enum class TrackerPreset {
  kThesis,  // P0 = 0, Q = 1e-13·I, R = I, dt = 0.05 (as published)
  kTuned,   // white-noise-acceleration Q, P0 from the first measurement (default)
};
template <>
struct EnumNames<TrackerPreset> {
  static constexpr const char* kWhat = "tracker preset";
  static constexpr EnumNameEntry<TrackerPreset> kTable[] = {
      {TrackerPreset::kThesis, "thesis"},
      {TrackerPreset::kTuned, "tuned"},
  };
};

enum class ProcessNoiseModel {
  kDiagonal,                // Q = process_noise_diagonal · I₆ (thesis)
  kWhiteNoiseAcceleration,  // Q = q·[dt³/3 I, dt²/2 I; dt²/2 I, dt I]
};
template <>
struct EnumNames<ProcessNoiseModel> {
  static constexpr const char* kWhat = "process_noise";
  static constexpr EnumNameEntry<ProcessNoiseModel> kTable[] = {
      {ProcessNoiseModel::kDiagonal, "diagonal"},
      {ProcessNoiseModel::kWhiteNoiseAcceleration, "white_noise_acceleration"},
  };
};

struct DiverTrackerOptions {
  double dt_s = 0.05;  // filter period δt of A in eq. 3.2, seconds (thesis: 0.05)
  ProcessNoiseModel process_noise = ProcessNoiseModel::kWhiteNoiseAcceleration;  // Q of eq. 3.2
  double process_noise_diagonal = 1e-13;       // ε of Q = ε·I (kDiagonal), thesis: 1e-13
  double accel_spectral_density_m2ps3 = 0.01;  // q of the white-noise-acceleration Q, m²/s³
  double measurement_variance_m2 = 0.09;       // R = r·I₃ of eq. 3.3, m² (thesis: 1)
  bool zero_initial_covariance = false;  // true: P0 = 0 (thesis); false: P0 = diag(R, σv0² I)
  double initial_velocity_variance_m2ps2 = 0.25;  // σv0² of P0's velocity block, (m/s)²

  static DiverTrackerOptions ForPreset(TrackerPreset preset);
  Status Validate() const;
};

class DiverTracker {
 public:
  using Vector6 = Eigen::Matrix<double, 6, 1>;
  using Matrix6 = Eigen::Matrix<double, 6, 6>;
  using Gain = Eigen::Matrix<double, 6, 3>;

  explicit DiverTracker(const DiverTrackerOptions& options);  // options must Validate()

  // One filter period: predict (eq. 3.2) if initialised, then update (eq. 3.3) with the
  // measurement if given. The first measurement initialises the state instead.
  void Step(const Eigen::Vector3d* measurement_W);

  void Predict();
  void Update(const Eigen::Vector3d& measurement_W);

  bool initialized() const { return initialized_; }
  const Vector6& state() const { return x_; }
  const Matrix6& covariance() const { return P_; }
  Eigen::Vector3d position() const { return x_.head<3>(); }
  Eigen::Vector3d velocity() const { return x_.tail<3>(); }
  const Gain& last_gain() const { return K_; }  // K of the last update (zero before)

  const Matrix6& A() const { return A_; }
  const Matrix6& Q() const { return Q_; }

 private:
  DiverTrackerOptions options_;
  Matrix6 A_, Q_, P_;
  Vector6 x_ = Vector6::Zero();
  Gain K_ = Gain::Zero();
  bool initialized_ = false;
};

}  // namespace reefmap
