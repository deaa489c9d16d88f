#pragma once
// Scripted camera paths sampled at a fixed frame rate and speed.

#include <Eigen/Core>

#include "reefmap/core/status.h"
#include "reefmap/datasets/trajectory/trajectory.h"

namespace reefmap {

struct PathTiming {
  double speed_mps = 0.5;       // camera speed along the path
  double frame_rate_hz = 10.0;  // poses per second
  double start_stamp_s = 0.0;   // stamp of the first pose
  Status Validate() const;
};

// Boustrophedon survey: lines along x spaced along y, camera looking straight down at a fixed
// altitude with a constant heading (+x up in the image), as a gimballed survey camera.
struct LawnmowerOptions {
  double x_min_m = -10.0, x_max_m = 10.0;  // extent of each survey line
  double y_min_m = -10.0, y_max_m = 10.0;  // first and last line
  double line_spacing_m = 2.0;             // distance between lines (> 0)
  double altitude_z_m = 3.0;               // world z of the camera
  PathTiming timing;
  Status Validate() const;
};

// Circle around `centre_m` at `height_above_m`, always looking at the centre.
struct OrbitOptions {
  Eigen::Vector3d centre_m{0.0, 0.0, 0.0};  // point looked at
  double radius_m = 5.0;                    // horizontal distance to the centre (> 0)
  double height_above_m = 3.0;              // camera height above the centre
  double revolutions = 1.0;                 // turns (> 0); 1 ends where it started
  PathTiming timing;
  Status Validate() const;
};

// Straight segment, the camera looking along the direction of travel pitched down.
struct StraightLineOptions {
  Eigen::Vector3d start_m{-5.0, 0.0, 3.0};  // first camera position
  Eigen::Vector3d end_m{5.0, 0.0, 3.0};     // last camera position (≠ start)
  double pitch_down_deg = 45.0;             // 0 looks horizontally, 90 straight down (< 90)
  PathTiming timing;
  Status Validate() const;
};

// A closed circuit for loop closure: a circle travelled once, looking along the direction of
// travel pitched down; the last pose equals the first exactly.
struct LoopOptions {
  Eigen::Vector3d centre_m{0.0, 0.0, 3.0};  // centre of the circle (camera height included)
  double radius_m = 6.0;                    // circle radius (> 0)
  double pitch_down_deg = 60.0;             // 0 looks horizontally, 90 straight down (< 90)
  PathTiming timing;
  Status Validate() const;
};

// Each throws InputError naming the field when the options are invalid.
Trajectory MakeLawnmower(const LawnmowerOptions& options);
Trajectory MakeOrbit(const OrbitOptions& options);
Trajectory MakeStraightLine(const StraightLineOptions& options);
Trajectory MakeLoop(const LoopOptions& options);

}  // namespace reefmap
