#include "reefmap/core/navigation/mission.h"

#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>

#include "reefmap/core/option_checks.h"

namespace reefmap {

Status DiverMissionOptions::Validate() const {
  if (!(std::isfinite(dt_s) && dt_s > 0.0))
    return Status::Error("dt_s must be > 0 (got " + std::to_string(dt_s) + ")");
  REEFMAP_RETURN_IF_ERROR(Positive(duration_s, "duration_s"));
  if (!(std::isfinite(metrics_start_s) && metrics_start_s >= 0.0 && metrics_start_s < duration_s))
    return Status::Error("metrics_start_s must be in [0, duration_s)");
  if (!robot_start_W.allFinite()) return Status::Error("robot_start_W must be finite");
  if (!std::isfinite(robot_start_yaw_rad))
    return Status::Error("robot_start_yaw_rad must be finite");
  REEFMAP_RETURN_IF_ERROR(diver.Validate().WithContext("diver."));
  if (diver.max_duration_s < duration_s)
    return Status::Error("diver.max_duration_s must be >= duration_s");
  REEFMAP_RETURN_IF_ERROR(elevation_map.Validate().WithContext("elevation_map."));
  REEFMAP_RETURN_IF_ERROR(detector.Validate().WithContext("detector."));
  REEFMAP_RETURN_IF_ERROR(tracker.Validate().WithContext("tracker."));
  if (std::abs(tracker.dt_s - dt_s) > 1e-12)
    return Status::Error("tracker.dt_s must equal dt_s (the filter runs once per control step)");
  REEFMAP_RETURN_IF_ERROR(trajectory.Validate().WithContext("trajectory."));
  REEFMAP_RETURN_IF_ERROR(controller.Validate().WithContext("controller."));
  REEFMAP_RETURN_IF_ERROR(vehicle.Validate().WithContext("vehicle."));
  return Status::Ok();
}

namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

void CheckTerrain(const DiverMissionOptions& o, const TerrainHeightFn& terrain,
                  const DiverPath& path) {
  const double h0 = terrain(o.robot_start_W.x(), o.robot_start_W.y());
  std::ostringstream msg;
  if (!std::isfinite(h0)) {
    msg << "no terrain under robot_start_W (" << o.robot_start_W.x() << ", " << o.robot_start_W.y()
        << ")";
    throw InputError(msg.str());
  }
  if (o.robot_start_W.z() <= h0) {
    msg << "robot_start_W.z = " << o.robot_start_W.z() << " is below the terrain (" << h0 << ")";
    throw InputError(msg.str());
  }
  // Sample the diver path every 0.5 s; the diver's height is terrain + height_above_terrain_m,
  // so the path is valid wherever terrain exists.
  for (double t = 0.0; t <= o.duration_s + 1e-9; t += 0.5) {
    Eigen::Vector2d xy, tangent;
    path.AtArcLength(o.diver.speed_mps * t, &xy, &tangent);
    if (!std::isfinite(terrain(xy.x(), xy.y()))) {
      msg << "no terrain under the diver path at t = " << t << " s, (x, y) = (" << xy.x() << ", "
          << xy.y() << ")";
      throw InputError(msg.str());
    }
  }
}

}  // namespace

