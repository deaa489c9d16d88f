#pragma once
// Navigation quality from time series the closed-loop simulation records (thesis ch. 3):
// terrain following (altitude above the terrain against the desired one), diver following
// (distance to the diver against the desired one), and how often the diver was in view.
// Samples are assumed evenly spaced in time, so sample fractions are time fractions.

#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace reefmap {

// Signed error per sample e = measured − desired, summarised.
struct TrackingErrorResult {
  std::size_t num_samples = 0;
  double rmse_m = 0.0;      // sqrt(mean e²)
  double mean_m = 0.0;      // mean e: bias (positive = too high / too far)
  double max_abs_m = 0.0;   // max |e|
};

// e = robot_z − terrain_z − desired_altitude_m per sample (terrain_z: terrain height below the
// robot). Throws InputError when the series differ in length or are empty.
TrackingErrorResult AltitudeError(const std::vector<double>& robot_z,
                                  const std::vector<double>& terrain_z,
                                  double desired_altitude_m);

// e = ‖robot − diver‖ − desired_distance_m per sample. Throws InputError as AltitudeError.
TrackingErrorResult FollowingDistanceError(const std::vector<Eigen::Vector3d>& robot_W,
                                           const std::vector<Eigen::Vector3d>& diver_W,
                                           double desired_distance_m);

// Fraction of samples with in_view ≠ 0; throws InputError when empty.
double DiverInViewFraction(const std::vector<std::uint8_t>& in_view);

}  // namespace reefmap
