#pragma once
// Headless closed-loop terrain following of a multirotor with NMPC (thesis chapter 2).
//
// Every control period: the downward (forward-tilted) camera's points feed the robot-centric
// elevation map (eq. 2.3); the reference is constant forward speed at map height ahead +
// clearance; the NMPC (eq. 2.1) is solved warm-started and its first input is applied to the
// model of eq. 2.2, integrated with RK4 sub-steps until the next control period.

#include <Eigen/Core>
#include <functional>
#include <vector>

#include "reefmap/core/geometry/se3.h"
#include "reefmap/core/navigation/elevation_map.h"
#include "reefmap/core/navigation/mission_sensors.h"
#include "reefmap/core/navigation/nmpc.h"
#include "reefmap/core/navigation/terrain.h"
#include "reefmap/core/status.h"

namespace reefmap {

struct TerrainFollowingMissionOptions {
  double duration_s = 40.0;       // simulated time, seconds
  double control_period_s = 0.1;  // NMPC solved every this, seconds (= nmpc.step_s)
  // Called with the step's index before every control step; may throw to stop the mission
  // (`reefmap simulate` stops there on Ctrl-C / SIGTERM). Not part of the configuration.
  std::function<void(std::size_t step)> before_step;
  double metrics_start_s = 5.0;   // metrics ignore the initial climb to the clearance, seconds
  Eigen::Vector3d start_W{0.0, 0.0, 5.0};  // initial position, world z up, metres (at rest, level)
  bool use_elevation_map = true;           // false: reference from the true terrain (perfect map)
  NmpcOptions nmpc;                        // eq. 2.1 controller and eq. 2.2 model
  TerrainFollowingReferenceOptions reference;        // forward speed and clearance
  ElevationMapOptions elevation_map = DefaultMap();  // eq. 2.3 map fed by the camera

  static ElevationMapOptions DefaultMap();  // 0.2 m cells, 40 m window
  Status Validate() const;
};

struct TerrainFollowingSample {
  double t_s = 0.0;
  MultirotorState x = MultirotorState::Zero();  // true state at t
  MultirotorInput u = MultirotorInput::Zero();  // input applied over [t, t + period)
  double terrain_height_m = 0.0;                // true terrain under the robot
  double reference_z_m = 0.0;                   // reference altitude for this step (stage 0)
  double solve_time_s = 0.0;                    // NMPC wall time
  int iterations = 0;                           // NMPC iterations
};

struct TerrainFollowingMetrics {
  std::size_t steps = 0;
  double clearance_rmse_m = 0.0;  // RMSE of (z − terrain) − clearance, t ≥ metrics_start_s
  double clearance_max_error_m = 0.0;  // max |(z − terrain) − clearance|
  double median_solve_time_s = 0.0;    // NMPC solve time per control step, median
  double max_solve_time_s = 0.0;
  double mean_iterations = 0.0;
};

struct TerrainFollowingResult {
  std::vector<TerrainFollowingSample> samples;
  TerrainFollowingMetrics metrics;
};

// Body pose of the multirotor state (Z-Y-X Euler angles, body x forward, z up).
SE3d MultirotorPose(const MultirotorState& x);

// Throws InputError for invalid options, no terrain under the start or under the robot during
// the mission, or a start below the terrain. `sensors` supplies the downward camera (rig().T_B_Cd); unused with a perfect map.
TerrainFollowingResult RunTerrainFollowingMission(const TerrainFollowingMissionOptions& options,
                                                  const TerrainHeightFn& terrain,
                                                  MissionSensors* sensors);

}  // namespace reefmap
