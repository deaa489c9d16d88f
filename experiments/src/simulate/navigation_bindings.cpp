#include "simulate/navigation_bindings.h"

#include <cmath>

#include "options/option_bindings.h"
#include "reefmap/experiments/generate/dataset_bindings.h"

#include "reefmap/core/geometry/angles.h"

namespace reefmap {
namespace {

template <int N>
void BindVector(FieldBinder& b, const char* name, Eigen::Matrix<double, N, 1>& value) {
  std::vector<double> v(value.data(), value.data() + N);
  b.Field(name, v);
  if (static_cast<int>(v.size()) != N) {
    b.Fail(name, "must be a list of " + std::to_string(N) + " numbers");
  }
  for (int i = 0; i < N; ++i) value[i] = v[i];
}


}  // namespace

void Bind(FieldBinder& b, PointNoiseOptions& o) {
  b.Enum("model", o.model);
  b.Field("kinect_a_m", o.kinect_a_m);
  b.Field("kinect_b_per_m", o.kinect_b_per_m);
  b.Field("kinect_c_m", o.kinect_c_m);
  b.Field("kinect_lateral_factor", o.kinect_lateral_factor);
  b.Field("stereo_focal_px", o.stereo_focal_px);
  b.Field("stereo_baseline_m", o.stereo_baseline_m);
  b.Field("stereo_disparity_sigma_px", o.stereo_disparity_sigma_px);
  b.Field("constant_sigma_m", o.constant_sigma_m);
}

void Bind(FieldBinder& b, ElevationMapOptions& o) {
  b.Field("resolution_m", o.resolution_m);
  b.Field("length_m", o.length_m);
  b.Nested("noise", [&](FieldBinder& n) { Bind(n, o.noise); });
  b.Field("mahalanobis_gate", o.mahalanobis_gate);
  b.Field("min_variance_m2", o.min_variance_m2);
  b.Field("max_variance_m2", o.max_variance_m2);
  b.Field("multi_height_noise_m2", o.multi_height_noise_m2);
}

void Bind(FieldBinder& b, DiverPathOptions& o) {
  b.Enum("kind", o.kind);
  b.Field("amplitude_m", o.amplitude_m);
  b.Field("angular_frequency_radpm", o.angular_frequency_radpm);
  BindVector<2>(b, "start_xy_m", o.start_xy_m);
  // Waypoints as a flat list [x0, y0, x1, y1, …].
  std::vector<double> flat;
  for (const Eigen::Vector2d& w : o.waypoints_xy_m) flat.insert(flat.end(), {w.x(), w.y()});
  b.Field("waypoints_xy_m", flat);
  if (flat.size() % 2 != 0) b.Fail("waypoints_xy_m", "must be a flat list [x0, y0, x1, y1, ...]");
  o.waypoints_xy_m.clear();
  for (std::size_t i = 0; i + 1 < flat.size(); i += 2) o.waypoints_xy_m.emplace_back(flat[i], flat[i + 1]);
  b.Field("speed_mps", o.speed_mps);
  b.Field("height_above_terrain_m", o.height_above_terrain_m);
  b.Field("max_duration_s", o.max_duration_s);
}

void Bind(FieldBinder& b, DiverDetectorOptions& o) {
  b.Field("min_pixels", o.min_pixels);
  b.Field("box_noise_sigma_px", o.box_noise_sigma_px);
  b.Field("miss_probability", o.miss_probability);
  b.Field("false_positive_probability", o.false_positive_probability);
  b.Field("false_positive_min_size_px", o.false_positive_min_size_px);
  b.Field("false_positive_max_size_px", o.false_positive_max_size_px);
  b.Field("max_depth_m", o.max_depth_m);
  b.Field("surface_to_centre_m", o.surface_to_centre_m);
  b.Enum("centre_line_pixels", o.centre_line_pixels);
}

void Bind(FieldBinder& b, DiverTrackerOptions& o) {
  b.Field("dt_s", o.dt_s);
  b.Enum("process_noise", o.process_noise);
  b.Field("process_noise_diagonal", o.process_noise_diagonal);
  b.Field("accel_spectral_density_m2ps3", o.accel_spectral_density_m2ps3);
  b.Field("measurement_variance_m2", o.measurement_variance_m2);
  b.Field("zero_initial_covariance", o.zero_initial_covariance);
  b.Field("initial_velocity_variance_m2ps2", o.initial_velocity_variance_m2ps2);
}

void Bind(FieldBinder& b, TrajectoryGeneratorOptions& o) {
  b.Field("target_speed_mps", o.target_speed_mps);
  b.Field("lookahead_s", o.lookahead_s);
  b.Field("follow_distance_m", o.follow_distance_m);
  b.Field("terrain_distance_m", o.terrain_distance_m);
}

void Bind(FieldBinder& b, PositionControllerOptions& o) {
  BindVector3(b, "kp_Npm", o.kp_Npm);
  BindVector3(b, "kd_Nspm", o.kd_Nspm);
  b.Field("roll_rad", o.roll_rad);
  b.Field("max_pitch_rad", o.max_pitch_rad);
  b.Field("heading_aligned_roll_reference", o.heading_aligned_roll_reference);
  b.Field("min_force_N", o.min_force_N);
  b.Enum("thrust_sign", o.thrust_sign);
}

void Bind(FieldBinder& b, AuvModelOptions& o) {
  b.Field("mass_kg", o.mass_kg);
  BindVector3(b, "added_mass_kg", o.added_mass_kg);
  BindVector3(b, "linear_damping_Nspm", o.linear_damping_Nspm);
  BindVector3(b, "quadratic_damping_Ns2pm2", o.quadratic_damping_Ns2pm2);
  b.Field("net_buoyancy_N", o.net_buoyancy_N);
  b.Field("attitude_time_constant_s", o.attitude_time_constant_s);
  b.Field("max_rate_radps", o.max_rate_radps);
  b.Field("max_forward_thrust_N", o.max_forward_thrust_N);
  b.Field("max_reverse_thrust_N", o.max_reverse_thrust_N);
}

void Bind(FieldBinder& b, DiverMissionOptions& o) {
  b.Field("dt_s", o.dt_s);
  b.Field("duration_s", o.duration_s);
  b.Field("metrics_start_s", o.metrics_start_s);
  BindVector3(b, "robot_start_W", o.robot_start_W);
  b.Field("robot_start_yaw_rad", o.robot_start_yaw_rad);
  b.Nested("diver", [&](FieldBinder& n) { Bind(n, o.diver); });
  b.Nested("elevation_map", [&](FieldBinder& n) { Bind(n, o.elevation_map); });
  b.Nested("detector", [&](FieldBinder& n) { Bind(n, o.detector); });
  b.Nested("tracker", [&](FieldBinder& n) { Bind(n, o.tracker); });
  b.Nested("trajectory", [&](FieldBinder& n) { Bind(n, o.trajectory); });
  b.Nested("controller", [&](FieldBinder& n) { Bind(n, o.controller); });
  b.Nested("vehicle", [&](FieldBinder& n) { Bind(n, o.vehicle); });
}

void Bind(FieldBinder& b, MultirotorModelOptions& o) {
  b.Field("mass_kg", o.mass_kg);
  b.Field("gravity_mps2", o.gravity_mps2);
  BindVector3(b, "drag_Nspm", o.drag_Nspm);
  b.Field("roll_time_constant_s", o.roll_time_constant_s);
  b.Field("pitch_time_constant_s", o.pitch_time_constant_s);
  b.Field("roll_gain", o.roll_gain);
  b.Field("pitch_gain", o.pitch_gain);
}

void Bind(FieldBinder& b, NmpcOptions& o) {
  b.Field("horizon_steps", o.horizon_steps);
  b.Field("step_s", o.step_s);
  b.Nested("model", [&](FieldBinder& n) { Bind(n, o.model); });
  BindVector<9>(b, "state_weights", o.state_weights);
  BindVector3(b, "input_weights", o.input_weights);
  BindVector<9>(b, "terminal_weights", o.terminal_weights);
  b.Field("max_roll_rad", o.max_roll_rad);
  b.Field("max_pitch_rad", o.max_pitch_rad);
  b.Field("min_thrust_N", o.min_thrust_N);
  b.Field("max_thrust_N", o.max_thrust_N);
  b.Field("max_iterations", o.max_iterations);
  b.Enum("jacobian", o.jacobian);
}

void Bind(FieldBinder& b, TerrainFollowingReferenceOptions& o) {
  b.Field("forward_speed_mps", o.forward_speed_mps);
  b.Field("clearance_m", o.clearance_m);
  b.Field("lateral_offset_m", o.lateral_offset_m);
}

void Bind(FieldBinder& b, TerrainFollowingMissionOptions& o) {
  b.Field("duration_s", o.duration_s);
  b.Field("control_period_s", o.control_period_s);
  b.Field("metrics_start_s", o.metrics_start_s);
  BindVector3(b, "start_W", o.start_W);
  b.Field("use_elevation_map", o.use_elevation_map);
  b.Nested("nmpc", [&](FieldBinder& n) { Bind(n, o.nmpc); });
  b.Nested("reference", [&](FieldBinder& n) { Bind(n, o.reference); });
  b.Nested("elevation_map", [&](FieldBinder& n) { Bind(n, o.elevation_map); });
}

SensorRig RigSpec::ToRig() const {
  const SensorRig defaults;
  SensorRig r = rig;
  // Pitching down about body y tips the optical axis (body x) towards −z: a positive rotation
  // about +y. Pitching the nadir camera "forward" tips its axis (−z) towards +x: negative about +y.
  const Eigen::Matrix3d down =
      Eigen::AngleAxisd(forward_tilt_down_deg * kDegToRad, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Eigen::Matrix3d fwd =
      Eigen::AngleAxisd(-downward_tilt_forward_deg * kDegToRad, Eigen::Vector3d::UnitY())
          .toRotationMatrix();
  r.T_B_Cf = MakeSE3(down * defaults.T_B_Cf.linear(), forward_offset_m);
  r.T_B_Cd = MakeSE3(fwd * defaults.T_B_Cd.linear(), downward_offset_m);
  return r;
}

void Bind(FieldBinder& b, RigSpec& o) {
  b.Nested("forward_camera", [&](FieldBinder& n) { Bind(n, o.rig.forward_camera); });
  b.Nested("downward_camera", [&](FieldBinder& n) { Bind(n, o.rig.downward_camera); });
  b.Field("forward_tilt_down_deg", o.forward_tilt_down_deg);
  b.Field("downward_tilt_forward_deg", o.downward_tilt_forward_deg);
  BindVector3(b, "forward_offset_m", o.forward_offset_m);
  BindVector3(b, "downward_offset_m", o.downward_offset_m);
  for (double* v : {&o.forward_tilt_down_deg, &o.downward_tilt_forward_deg}) {
    if (!(std::isfinite(*v) && std::abs(*v) <= 90.0)) {
      b.Fail(v == &o.forward_tilt_down_deg ? "forward_tilt_down_deg" : "downward_tilt_forward_deg",
             "must be within [-90, 90] degrees");
    }
  }
}

}  // namespace reefmap
