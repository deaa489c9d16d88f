#pragma once
// Scene spec files for `reefmap generate`: everything that determines a synthetic sequence.
//
//   scene: coral_reef                  # registry name (SceneCatalog)
//   scene_options: {size_x_m: 12}      # that scene's Options fields
//   seed: 1                            # scene layout and every noise draw
//   camera: {fx: 262.5, fy: 262.5, cx: 159.5, cy: 119.5, width: 320, height: 240}
//   # or camera_preset: tum_fr1       (third_party_configs/cameras; also sets depth_scale)
//   trajectory: {type: lawnmower, frames: 40, rate_hz: 10, altitude_z_m: 2.5, …}
//   #   type: lawnmower | orbit | line | loop | tum_file (file: poses.txt, relative to the spec)
//   #   frames: N > 0 samples the path with exactly N poses (speed derived); 0 uses speed_mps
//   render: {underwater: true, …}      # RenderOptions
//   camera_noise: {full_well_electrons: 2000, …}  # CameraNoiseOptions (a consumer RGB-D
//                                      #   colour camera by default; none = the exact render)
//   depth_noise: {preset: kinect_v1}   # none | preset name | preset file, then field overrides
//   segmentation_noise: {blobs_per_frame: 2, …}   # labels/ is noisy, gt_labels/ exact
//   #   or {preset: cnn_like, …}: a preset name (none, cnn_like) or a YAML file of these
//   #   fields, relative to the spec; the block's other keys override it
//   pose_drift: {…}                    # optional: odometry.txt drifts from groundtruth.txt
//   diver: {start_m: [0, 0, 1], velocity_mps: [0.2, 0, 0], yaw_deg: 0, height_m: 1.8}  # optional
//   depth_scale: 5000                  # depth PNG units per metre
//
// Unknown keys anywhere are errors naming the key, the file and the line.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

#include <Eigen/Core>
#include <yaml-cpp/yaml.h>

#include "reefmap/core/geometry/pinhole_camera.h"
#include "reefmap/core/geometry/se3.h"
#include "reefmap/datasets/io/association.h"
#include "reefmap/datasets/noise/camera_noise.h"
#include "reefmap/datasets/noise/depth_noise.h"
#include "reefmap/datasets/noise/pose_drift.h"
#include "reefmap/datasets/noise/segmentation_noise.h"
#include "reefmap/datasets/render/render_options.h"
#include "reefmap/datasets/scenes/scene_registry.h"
#include "reefmap/datasets/trajectory/scripted_paths.h"

namespace reefmap {

enum class TrajectoryKind { kLawnmower, kOrbit, kLine, kLoop, kTumFile };
// "lawnmower", "orbit", "line", "loop", "tum_file".
const char* TrajectoryKindName(TrajectoryKind kind);
// Throws InputError listing the known names.
TrajectoryKind ParseTrajectoryKind(const std::string& name);

struct TrajectorySpec {
  TrajectoryKind kind = TrajectoryKind::kOrbit;  // which path
  LawnmowerOptions lawnmower;                    // used for kLawnmower
  OrbitOptions orbit;                            // used for kOrbit
  StraightLineOptions line;                      // used for kLine
  LoopOptions loop;                              // used for kLoop
  PathTiming timing;                             // speed and rate of the scripted paths
  std::filesystem::path tum_file;                // kTumFile: absolute path of the TUM trajectory
  // > 0: exactly this many poses (scripted paths derive their speed from it, TUM files are cut
  // to it); 0: the path as its speed and rate give it (whole TUM file).
  int frames = 0;
};

// Throws InputError naming the field or the file and line of a bad TUM line.
Trajectory MakeTrajectory(const TrajectorySpec& spec);

// A diver moving at constant velocity (zero = static), prone, head along its yaw; or along a
// recorded path (path_file, e.g. the diver.tum of `reefmap simulate`), which replaces start,
// velocity and yaw.
struct DiverPlacement {
  DiverOptions options;                           // the diver mesh
  Eigen::Vector3d start_m{0.0, 0.0, 1.0};         // hip position in W at the first frame
  Eigen::Vector3d velocity_mps{0.0, 0.0, 0.0};    // constant velocity in W
  double yaw_deg = 0.0;                           // heading of the diver's head (x) from W x about z
  std::filesystem::path path_file;                // TUM file of T_W_D (absolute once parsed)
  PoseInterpolator path;                          // path_file's poses, loaded by the parser
  // T_W_D at `elapsed_s` seconds after the first frame: on a path, the path's pose that long
  // after its first stamp (interpolated). Throws InputError naming path_file past its end.
  SE3d PoseAt(double elapsed_s) const;
};

struct GeneratorSpec {
  std::filesystem::path file;       // the spec file (absolute), for provenance
  std::uint64_t seed = 1;           // scene layout and every noise draw
  SceneSpec scene;                  // which scene, with its options
  PinholeCamera camera{262.5, 262.5, 159.5, 119.5, 320, 240};  // intrinsics of every frame
  std::string camera_preset;        // preset name when the camera came from one
  TrajectorySpec trajectory;        // camera path (T_W_C)
  RenderOptions render;             // shading and underwater model
  CameraNoiseOptions camera_noise;  // lens and sensor between the render and rgb/
  std::string depth_noise_preset = "none";  // none | preset name | preset file
  DepthNoiseOptions depth_noise;    // the preset with the spec's overrides
  std::string segmentation_noise_preset = "none";  // preset name or file
  SegmentationNoiseOptions segmentation_noise;  // the preset with the spec's overrides; turns gt_labels into labels
  std::optional<PoseDriftOptions> pose_drift;   // set: odometry.txt is written
  std::optional<DiverPlacement> diver;          // set: a dynamic diver is rendered
  double depth_scale = 5000.0;      // depth PNG units per metre
  YAML::Node resolved;              // every field with its value (spec.resolved.yaml)
};

// Loads `file`, applies `overrides` (a map of dotted keys such as "depth_noise.preset" → value,
// or null) and then `seed` (when set) over the file's seed. Throws InputError naming the file,
// key and line of any problem: unknown key or scene, wrong type, invalid value.
GeneratorSpec LoadGeneratorSpec(const std::filesystem::path& file,
                                const YAML::Node& overrides = YAML::Node(),
                                std::optional<std::uint64_t> seed = std::nullopt);

// The same from an already loaded document; relative paths resolve against `file`'s folder.
GeneratorSpec ParseGeneratorSpec(const YAML::Node& root, const std::filesystem::path& file,
                                 std::optional<std::uint64_t> seed = std::nullopt);

}  // namespace reefmap