DiverMissionResult RunDiverMission(const DiverMissionOptions& options,
                                   const TerrainHeightFn& terrain, MissionSensors* sensors,
                                   std::mt19937_64* rng) {
  const Clock::time_point start = Clock::now();
  options.Validate().WithContext("diver mission: ").ThrowIfError();
  sensors->rig().Validate().WithContext("diver mission: sensors.rig.").ThrowIfError();
  const DiverPath path(options.diver);
  CheckTerrain(options, terrain, path);

  const SensorRig& rig = sensors->rig();
  ElevationMap map(options.elevation_map);
  DiverTracker tracker(options.tracker);
  const AuvModel vehicle(options.vehicle);
  AuvState state;
  state.p_W = options.robot_start_W;
  state.q_W_B = Eigen::AngleAxisd(options.robot_start_yaw_rad, Eigen::Vector3d::UnitZ());

  DiverMissionResult result;
  DiverMissionMetrics& m = result.metrics;
  const std::size_t steps =
      static_cast<std::size_t>(std::floor(options.duration_s / options.dt_s + 1e-9));
  result.samples.reserve(steps);
  std::vector<Eigen::Vector3d> cloud;
  cv::Mat labels, depth;
  double alt_sq = 0.0, follow_sq = 0.0, track_sq = 0.0;
  std::size_t visible = 0, tracked = 0;

  for (std::size_t k = 0; k < steps; ++k) {
    if (options.before_step) options.before_step(k);
    DiverMissionSample s;
    s.t_s = static_cast<double>(k) * options.dt_s;
    const DiverState diver = path.At(s.t_s, terrain);
    const SE3d T_W_B = state.T_W_B();

    const Clock::time_point t_sensor = Clock::now();
    const SE3d T_W_Cd = T_W_B * rig.T_B_Cd;
    sensors->PlaceDiver(diver);  // before the downward camera, which may see it too
    sensors->DownwardPointCloud(T_W_Cd, s.t_s, &cloud);
    const SE3d T_W_Cf = T_W_B * rig.T_B_Cf;
    sensors->ForwardImages(T_W_Cf, diver, s.t_s, &labels, &depth);
    m.sensor_time_s += Seconds(t_sensor, Clock::now());

    map.MoveTo(state.p_W.x(), state.p_W.y());
    map.Integrate(cloud, T_W_Cd);
    s.detection = DetectDiver(labels, depth, rig.forward_camera, T_W_Cf, options.detector, rng);
    s.diver_visible = s.detection.diver_pixels >= options.detector.min_pixels;
    tracker.Step(s.detection.has_measurement ? &s.detection.p_W : nullptr);

    // Before the first detection the robot holds its x–y and only follows the terrain.
    const Eigen::Vector3d diver_estimate = tracker.initialized() ? tracker.position() : state.p_W;
    const TrajectoryTarget target =
        GenerateTarget(state.p_W, diver_estimate, map, options.trajectory);
    const PositionControlOutput control =
        ComputePositionControl(target.p_W, target.v_W, state, options.controller);
    AuvCommand command;
    command.thrust_N = vehicle.ClampThrust(control.thrust_N);
    command.R_W_des = control.R_W_des;

    s.T_W_B = T_W_B;
    s.T_W_D = diver.T_W_D;
    s.terrain_under_robot_m = terrain(state.p_W.x(), state.p_W.y());
    if (!std::isfinite(s.terrain_under_robot_m)) {
      std::ostringstream msg;
      msg << "diver mission: no terrain under the robot at t = " << s.t_s << " s, (x, y) = ("
          << state.p_W.x() << ", " << state.p_W.y() << ")";
      throw InputError(msg.str());
    }
    const HeightQuery under = map.Height(state.p_W.x(), state.p_W.y());
    s.map_height_under_robot_m =
        under.valid ? under.height_m : std::numeric_limits<double>::quiet_NaN();
    s.track_valid = tracker.initialized();
    s.track_W = tracker.position();
    s.target_W = target.p_W;
    s.thrust_N = command.thrust_N;

    if (s.detection.has_measurement) {
      ++m.detections;
      if (s.detection.false_positive) ++m.false_positives;
    }
    if (s.t_s >= options.metrics_start_s) {
      ++m.metric_steps;
      const double alt_err =
          (state.p_W.z() - s.terrain_under_robot_m) - options.trajectory.terrain_distance_m;
      alt_sq += alt_err * alt_err;
      m.altitude_max_error_m = std::max(m.altitude_max_error_m, std::abs(alt_err));
      const double follow_err = (diver.T_W_D.translation().head<2>() - state.p_W.head<2>()).norm() -
                                options.trajectory.follow_distance_m;
      follow_sq += follow_err * follow_err;
      if (s.diver_visible) ++visible;
      if (s.track_valid) {
        track_sq += (s.track_W - diver.T_W_D.translation()).squaredNorm();
        ++tracked;
      }
    }
    result.samples.push_back(s);
    state = vehicle.Step(state, command, options.dt_s);
  }
  m.steps = steps;
  if (m.metric_steps > 0) {
    const double n = static_cast<double>(m.metric_steps);
    m.altitude_rmse_m = std::sqrt(alt_sq / n);
    m.following_distance_rmse_m = std::sqrt(follow_sq / n);
    m.diver_in_view_fraction = static_cast<double>(visible) / n;
  }
  // Steps before the first detection have no estimate; they count as unbounded error, so a
  // track that never starts reports infinity rather than a flattering number.
  m.tracker_rmse_m = tracked == m.metric_steps && tracked > 0
                         ? std::sqrt(track_sq / static_cast<double>(tracked))
                         : std::numeric_limits<double>::infinity();
  m.total_time_s = Seconds(start, Clock::now());
  result.elevation_map = map.Snapshot();
  return result;
}

}  // namespace reefmap
