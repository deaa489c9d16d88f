#pragma once
// Target setpoint for terrain-relative diver following (thesis §3.5.4).
//
// x–y: the horizontal direction from the robot to the tracked diver, scaled to the distance the
// robot may travel at the target speed over the look-ahead time, is added to the robot's
// position. The thesis does not say when the robot stops; here the advance is the horizontal
// distance to the diver minus follow_distance_m, clamped to ±(target speed × look-ahead), so the
// robot settles follow_distance_m behind the diver and backs off if it gets too close.
// z: terrain height of the elevation map at the target x–y plus the distance to keep
// (thesis: 1.75 m). Where the map has no valid cell at the target, the height under the robot
// is used; if that is missing too, the robot holds its depth.

#include <Eigen/Core>

#include "reefmap/core/navigation/elevation_map.h"
#include "reefmap/core/status.h"

namespace reefmap {

struct TrajectoryGeneratorOptions {
  double target_speed_mps = 0.35;    // speed the x–y direction vector is scaled to, m/s
  double lookahead_s = 2.0;          // the setpoint lies at most target speed × this ahead, s
  double follow_distance_m = 2.5;    // horizontal distance to keep behind the diver, metres
  double terrain_distance_m = 1.75;  // height above the terrain to keep, metres (thesis: 1.75)

  Status Validate() const;
};

enum class TargetHeightSource {
  kMapAtTarget,  // elevation map at the target x–y
  kMapAtRobot,   // map had no cell at the target; used the cell under the robot
  kHoldDepth,    // no map information; target z = robot z
};

struct TrajectoryTarget {
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();  // position setpoint, world
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();  // velocity feed-forward, world
  double terrain_height_m = 0.0;                  // map height used for z (if any)
  TargetHeightSource height_source = TargetHeightSource::kHoldDepth;
};

TrajectoryTarget GenerateTarget(const Eigen::Vector3d& robot_W, const Eigen::Vector3d& diver_W,
                                const ElevationMap& map, const TrajectoryGeneratorOptions& options);

}  // namespace reefmap
