#include "reefmap/experiments/generate/generator_spec.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "reefmap/core/resource_limits.h"
#include "reefmap/core/status.h"
#include "reefmap/datasets/io/sequence_metadata.h"
#include "reefmap/datasets/io/yaml_load.h"
#include "reefmap/datasets/noise/noise_presets.h"
#include "reefmap/experiments/experiment_config.h"
#include "reefmap/experiments/generate/dataset_bindings.h"
#include "reefmap/experiments/options_binding.h"

namespace reefmap {
namespace {

namespace fs = std::filesystem;
constexpr double kPi = 3.14159265358979323846;

const std::set<std::string> kTopLevelKeys = {
    "scene",  "scene_options", "seed",       "camera",      "camera_preset",      "trajectory",
    "render", "camera_noise",  "depth_noise", "pose_drift", "diver",  "segmentation_noise",
    "depth_scale"};


template <typename T>
T Scalar(const YAML::Node& root, const char* key, const fs::path& file) {
  try {
    return root[key].as<T>();
  } catch (const YAML::Exception&) {
    throw InputError(YamlWhere(file, root[key]) + ": " + key + " has the wrong type");
  }
}

// A path written in the spec, relative to the spec's folder.
std::string ResolveRelative(const std::string& path, const fs::path& file) {
  if (path.empty() || fs::path(path).is_absolute()) return path;
  return (file.parent_path() / path).lexically_normal().string();
}

// A preset name, or a preset file relative to the spec's folder.
std::string ResolvePresetReference(const std::string& name_or_file, const fs::path& file) {
  const std::string relative = ResolveRelative(name_or_file, file);
  return fs::is_regular_file(relative) ? relative : name_or_file;
}

// A built-in segmentation-noise preset, or a YAML file (relative to the spec) of the
// segmentation_noise fields. `where` is the spec's preset key, for messages.
SegmentationNoiseOptions LoadSegmentationNoisePreset(const std::string& name, const fs::path& file,
                                                     const YAML::Node& where) {
  if (const std::optional<SegmentationNoiseOptions> preset = SegmentationNoisePreset(name)) {
    return *preset;
  }
  const fs::path preset_file = ResolveRelative(name, file);
  if (!fs::is_regular_file(preset_file)) {
    std::string known;
    for (const std::string& n : SegmentationNoisePresetNames()) known += (known.empty() ? "" : ", ") + n;
    throw InputError(YamlWhere(file, where) + ": segmentation_noise.preset: '" + name +
                     "' is neither a preset (" + known + ") nor a file");
  }
  const YAML::Node root = LoadYamlFileStrict(preset_file);
  SegmentationNoiseOptions o;
  ReadOptions(root, preset_file, "segmentation noise preset: ", &o,
              [](FieldBinder& b, SegmentationNoiseOptions& x) { Bind(b, x); });
  ThrowIfInvalid(o.Validate(), preset_file, root, "segmentation noise preset: ");
  return o;
}

void BindTrajectory(FieldBinder& b, TrajectorySpec& t) {
  b.Enum("type", t.kind);
  b.Field("frames", t.frames);
  if (t.kind == TrajectoryKind::kTumFile) {
    std::string file = t.tum_file.string();
    b.Field("file", file);
    t.tum_file = file;
    return;
  }
  b.Field("rate_hz", t.timing.frame_rate_hz);
  b.Field("speed_mps", t.timing.speed_mps);
  b.Field("start_stamp_s", t.timing.start_stamp_s);
  switch (t.kind) {
    case TrajectoryKind::kLawnmower: Bind(b, t.lawnmower); break;
    case TrajectoryKind::kOrbit: Bind(b, t.orbit); break;
    case TrajectoryKind::kLine: Bind(b, t.line); break;
    case TrajectoryKind::kLoop: Bind(b, t.loop); break;
    case TrajectoryKind::kTumFile: break;
  }
}

// The spec with its one timing copied into every scripted path's options.
TrajectorySpec WithTiming(TrajectorySpec t) {
  t.lawnmower.timing = t.orbit.timing = t.line.timing = t.loop.timing = t.timing;
  return t;
}

Status ValidateTrajectory(const TrajectorySpec& spec) {
  if (spec.frames < 0) {
    return Status::Error("frames must be ≥ 0 (got " + std::to_string(spec.frames) + ")");
  }
  const TrajectorySpec t = WithTiming(spec);
  switch (t.kind) {
    case TrajectoryKind::kLawnmower: return t.lawnmower.Validate();
    case TrajectoryKind::kOrbit: return t.orbit.Validate();
    case TrajectoryKind::kLine: return t.line.Validate();
    case TrajectoryKind::kLoop: return t.loop.Validate();
    case TrajectoryKind::kTumFile:
      return t.tum_file.empty() ? Status::Error("file is required for type tum_file") : Status::Ok();
  }
  return Status::Ok();
}

void BindDiver(FieldBinder& b, DiverPlacement& d) {
  // The parser sets a placeholder path_file when the block has one: then the path, not the
  // constant-velocity fields, is bound (and resolved).
  if (d.path_file.empty()) {
    BindVector3(b, "start_m", d.start_m);
    BindVector3(b, "velocity_mps", d.velocity_mps);
    b.Field("yaw_deg", d.yaw_deg);
  } else {
    std::string path_file = d.path_file.string();
    b.Field("path_file", path_file);
    d.path_file = path_file;
  }
  Bind(b, d.options);
}

Status ValidateDiver(const DiverPlacement& d) {
  if (!d.start_m.allFinite()) return Status::Error("start_m must be finite");
  if (!d.velocity_mps.allFinite()) return Status::Error("velocity_mps must be finite");
  if (!std::isfinite(d.yaw_deg)) return Status::Error("yaw_deg must be finite");
  return d.options.Validate();
}

// Arc length of a scripted path (for `frames`: speed = length · rate / (frames − 1)).
double PathLength(const TrajectorySpec& t) {
  switch (t.kind) {
    case TrajectoryKind::kLawnmower: {
      const LawnmowerOptions& o = t.lawnmower;
      const int lines =
          1 + static_cast<int>(std::floor((o.y_max_m - o.y_min_m) / o.line_spacing_m + 1e-9));
      return lines * std::abs(o.x_max_m - o.x_min_m) + (lines - 1) * o.line_spacing_m;
    }
    case TrajectoryKind::kOrbit: return 2.0 * kPi * t.orbit.radius_m * t.orbit.revolutions;
    case TrajectoryKind::kLine: return (t.line.end_m - t.line.start_m).norm();
    case TrajectoryKind::kLoop: return 2.0 * kPi * t.loop.radius_m;
    case TrajectoryKind::kTumFile: break;
  }
  return 0.0;
}

Trajectory MakeScriptedPath(const TrajectorySpec& spec) {
  const TrajectorySpec t = WithTiming(spec);
  switch (t.kind) {
    case TrajectoryKind::kLawnmower: return MakeLawnmower(t.lawnmower);
    case TrajectoryKind::kOrbit: return MakeOrbit(t.orbit);
    case TrajectoryKind::kLine: return MakeStraightLine(t.line);
    case TrajectoryKind::kLoop: return MakeLoop(t.loop);
    case TrajectoryKind::kTumFile: break;
  }
  return {};
}

}  // namespace

Trajectory MakeTrajectory(const TrajectorySpec& spec) {
  const std::size_t max_frames = CurrentResourceLimits().max_generated_frames;
  const std::string hint = " (limit max_generated_frames = " + std::to_string(max_frames) +
                           "; raise it with --limit max_generated_frames=N)";
  if (spec.frames > 0 && static_cast<std::size_t>(spec.frames) > max_frames) {
    throw InputError("trajectory.frames is " + std::to_string(spec.frames) + ", above the limit" + hint);
  }
  if (spec.kind != TrajectoryKind::kTumFile && spec.frames == 0) {
    // The path's own sampling: length / speed × rate poses, checked before they are made.
    const double poses = PathLength(spec) / spec.timing.speed_mps * spec.timing.frame_rate_hz + 1.0;
    if (!(poses <= static_cast<double>(max_frames))) {
      throw InputError("trajectory: the " + std::string(EnumName(spec.kind)) +
                       " path at speed_mps " + std::to_string(spec.timing.speed_mps) + " and rate_hz " +
                       std::to_string(spec.timing.frame_rate_hz) + " has about " +
                       std::to_string(poses) + " poses, above the limit" + hint);
    }
  }
  Trajectory path;
  if (spec.kind == TrajectoryKind::kTumFile) {
    path = ReadTumTrajectory(spec.tum_file);
    if (path.empty()) throw InputError(spec.tum_file.string() + ": the trajectory has no poses");
  } else if (spec.frames > 0) {
    TrajectorySpec t = spec;
    // Slightly below the exact step so that round-off never drops the last sample.
    const double steps = std::max(1, spec.frames - 1);
    t.timing.speed_mps = PathLength(spec) * spec.timing.frame_rate_hz / steps * (1.0 - 1e-9);
    path = MakeScriptedPath(t);
  } else {
    path = MakeScriptedPath(spec);
  }
  if (spec.frames > 0) {
    if (path.size() < static_cast<std::size_t>(spec.frames)) {
      throw InputError("trajectory.frames is " + std::to_string(spec.frames) + " but the " +
                       EnumName(spec.kind) + " trajectory has only " +
                       std::to_string(path.size()) + " poses");
    }
    path.resize(static_cast<std::size_t>(spec.frames));
  }
  if (path.size() > max_frames) {
    throw InputError(spec.tum_file.string() + ": " + std::to_string(path.size()) +
                     " poses, above the limit" + hint);
  }
  return path;
}

SE3d DiverPlacement::PoseAt(double elapsed_s) const {
  if (!path.empty()) {
    const double first = path.poses().front().stamp, last = path.poses().back().stamp;
    const std::optional<SE3d> T_W_D = path.At(first + elapsed_s);
    if (!T_W_D) {
      throw InputError(path_file.string() + ": the diver path covers " +
                       std::to_string(last - first) + " s, a frame " +
                       std::to_string(elapsed_s) + " s after the first is outside it or in a gap");
    }
    return *T_W_D;
  }
  SE3d T_W_D = SE3d::Identity();
  T_W_D.linear() = Eigen::AngleAxisd(yaw_deg * kPi / 180.0, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T_W_D.translation() = start_m + velocity_mps * elapsed_s;
  return T_W_D;
}

GeneratorSpec ParseGeneratorSpec(const YAML::Node& root, const fs::path& file,
                                 std::optional<std::uint64_t> seed) {
  if (!root || !root.IsMap()) throw InputError(file.string() + ": a scene spec must be a YAML map");
  CheckYamlKeys(root, kTopLevelKeys, file, "");
  GeneratorSpec spec;
  spec.file = fs::absolute(file).lexically_normal();
  YAML::Node resolved(YAML::NodeType::Map);

  if (!root["scene"]) throw InputError(file.string() + ": scene is required (a registry name)");
  const std::string scene_name = Scalar<std::string>(root, "scene", file);
  try {
    spec.scene = DefaultSceneSpec(scene_name);
  } catch (const InputError& e) {
    throw InputError(YamlWhere(file, root["scene"]) + ": scene: " + e.what());
  }
  resolved["scene"] = scene_name;
  resolved["scene_options"] = ReadOptions(root["scene_options"], file, "scene_options.", &spec.scene,
                                          [](FieldBinder& b, SceneSpec& s) { Bind(b, s); });
  if (auto* mesh = std::get_if<MeshFileOptions>(&spec.scene)) {
    mesh->path = ResolveRelative(mesh->path, file);
  }
  ThrowIfInvalid(std::visit([](const auto& o) { return o.Validate(); }, spec.scene), file,
                 root["scene_options"], "scene_options.");

  spec.seed = root["seed"] ? Scalar<std::uint64_t>(root, "seed", file) : 1;
  if (seed) spec.seed = *seed;
  resolved["seed"] = spec.seed;

  if (root["camera"] && root["camera_preset"]) {
    throw InputError(YamlWhere(file, root["camera_preset"]) + ": give camera or camera_preset, not both");
  }
  if (root["camera_preset"]) {
    spec.camera_preset = Scalar<std::string>(root, "camera_preset", file);
    try {
      const CameraPreset preset = LoadCameraPreset(ResolvePresetReference(spec.camera_preset, file));
      spec.camera = preset.camera;
      spec.depth_scale = preset.depth_scale;
    } catch (const InputError& e) {
      throw InputError(YamlWhere(file, root["camera_preset"]) + ": camera_preset: " + e.what());
    }
    resolved["camera_preset"] = spec.camera_preset;
  }
  resolved["camera"] = ReadOptions(root["camera"], file, "camera.", &spec.camera,
                                   [](FieldBinder& b, PinholeCamera& c) { Bind(b, c); });
  ThrowIfInvalid(spec.camera.Validate(), file, root["camera"], "camera.");
  ThrowIfInvalid(CheckImageSizeLimit(spec.camera.width, spec.camera.height), file, root["camera"],
                 "camera: ");

  resolved["trajectory"] = ReadOptions(root["trajectory"], file, "trajectory.", &spec.trajectory,
                                       BindTrajectory);
  if (spec.trajectory.kind == TrajectoryKind::kTumFile) {
    spec.trajectory.tum_file = ResolveRelative(spec.trajectory.tum_file.string(), file);
  }
  ThrowIfInvalid(ValidateTrajectory(spec.trajectory), file, root["trajectory"], "trajectory.");
  if (spec.trajectory.frames > 0 &&
      static_cast<std::size_t>(spec.trajectory.frames) > CurrentResourceLimits().max_generated_frames) {
    const YAML::Node frames = root["trajectory"] ? root["trajectory"]["frames"] : YAML::Node();
    throw InputError(YamlWhere(file, frames ? frames : root["trajectory"]) + ": trajectory.frames is " +
                     std::to_string(spec.trajectory.frames) + ", above the limit max_generated_frames = " +
                     std::to_string(CurrentResourceLimits().max_generated_frames) +
                     " (raise it with --limit max_generated_frames=N)");
  }

  resolved["render"] = ReadOptions(root["render"], file, "render.", &spec.render,
                                   [](FieldBinder& b, RenderOptions& o) { Bind(b, o); });
  ThrowIfInvalid(spec.render.Validate(), file, root["render"], "render.");

  // `camera_noise: none` is the exact render; a map overrides the default camera's fields.
  const YAML::Node camera_block = root["camera_noise"];
  const bool camera_none = camera_block && camera_block.IsScalar() && camera_block.Scalar() == "none";
  if (camera_block && camera_block.IsScalar() && !camera_none) {
    throw InputError(YamlWhere(file, camera_block) + ": camera_noise must be none or a map of its "
                     "fields (got '" + camera_block.Scalar() + "')");
  }
  if (camera_none) spec.camera_noise = CameraNoiseOptions::None();
  resolved["camera_noise"] = ReadOptions(camera_none ? YAML::Node() : camera_block, file,
                                         "camera_noise.", &spec.camera_noise,
                                         [](FieldBinder& b, CameraNoiseOptions& o) { Bind(b, o); });
  ThrowIfInvalid(spec.camera_noise.Validate(), file, camera_block, "camera_noise.");

  // The preset is the base the block's other keys override, so it is read first.
  const YAML::Node depth_block = root["depth_noise"];
  if (depth_block && depth_block.IsMap() && depth_block["preset"]) {
    spec.depth_noise_preset = Scalar<std::string>(depth_block, "preset", file);
  }
  if (spec.depth_noise_preset == "none") {
    // A perfect sensor: no noise, no range limits, no grazing dropouts (keys below may add them).
    spec.depth_noise.model = DepthNoiseModel::kNone;
    spec.depth_noise.min_depth_m = 0.0;
    spec.depth_noise.max_depth_m = 1e6;
    spec.depth_noise.max_incidence_deg = 90.0;
  } else {
    try {
      spec.depth_noise = LoadDepthNoisePreset(ResolvePresetReference(spec.depth_noise_preset, file));
    } catch (const InputError& e) {
      throw InputError(YamlWhere(file, depth_block["preset"]) + ": depth_noise.preset: " + e.what());
    }
  }
  resolved["depth_noise"] = ReadOptions(depth_block, file, "depth_noise.", &spec,
                                        [](FieldBinder& b, GeneratorSpec& s) {
                                          b.Field("preset", s.depth_noise_preset);
                                          Bind(b, s.depth_noise);
                                        });
  ThrowIfInvalid(spec.depth_noise.Validate(), file, depth_block, "depth_noise.");

  // As for depth noise, the preset is the base the block's other keys override.
  const YAML::Node segmentation_block = root["segmentation_noise"];
  YAML::Node segmentation_preset;
  if (segmentation_block && segmentation_block.IsMap() && segmentation_block["preset"]) {
    segmentation_preset = segmentation_block["preset"];
    spec.segmentation_noise_preset = Scalar<std::string>(segmentation_block, "preset", file);
  }
  spec.segmentation_noise =
      LoadSegmentationNoisePreset(spec.segmentation_noise_preset, file, segmentation_preset);
  resolved["segmentation_noise"] =
      ReadOptions(segmentation_block, file, "segmentation_noise.", &spec,
                  [](FieldBinder& b, GeneratorSpec& s) {
                    b.Field("preset", s.segmentation_noise_preset);
                    Bind(b, s.segmentation_noise);
                  });
  ThrowIfInvalid(spec.segmentation_noise.Validate(), file, root["segmentation_noise"],
                 "segmentation_noise.");

  if (root["pose_drift"]) {
    spec.pose_drift.emplace();
    resolved["pose_drift"] = ReadOptions(root["pose_drift"], file, "pose_drift.", &*spec.pose_drift,
                                         [](FieldBinder& b, PoseDriftOptions& o) { Bind(b, o); });
    ThrowIfInvalid(spec.pose_drift->Validate(), file, root["pose_drift"], "pose_drift.");
  }
  if (root["diver"]) {
    spec.diver.emplace();
    const YAML::Node d = root["diver"];
    const bool on_path = d.IsMap() && d["path_file"];
    if (on_path) {
      for (const char* key : {"start_m", "velocity_mps", "yaw_deg"}) {
        if (d[key]) {
          throw InputError(YamlWhere(file, d[key]) + ": diver." + key +
                           " cannot be combined with diver.path_file (the path sets the pose)");
        }
      }
      spec.diver->path_file = "set";  // binds path_file instead of start, velocity and yaw
    }
    resolved["diver"] = ReadOptions(d, file, "diver.", &*spec.diver, BindDiver);
    ThrowIfInvalid(ValidateDiver(*spec.diver), file, d, "diver.");
    if (on_path) {
      if (spec.diver->path_file.empty()) {
        throw InputError(YamlWhere(file, d["path_file"]) + ": diver.path_file is empty");
      }
      spec.diver->path_file = ResolveRelative(spec.diver->path_file.string(), file);
      std::vector<StampedPose> poses = ReadTumTrajectory(spec.diver->path_file);
      if (poses.size() < 2) {
        throw InputError(YamlWhere(file, d["path_file"]) + ": diver.path_file " +
                         spec.diver->path_file.string() + " has " +
                         std::to_string(poses.size()) + " poses, at least 2 needed");
      }
      // A recorded path is sampled at the control rate: bracketing samples are never a gap.
      PoseInterpolationOptions interpolation;
      interpolation.max_gap_s = std::numeric_limits<double>::infinity();
      spec.diver->path = PoseInterpolator(std::move(poses), interpolation);
    }
  }

  if (root["depth_scale"]) spec.depth_scale = Scalar<double>(root, "depth_scale", file);
  if (!(spec.depth_scale > 0.0 && std::isfinite(spec.depth_scale))) {
    throw InputError(YamlWhere(file, root["depth_scale"]) + ": depth_scale must be finite and > 0");
  }
  resolved["depth_scale"] = spec.depth_scale;
  spec.resolved = resolved;
  return spec;
}

GeneratorSpec LoadGeneratorSpec(const fs::path& file, const YAML::Node& overrides,
                                std::optional<std::uint64_t> seed) {
  if (!fs::is_regular_file(file)) throw InputError(file.string() + ": scene spec not found");
  YAML::Node root = LoadYamlFileStrict(file);
  if (overrides && !overrides.IsNull()) {
    if (!overrides.IsMap()) throw InputError("overrides must be a map of dotted keys to values");
    if (!root.IsMap()) throw InputError(file.string() + ": a scene spec must be a YAML map");
    for (const auto& kv : overrides) SetDotted(root, kv.first.as<std::string>(), kv.second);
  }
  return ParseGeneratorSpec(root, file, seed);
}

}  // namespace reefmap
