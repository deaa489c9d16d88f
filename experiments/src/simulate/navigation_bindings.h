#pragma once
// Bind() functions of the navigation options (core/navigation) for mission configs; the YAML
// keys are the C++ field names (see options_binding.h).

#include "reefmap/core/navigation/mission.h"
#include "reefmap/core/navigation/terrain_following_mission.h"
#include "reefmap/experiments/simulate/rendered_mission_sensors.h"
#include "reefmap/experiments/options_binding.h"

namespace reefmap {

void Bind(FieldBinder& b, PointNoiseOptions& o);
void Bind(FieldBinder& b, ElevationMapOptions& o);
void Bind(FieldBinder& b, DiverPathOptions& o);
void Bind(FieldBinder& b, DiverDetectorOptions& o);
void Bind(FieldBinder& b, DiverTrackerOptions& o);
void Bind(FieldBinder& b, TrajectoryGeneratorOptions& o);
void Bind(FieldBinder& b, PositionControllerOptions& o);
void Bind(FieldBinder& b, AuvModelOptions& o);
void Bind(FieldBinder& b, DiverMissionOptions& o);
void Bind(FieldBinder& b, MultirotorModelOptions& o);
void Bind(FieldBinder& b, NmpcOptions& o);
void Bind(FieldBinder& b, TerrainFollowingReferenceOptions& o);
void Bind(FieldBinder& b, TerrainFollowingMissionOptions& o);

// The camera rig: both cameras' intrinsics and their mounting as tilts from the default mounts
// (forward camera along body x, downward camera along −body z), plus their body-frame offsets.
struct RigSpec {
  SensorRig rig;                   // intrinsics; mounts are rebuilt by ToRig()
  double forward_tilt_down_deg = 0.0;     // forward camera pitched down about body y
  double downward_tilt_forward_deg = 0.0; // downward camera pitched towards body +x
  Eigen::Vector3d forward_offset_m{0.2, 0.0, 0.0};    // forward camera centre in the body frame
  Eigen::Vector3d downward_offset_m{0.0, 0.0, -0.1};  // downward camera centre in the body frame
  SensorRig ToRig() const;
};
void Bind(FieldBinder& b, RigSpec& o);

}  // namespace reefmap
