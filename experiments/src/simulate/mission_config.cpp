#include "reefmap/experiments/simulate/mission_config.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <vector>

#include "reefmap/core/status.h"
#include "reefmap/datasets/scenes/scene_classes.h"
#include "reefmap/core/resource_limits.h"
#include "reefmap/datasets/io/yaml_load.h"
#include "reefmap/experiments/generate/dataset_bindings.h"
#include "reefmap/experiments/generate/generator_spec.h"
#include "simulate/navigation_bindings.h"

namespace reefmap {
namespace {

namespace fs = std::filesystem;

const std::set<std::string> kDiverKeys = {"mission",       "seed",       "scene",
                                          "scene_options", "rig",        "sensors",
                                          "diver_mesh",    "tracker_preset", "options",
                                          "sequence"};
const std::set<std::string> kTerrainKeys = {"mission", "seed",    "scene",   "scene_options",
                                            "rig",     "sensors", "options", "sequence"};
// Generator-spec keys a sequence block may carry (scene, seed and trajectory come from the
// mission).
const std::set<std::string> kSequenceKeys = {"rate_hz",    "view",        "camera",
                                             "camera_preset", "render",   "depth_noise",
                                             "segmentation_noise", "pose_drift", "depth_scale"};


template <typename T>
T Scalar(const YAML::Node& node, const std::string& key, const fs::path& file) {
  try {
    return node.as<T>();
  } catch (const YAML::Exception&) {
    throw InputError(YamlWhere(file, node) + ": " + key + " has the wrong type");
  }
}


MissionKind ParseKind(const YAML::Node& node, const fs::path& file) {
  if (!node) throw InputError(file.string() + ": mission is required (diver_following or terrain_following)");
  MissionKind kind = MissionKind::kDiverFollowing;
  const Status parsed = ParseEnum(Scalar<std::string>(node, "mission", file), &kind);
  if (!parsed.ok()) throw InputError(YamlWhere(file, node) + ": " + parsed.message());
  return kind;
}

// The scene through the generator-spec parser, so scene names and options are checked (and
// reported) exactly as in scene specs.
void ReadScene(const YAML::Node& root, MissionConfig* c) {
  YAML::Node spec(YAML::NodeType::Map);
  if (root["scene"]) spec["scene"] = root["scene"];
  if (root["scene_options"]) spec["scene_options"] = root["scene_options"];
  const GeneratorSpec g = ParseGeneratorSpec(spec, c->file, c->seed);
  c->scene = g.scene;
  c->scene_name = g.resolved["scene"].as<std::string>();
  c->scene_options = g.resolved["scene_options"];
}

MissionSequenceSpec ReadSequence(const YAML::Node& block, const MissionConfig& c) {
  if (!block.IsMap()) throw InputError(YamlWhere(c.file, block) + ": sequence must be a map");
  CheckYamlKeys(block, kSequenceKeys, c.file, "sequence.");
  MissionSequenceSpec s;
  s.generator = YAML::Node(YAML::NodeType::Map);
  for (const auto& kv : block) {
    const std::string key = kv.first.as<std::string>();
    if (key == "rate_hz") {
      s.rate_hz = Scalar<double>(kv.second, "sequence.rate_hz", c.file);
    } else if (key == "view") {
      const Status parsed =
          ParseEnum(Scalar<std::string>(kv.second, "sequence.view", c.file), &s.view);
      if (!parsed.ok()) {
        throw InputError(YamlWhere(c.file, kv.second) + ": sequence.view: " + parsed.message());
      }
      if (s.view == SequenceView::kForward && c.kind != MissionKind::kDiverFollowing) {
        throw InputError(YamlWhere(c.file, kv.second) +
                         ": sequence.view: forward needs a diver_following mission (terrain "
                         "following flies the downward camera only)");
      }
    } else {
      s.generator[key] = kv.second;
    }
  }
  if (!(std::isfinite(s.rate_hz) && s.rate_hz > 0.0)) {
    throw InputError(YamlWhere(c.file, block["rate_hz"]) + ": sequence.rate_hz must be > 0");
  }
  // Check every generator key now (with a placeholder path), not after the flight.
  YAML::Node probe = YAML::Clone(s.generator);
  probe["scene"] = c.scene_name;
  probe["scene_options"] = c.scene_options;
  probe["trajectory"]["type"] = "orbit";
  probe["trajectory"]["frames"] = 2;
  ParseGeneratorSpec(probe, c.file, c.seed);
  return s;
}

}  // namespace

MissionConfig LoadMissionConfig(const fs::path& file, std::optional<std::uint64_t> seed) {
  if (!fs::is_regular_file(file)) throw InputError(file.string() + ": mission file not found");
  YAML::Node root = LoadYamlFileStrict(file);
  if (!root.IsMap()) throw InputError(file.string() + ": a mission file must be a YAML map");

  MissionConfig c;
  c.file = fs::absolute(file).lexically_normal();
  c.name = c.file.stem().string();
  c.kind = ParseKind(root["mission"], c.file);
  const bool diver = c.kind == MissionKind::kDiverFollowing;
  CheckYamlKeys(root, diver ? kDiverKeys : kTerrainKeys, c.file, "");
  c.seed = root["seed"] ? Scalar<std::uint64_t>(root["seed"], "seed", c.file) : 1;
  if (seed) c.seed = *seed;
  YAML::Node& r = c.resolved;
  r["mission"] = EnumName(c.kind);
  r["seed"] = c.seed;
  ReadScene(root, &c);
  r["scene"] = c.scene_name;
  r["scene_options"] = c.scene_options;

  // The multirotor's camera looks ahead of the flight; the AUV's straight down.
  RigSpec rig;
  if (!diver) rig.downward_tilt_forward_deg = 30.0;
  r["rig"] = ReadOptions(root["rig"], c.file, "rig.", &rig,
                         [](FieldBinder& b, RigSpec& o) { Bind(b, o); });
  c.sensors.rig = rig.ToRig();
  if (!diver) c.sensors.max_range_m = 30.0;
  r["sensors"] = ReadOptions(root["sensors"], c.file, "sensors.", &c.sensors,
                             [](FieldBinder& b, RenderedSensorsOptions& o) {
                               b.Field("downward_stride_px", o.downward_stride_px);
                               b.Field("max_range_m", o.max_range_m);
                               b.Nested("depth_noise", [&](FieldBinder& n) { Bind(n, o.depth_noise); });
                               b.Field("add_depth_noise", o.add_depth_noise);
                               b.Nested("render", [&](FieldBinder& n) { Bind(n, o.render); });
                             });
  ThrowIfInvalid(c.sensors.Validate(), c.file, root["sensors"], "sensors.");

  if (diver) {
    r["diver_mesh"] = ReadOptions(root["diver_mesh"], c.file, "diver_mesh.", &c.diver_mesh,
                                  [](FieldBinder& b, DiverOptions& o) { Bind(b, o); });
    ThrowIfInvalid(c.diver_mesh.Validate(), c.file, root["diver_mesh"], "diver_mesh.");
    TrackerPreset preset = TrackerPreset::kTuned;
    if (root["tracker_preset"]) {
      const std::string name = Scalar<std::string>(root["tracker_preset"], "tracker_preset", c.file);
      ThrowIfInvalid(ParseEnum(name, &preset), c.file, root["tracker_preset"], "tracker_preset: ");
    }
    r["tracker_preset"] = EnumName(preset);
    DiverMissionOptions& o = c.diver_mission;
    o.tracker = DiverTrackerOptions::ForPreset(preset);
    // Scene coordinates: the seabed near z = 0, so start 3 m above it (the thesis starts 3 m
    // above its flat terrain).
    o.robot_start_W = Eigen::Vector3d(-3.0, 0.0, 3.0);
    r["options"] = ReadOptions(root["options"], c.file, "options.", &o,
                               [](FieldBinder& b, DiverMissionOptions& m) { Bind(b, m); });
    o.detector.diver_class_id = scene_classes::kDiver;  // what the renderer labels the diver
    ThrowIfInvalid(o.Validate(), c.file, root["options"], "options.");
  } else {
    TerrainFollowingMissionOptions& o = c.terrain_mission;
    r["options"] = ReadOptions(root["options"], c.file, "options.", &o,
                               [](FieldBinder& b, TerrainFollowingMissionOptions& m) { Bind(b, m); });
    ThrowIfInvalid(o.Validate(), c.file, root["options"], "options.");
  }

  {
    // Every control step is simulated, sampled and (with a sequence) may be rendered.
    const double duration_s = diver ? c.diver_mission.duration_s : c.terrain_mission.duration_s;
    const double steps = duration_s * ControlRateHz(c);
    const std::size_t limit = CurrentResourceLimits().max_generated_frames;
    if (!(steps <= static_cast<double>(limit))) {
      throw InputError(YamlWhere(c.file, root["options"]) + ": options.duration_s " +
                       std::to_string(duration_s) + " is " + std::to_string(steps) +
                       " control steps, above the limit max_generated_frames = " +
                       std::to_string(limit) + " (raise it with --limit max_generated_frames=N)");
    }
  }
  if (root["sequence"]) {
    c.sequence = ReadSequence(root["sequence"], c);
    // Frames are every k-th control step: the rate must divide the control rate.
    const double control_hz = ControlRateHz(c);
    const double k = control_hz / c.sequence->rate_hz;
    if (k < 1.0 - 1e-9 || std::abs(k - std::round(k)) > 1e-6) {
      throw InputError(YamlWhere(c.file, root["sequence"]["rate_hz"]) + ": sequence.rate_hz " +
                       std::to_string(c.sequence->rate_hz) + " must be the control rate (" +
                       std::to_string(control_hz) + " Hz) divided by a whole number");
    }
    YAML::Node seq = YAML::Clone(c.sequence->generator);
    seq["rate_hz"] = c.sequence->rate_hz;
    seq["view"] = EnumName(c.sequence->view);
    r["sequence"] = seq;
  }
  return c;
}

double ControlRateHz(const MissionConfig& config) {
  return 1.0 / (config.kind == MissionKind::kDiverFollowing ? config.diver_mission.dt_s
                                                            : config.terrain_mission.control_period_s);
}

}  // namespace reefmap
