#pragma once
// Mission files for `reefmap simulate`: one closed-loop navigation experiment of thesis
// chapters 2–3 on a rendered scene.
//
//   mission: diver_following          # diver_following (ch. 3, AUV) | terrain_following (ch. 2)
//   seed: 1                           # scene layout, sensor noise, detector noise
//   scene: coral_reef                 # any registry scene (SceneCatalog), as in scene specs
//   scene_options: {size_x_m: 40}
//   rig:                              # cameras and their mounting (RigSpec)
//     forward_camera: {fx: 240, fy: 240, cx: 159.5, cy: 119.5, width: 320, height: 240}
//     downward_tilt_forward_deg: 0
//   sensors: {downward_stride_px: 4, max_range_m: 8, depth_noise: {model: stereo}, render: {…}}
//   diver_mesh: {height_m: 1.8}       # diver_following: the rendered diver
//   tracker_preset: tuned             # diver_following: tuned (default) | thesis, applied
//                                     # before options.tracker's own keys
//   options: {duration_s: 120, …}     # DiverMissionOptions / TerrainFollowingMissionOptions
//   sequence:                         # optional: render the downward camera along the flight
//     rate_hz: 10                     # into a reefmap sequence (every k-th control step)
//     camera: {…}                     # generator-spec keys: camera | camera_preset, render,
//     depth_noise: {preset: kinect_v1}#   depth_noise, segmentation_noise, pose_drift, depth_scale
//
// Unknown keys anywhere are errors naming the key, the file and the line.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

#include <yaml-cpp/yaml.h>

#include "reefmap/core/navigation/mission.h"
#include "reefmap/core/navigation/terrain_following_mission.h"
#include "reefmap/experiments/simulate/rendered_mission_sensors.h"
#include "reefmap/datasets/scenes/scene_registry.h"
#include "reefmap/core/enum_names.h"

namespace reefmap {

enum class MissionKind { kDiverFollowing, kTerrainFollowing };
template <>
struct EnumNames<MissionKind> {
  static constexpr const char* kWhat = "mission";
  static constexpr EnumNameEntry<MissionKind> kTable[] = {
      {MissionKind::kDiverFollowing, "diver_following"},
      {MissionKind::kTerrainFollowing, "terrain_following"},
  };
};

enum class SequenceView { kDownward, kForward };
template <>
struct EnumNames<SequenceView> {
  static constexpr const char* kWhat = "view";
  static constexpr EnumNameEntry<SequenceView> kTable[] = {
      {SequenceView::kDownward, "downward"},
      {SequenceView::kForward, "forward"},
  };
};

struct MissionSequenceSpec {
  double rate_hz = 10.0;  // frames per second of flight (≤ the control rate)
  SequenceView view = SequenceView::kDownward;  // which camera of the rig is recorded
  YAML::Node generator;   // the generator-spec keys of the block (without rate_hz)
};

struct MissionConfig {
  std::filesystem::path file;  // the mission file (absolute)
  std::string name;            // file stem, e.g. "diver_coral_reef"
  MissionKind kind = MissionKind::kDiverFollowing;
  std::uint64_t seed = 1;
  std::string scene_name;      // registry key
  YAML::Node scene_options;    // as written (for the sequence's generator spec)
  SceneSpec scene;             // validated
  RenderedSensorsOptions sensors;  // rig included
  DiverOptions diver_mesh;                        // kDiverFollowing
  DiverMissionOptions diver_mission;              // kDiverFollowing
  TerrainFollowingMissionOptions terrain_mission; // kTerrainFollowing
  std::optional<MissionSequenceSpec> sequence;
  YAML::Node resolved;  // every field with its value (config.resolved.yaml)
};

// Loads and validates `file`; `seed` (when set) replaces the file's seed. Throws InputError
// naming the file, key and line: unknown keys, wrong types, impossible parameters (dt ≤ 0,
// negative distances, …).
MissionConfig LoadMissionConfig(const std::filesystem::path& file,
                                std::optional<std::uint64_t> seed = std::nullopt);

// Control steps per second of the mission's closed loop.
double ControlRateHz(const MissionConfig& config);

}  // namespace reefmap
