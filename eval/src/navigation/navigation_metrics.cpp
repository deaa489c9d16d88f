#include "reefmap/eval/navigation/navigation_metrics.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "reefmap/core/status.h"

namespace reefmap {
namespace {

void CheckSeries(std::size_t a, std::size_t b, const char* what) {
  if (a == 0) throw InputError(std::string(what) + ": empty time series");
  if (a != b) {
    throw InputError(std::string(what) + ": time series differ in length (" + std::to_string(a) +
                     " vs " + std::to_string(b) + " samples)");
  }
}

TrackingErrorResult Summarise(const std::vector<double>& errors) {
  TrackingErrorResult r;
  r.num_samples = errors.size();
  double sum = 0.0, sum_sq = 0.0;
  for (double e : errors) {
    sum += e;
    sum_sq += e * e;
    r.max_abs_m = std::max(r.max_abs_m, std::abs(e));
  }
  r.mean_m = sum / errors.size();
  r.rmse_m = std::sqrt(sum_sq / errors.size());
  return r;
}

}  // namespace

TrackingErrorResult AltitudeError(const std::vector<double>& robot_z,
                                  const std::vector<double>& terrain_z,
                                  double desired_altitude_m) {
  CheckSeries(robot_z.size(), terrain_z.size(), "altitude error");
  std::vector<double> errors(robot_z.size());
  for (std::size_t i = 0; i < errors.size(); ++i) {
    errors[i] = robot_z[i] - terrain_z[i] - desired_altitude_m;
  }
  return Summarise(errors);
}

TrackingErrorResult FollowingDistanceError(const std::vector<Eigen::Vector3d>& robot_W,
                                           const std::vector<Eigen::Vector3d>& diver_W,
                                           double desired_distance_m) {
  CheckSeries(robot_W.size(), diver_W.size(), "following-distance error");
  std::vector<double> errors(robot_W.size());
  for (std::size_t i = 0; i < errors.size(); ++i) {
    errors[i] = (robot_W[i] - diver_W[i]).norm() - desired_distance_m;
  }
  return Summarise(errors);
}

double DiverInViewFraction(const std::vector<std::uint8_t>& in_view) {
  if (in_view.empty()) throw InputError("diver in view: empty time series");
  std::size_t seen = 0;
  for (std::uint8_t v : in_view) seen += v != 0;
  return static_cast<double>(seen) / in_view.size();
}

}  // namespace reefmap
