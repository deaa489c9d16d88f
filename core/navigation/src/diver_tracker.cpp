#include "reefmap/core/navigation/diver_tracker.h"

#include <Eigen/LU>
#include <cmath>

#include "reefmap/core/option_checks.h"

namespace reefmap {

DiverTrackerOptions DiverTrackerOptions::ForPreset(TrackerPreset preset) {
  DiverTrackerOptions o;
  if (preset == TrackerPreset::kThesis) {
    o.dt_s = 0.05;
    o.process_noise = ProcessNoiseModel::kDiagonal;
    o.process_noise_diagonal = 1e-13;
    o.measurement_variance_m2 = 1.0;
    o.zero_initial_covariance = true;
  }
  return o;
}

Status DiverTrackerOptions::Validate() const {
  REEFMAP_RETURN_IF_ERROR(Positive(dt_s, "dt_s"));
  REEFMAP_RETURN_IF_ERROR(NonNegative(process_noise_diagonal, "process_noise_diagonal"));
  REEFMAP_RETURN_IF_ERROR(NonNegative(accel_spectral_density_m2ps3, "accel_spectral_density_m2ps3"));
  REEFMAP_RETURN_IF_ERROR(Positive(measurement_variance_m2, "measurement_variance_m2"));
  REEFMAP_RETURN_IF_ERROR(NonNegative(initial_velocity_variance_m2ps2, "initial_velocity_variance_m2ps2"));
  return Status::Ok();
}

DiverTracker::DiverTracker(const DiverTrackerOptions& options) : options_(options) {
  const double dt = options_.dt_s;
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  A_.setIdentity();
  A_.topRightCorner<3, 3>() = dt * I;
  if (options_.process_noise == ProcessNoiseModel::kDiagonal) {
    Q_ = options_.process_noise_diagonal * Matrix6::Identity();
  } else {
    const double q = options_.accel_spectral_density_m2ps3;
    Q_.topLeftCorner<3, 3>() = q * dt * dt * dt / 3.0 * I;
    Q_.topRightCorner<3, 3>() = q * dt * dt / 2.0 * I;
    Q_.bottomLeftCorner<3, 3>() = q * dt * dt / 2.0 * I;
    Q_.bottomRightCorner<3, 3>() = q * dt * I;
  }
  P_.setZero();
}

void DiverTracker::Step(const Eigen::Vector3d* measurement_W) {
  if (!initialized_) {
    if (measurement_W == nullptr) return;
    x_.head<3>() = *measurement_W;
    x_.tail<3>().setZero();
    P_.setZero();
    if (!options_.zero_initial_covariance) {
      P_.topLeftCorner<3, 3>().diagonal().setConstant(options_.measurement_variance_m2);
      P_.bottomRightCorner<3, 3>().diagonal().setConstant(options_.initial_velocity_variance_m2ps2);
    }
    initialized_ = true;
    return;
  }
  Predict();
  if (measurement_W != nullptr) Update(*measurement_W);
}

void DiverTracker::Predict() {
  x_ = A_ * x_;
  P_ = A_ * P_ * A_.transpose() + Q_;
}

void DiverTracker::Update(const Eigen::Vector3d& measurement_W) {
  // H = [I 0], so H P̃ Hᵀ is the position block and P̃ Hᵀ the left 6×3 columns.
  const Eigen::Vector3d innovation = measurement_W - x_.head<3>();
  const Eigen::Matrix3d Z =
      P_.topLeftCorner<3, 3>() + options_.measurement_variance_m2 * Eigen::Matrix3d::Identity();
  const Gain PHt = P_.leftCols<3>();
  K_ = PHt * Z.inverse();
  x_ += K_ * innovation;
  P_ -= K_ * Z * K_.transpose();
  P_ = 0.5 * (P_ + P_.transpose());
}

}  // namespace reefmap
