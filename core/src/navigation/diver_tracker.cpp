#include "reefmap/core/navigation/diver_tracker.h"

#include <Eigen/LU>
#include <cmath>

namespace reefmap {

const char* ToString(TrackerPreset preset) {
  switch (preset) {
    case TrackerPreset::kThesis:
      return "thesis";
    case TrackerPreset::kTuned:
      return "tuned";
  }
  return "unknown";
}

Status ParseTrackerPreset(const std::string& name, TrackerPreset* preset) {
  for (TrackerPreset p : {TrackerPreset::kThesis, TrackerPreset::kTuned}) {
    if (name == ToString(p)) {
      *preset = p;
      return Status::Ok();
    }
  }
  return Status::Error("unknown tracker preset '" + name + "' (expected thesis or tuned)");
}

const char* ToString(ProcessNoiseModel model) {
  return model == ProcessNoiseModel::kDiagonal ? "diagonal" : "white_noise_acceleration";
}

Status ParseProcessNoiseModel(const std::string& name, ProcessNoiseModel* model) {
  for (ProcessNoiseModel m :
       {ProcessNoiseModel::kDiagonal, ProcessNoiseModel::kWhiteNoiseAcceleration}) {
    if (name == ToString(m)) {
      *model = m;
      return Status::Ok();
    }
  }
  return Status::Error("unknown process_noise '" + name +
                       "' (expected diagonal or white_noise_acceleration)");
}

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
  if (!(std::isfinite(dt_s) && dt_s > 0.0)) return Status::Error("dt_s must be > 0");
  if (!(std::isfinite(process_noise_diagonal) && process_noise_diagonal >= 0.0))
    return Status::Error("process_noise_diagonal must be finite and >= 0");
  if (!(std::isfinite(accel_spectral_density_m2ps3) && accel_spectral_density_m2ps3 >= 0.0))
    return Status::Error("accel_spectral_density_m2ps3 must be finite and >= 0");
  if (!(std::isfinite(measurement_variance_m2) && measurement_variance_m2 > 0.0))
    return Status::Error("measurement_variance_m2 must be > 0");
  if (!(std::isfinite(initial_velocity_variance_m2ps2) && initial_velocity_variance_m2ps2 >= 0.0))
    return Status::Error("initial_velocity_variance_m2ps2 must be finite and >= 0");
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
