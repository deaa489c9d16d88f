#pragma once
// Headless closed-loop terrain-relative diver following (thesis chapter 3, Fig. 3.2).
//
// Every control step (20 Hz by default) the runner: moves the diver along its path; feeds the
// downward camera's point cloud into the robot-centric elevation map; detects the diver in the
// forward camera (eq. 3.1) and runs the tracker (eqs. 3.2–3.3); generates the target setpoint
// (§3.5.4); computes thrust and desired attitude (eqs. 3.4–3.9); and integrates the AUV model.
// Sensors come through MissionSensors, so rendered cameras can replace the analytic ones.
// The result is a time series plus metrics; nothing is printed or written.

#include <functional>
#include <random>
#include <vector>

#include <Eigen/Core>

#include "reefmap/core/geometry/se3.h"
#include "reefmap/core/navigation/auv_model.h"
#include "reefmap/core/navigation/diver_detector.h"
#include "reefmap/core/navigation/diver_path.h"
#include "reefmap/core/navigation/diver_tracker.h"
#include "reefmap/core/navigation/elevation_map.h"
#include "reefmap/core/navigation/mission_sensors.h"
#include "reefmap/core/navigation/position_controller.h"
#include "reefmap/core/navigation/terrain.h"
#include "reefmap/core/navigation/trajectory_generator.h"
#include "reefmap/core/status.h"

namespace reefmap {

struct DiverMissionOptions {
  double dt_s = 0.05;             // control period, seconds (20 Hz, as the thesis' filter)
  // Called with the step's index before every control step; may throw to stop the mission
  // (`reefmap simulate` stops there on Ctrl-C / SIGTERM). Not part of the mission's
  // configuration.
  std::function<void(std::size_t step)> before_step;
  double duration_s = 120.0;      // simulated time, seconds
  double metrics_start_s = 20.0;  // metrics ignore the initial descent before this time, seconds
  Eigen::Vector3d robot_start_W{-3.0, 0.0, -2.0};  // initial position, world (z up), metres
  double robot_start_yaw_rad = 0.0;                // initial heading about world z
  DiverPathOptions diver;                          // diver path and height above the terrain
  ElevationMapOptions elevation_map;               // eq. 2.3 map fed by the downward camera
  DiverDetectorOptions detector;                   // eq. 3.1 detector on the forward camera
  DiverTrackerOptions tracker;                     // eqs. 3.2–3.3; tracker.dt_s must equal dt_s
  TrajectoryGeneratorOptions trajectory;           // §3.5.4 (terrain_distance_m: thesis 1.75 m)
  PositionControllerOptions controller;            // eqs. 3.4–3.9
  AuvModelOptions vehicle;                         // HippoCampus-like rigid body

  Status Validate() const;
};

// One control step.
struct DiverMissionSample {
  double t_s = 0.0;
  SE3d T_W_B = SE3d::Identity();          // robot body pose
  SE3d T_W_D = SE3d::Identity();          // diver pose (ground truth)
  double terrain_under_robot_m = 0.0;     // true terrain z under the robot
  double map_height_under_robot_m = 0.0;  // elevation map z under the robot (NaN: unknown)
  bool diver_visible = false;             // at least detector.min_pixels diver pixels in view
  DiverDetection detection;               // detector output (incl. false positives)
  bool track_valid = false;               // tracker initialised
  Eigen::Vector3d track_W = Eigen::Vector3d::Zero();   // tracked diver position
  Eigen::Vector3d target_W = Eigen::Vector3d::Zero();  // position setpoint
  double thrust_N = 0.0;                               // commanded thrust after limits
};

struct DiverMissionMetrics {
  std::size_t steps = 0;                   // control steps simulated
  std::size_t metric_steps = 0;            // steps at t ≥ metrics_start_s
  double altitude_rmse_m = 0.0;            // RMSE of (z − terrain) − terrain_distance_m
  double altitude_max_error_m = 0.0;       // max |(z − terrain) − terrain_distance_m|
  double following_distance_rmse_m = 0.0;  // RMSE of horizontal distance − follow_distance_m
  double diver_in_view_fraction = 0.0;     // fraction of steps with the diver visible
  double tracker_rmse_m = 0.0;             // RMSE of ‖track − diver‖ (blind periods included)
  std::size_t detections = 0;              // steps with a detection carrying a measurement
  std::size_t false_positives = 0;         // of which simulated false positives
  double sensor_time_s = 0.0;              // wall time in the sensors
  double total_time_s = 0.0;               // wall time of the whole run
};

struct DiverMissionResult {
  std::vector<DiverMissionSample> samples;
  DiverMissionMetrics metrics;
  ElevationGrid elevation_map;  // the robot-centric map at the end of the mission
};

// Runs the mission. Throws InputError for invalid options, no terrain under the robot's start,
// along the diver's path or under the robot during the mission, or a start below the terrain.
// `rng` (not null) drives the detector noise (the sensors own theirs); same seeds give identical
// results.
DiverMissionResult RunDiverMission(const DiverMissionOptions& options,
                                   const TerrainHeightFn& terrain, MissionSensors* sensors,
                                   std::mt19937_64* rng);

}  // namespace reefmap
