#include "reefmap/core/navigation/terrain_following_mission.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "reefmap/core/option_checks.h"

namespace reefmap {

ElevationMapOptions TerrainFollowingMissionOptions::DefaultMap() {
  ElevationMapOptions o;
  o.resolution_m = 0.2;
  o.length_m = 40.0;
  return o;
}

Status TerrainFollowingMissionOptions::Validate() const {
  REEFMAP_RETURN_IF_ERROR(Positive(duration_s, "duration_s"));
  REEFMAP_RETURN_IF_ERROR(Positive(control_period_s, "control_period_s"));
  if (!(std::isfinite(metrics_start_s) && metrics_start_s >= 0.0 && metrics_start_s < duration_s))
    return Status::Error("metrics_start_s must be in [0, duration_s)");
  if (!start_W.allFinite()) return Status::Error("start_W must be finite");
  REEFMAP_RETURN_IF_ERROR(nmpc.Validate().WithContext("nmpc."));
  if (std::abs(nmpc.step_s - control_period_s) > 1e-12)
    return Status::Error(
        "nmpc.step_s must equal control_period_s (the warm start shifts by one step)");
  REEFMAP_RETURN_IF_ERROR(reference.Validate().WithContext("reference."));
  REEFMAP_RETURN_IF_ERROR(elevation_map.Validate().WithContext("elevation_map."));
  return Status::Ok();
}

SE3d MultirotorPose(const MultirotorState& x) {
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(x[8], Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(x[7], Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(x[6], Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
  return MakeSE3(R, x.head<3>());
}

TerrainFollowingResult RunTerrainFollowingMission(const TerrainFollowingMissionOptions& options,
                                                  const TerrainHeightFn& terrain,
                                                  MissionSensors* sensors) {
  options.Validate().WithContext("terrain following mission: ").ThrowIfError();
  const double h0 = terrain(options.start_W.x(), options.start_W.y());
  if (!std::isfinite(h0)) {
    std::ostringstream msg;
    msg << "terrain following mission: no terrain under start_W (" << options.start_W.x() << ", "
        << options.start_W.y() << ")";
    throw InputError(msg.str());
  }
  if (options.start_W.z() <= h0) {
    throw InputError(
        "terrain following mission: start_W.z = " + std::to_string(options.start_W.z()) +
        " is below the terrain (" + std::to_string(h0) + ")");
  }
  NmpcController nmpc(options.nmpc);
  ElevationMap map(options.elevation_map);
  MultirotorState x = MultirotorState::Zero();
  x.head<3>() = options.start_W;
  std::vector<Eigen::Vector3d> cloud;
  const std::function<double(double, double)> map_height = [&](double px, double py) {
    const HeightQuery q = map.Height(px, py);
    return q.valid ? q.height_m : std::numeric_limits<double>::quiet_NaN();
  };

  TerrainFollowingResult result;
  TerrainFollowingMetrics& m = result.metrics;
  const std::size_t steps =
      static_cast<std::size_t>(std::floor(options.duration_s / options.control_period_s + 1e-9));
  result.samples.reserve(steps);
  double sq = 0.0, iterations = 0.0;
  std::size_t metric_steps = 0;
  std::vector<double> times;
  times.reserve(steps);
  for (std::size_t k = 0; k < steps; ++k) {
    if (options.before_step) options.before_step(k);
    TerrainFollowingSample s;
    s.t_s = static_cast<double>(k) * options.control_period_s;
    if (options.use_elevation_map) {
      const SE3d T_W_Cd = MultirotorPose(x) * sensors->rig().T_B_Cd;
      sensors->DownwardPointCloud(T_W_Cd, s.t_s, &cloud);
      map.MoveTo(x[0], x[1]);
      map.Integrate(cloud, T_W_Cd);
    }
    const NmpcReference ref = TerrainFollowingReference(
        x, options.use_elevation_map ? map_height : terrain, options.reference, options.nmpc);
    const NmpcSolution sol = nmpc.Solve(x, ref);
    s.x = x;
    s.u = sol.inputs[0];
    s.terrain_height_m = terrain(x[0], x[1]);
    if (!std::isfinite(s.terrain_height_m)) {
      std::ostringstream msg;
      msg << "terrain following mission: no terrain under the robot at t = " << s.t_s
          << " s, (x, y) = (" << x[0] << ", " << x[1] << ")";
      throw InputError(msg.str());
    }
    s.reference_z_m = ref.states[0][2];
    s.solve_time_s = sol.solve_time_s;
    s.iterations = sol.iterations;
    times.push_back(sol.solve_time_s);
    iterations += sol.iterations;
    m.max_solve_time_s = std::max(m.max_solve_time_s, sol.solve_time_s);
    if (s.t_s >= options.metrics_start_s) {
      const double e = (x[2] - s.terrain_height_m) - options.reference.clearance_m;
      sq += e * e;
      m.clearance_max_error_m = std::max(m.clearance_max_error_m, std::abs(e));
      ++metric_steps;
    }
    result.samples.push_back(s);
    x = SimulateMultirotor(options.nmpc.model, x, s.u, options.control_period_s);
  }
  m.steps = steps;
  if (metric_steps > 0) m.clearance_rmse_m = std::sqrt(sq / static_cast<double>(metric_steps));
  if (!times.empty()) {
    std::nth_element(times.begin(), times.begin() + times.size() / 2, times.end());
    m.median_solve_time_s = times[times.size() / 2];
    m.mean_iterations = iterations / static_cast<double>(steps);
  }
  return result;
}

}  // namespace reefmap
