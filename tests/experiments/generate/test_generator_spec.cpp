// Scene spec parsing: fields, defaults, overrides, the resolved spec, and errors naming key and line.

#include <cmath>

#include <gtest/gtest.h>

#include "reefmap/experiments/experiment_config.h"
#include "reefmap/datasets/noise/noise_presets.h"
#include "reefmap/experiments/generate/generator_spec.h"
#include "support/expect_error.h"
#include "support/temp_dir.h"

namespace reefmap {
namespace {

namespace fs = std::filesystem;
using testing::ExpectInputError;
using testing::TempDir;
using testing::WriteTextFile;

const char* kSpec = R"(scene: coral_reef
scene_options: {size_x_m: 10.0, branching_colonies: 3}
seed: 7
camera: {fx: 50, fy: 50, cx: 31.5, cy: 23.5, width: 64, height: 48}
trajectory: {type: line, frames: 9, rate_hz: 5, start_m: [0, 0, 4], end_m: [4, 0, 4]}
render: {underwater: true}
depth_noise: {preset: kinect_v1, max_depth_m: 6.0}
segmentation_noise: {confusion_matrix: [0.9, 0.1, 0.2, 0.8], boundary_shift_class_ids: [2], boundary_shift_px: [-1]}
pose_drift: {yaw_sigma_rad_per_sqrt_m: 0.01}
depth_scale: 1000
)";

GeneratorSpec Load(const TempDir& dir, const std::string& text, const YAML::Node& overrides = {},
                   std::optional<std::uint64_t> seed = std::nullopt) {
  WriteTextFile(dir / "spec.yaml", text);
  return LoadGeneratorSpec(dir / "spec.yaml", overrides, seed);
}

TEST(GeneratorSpec, ReadsEveryBlockAndKeepsDefaults) {
  TempDir dir;
  const GeneratorSpec s = Load(dir, kSpec);
  const auto& reef = std::get<CoralReefOptions>(s.scene);
  EXPECT_EQ(reef.size_x_m, 10.0);
  EXPECT_EQ(reef.branching_colonies, 3);
  EXPECT_EQ(reef.size_y_m, CoralReefOptions{}.size_y_m);
  EXPECT_EQ(s.seed, 7u);
  EXPECT_EQ(s.camera, (PinholeCamera{50, 50, 31.5, 23.5, 64, 48}));
  EXPECT_EQ(s.trajectory.kind, TrajectoryKind::kLine);
  EXPECT_EQ(s.trajectory.frames, 9);
  EXPECT_EQ(s.trajectory.timing.frame_rate_hz, 5.0);
  EXPECT_EQ(s.trajectory.line.end_m, Eigen::Vector3d(4, 0, 4));
  EXPECT_TRUE(s.render.underwater);
  // The preset's values, then the block's override.
  EXPECT_EQ(s.depth_noise.model, DepthNoiseModel::kKinect);
  EXPECT_EQ(s.depth_noise.min_depth_m, 0.5);
  EXPECT_EQ(s.depth_noise.max_depth_m, 6.0);
  ASSERT_EQ(s.segmentation_noise.confusion_matrix.size(), 2u);
  EXPECT_EQ(s.segmentation_noise.confusion_matrix[1][0], 0.2);
  ASSERT_EQ(s.segmentation_noise.boundary_shifts.size(), 1u);
  EXPECT_EQ(s.segmentation_noise.boundary_shifts[0].class_id, 2);
  EXPECT_EQ(s.segmentation_noise.boundary_shifts[0].shift_px, -1);
  ASSERT_TRUE(s.pose_drift.has_value());
  EXPECT_EQ(s.pose_drift->yaw_sigma_rad_per_sqrt_m, 0.01);
  EXPECT_FALSE(s.diver.has_value());
  EXPECT_EQ(s.depth_scale, 1000.0);
  EXPECT_EQ(s.file, fs::absolute(dir / "spec.yaml"));
}

TEST(GeneratorSpec, MinimalSpecIsAPerfectSensor) {
  TempDir dir;
  const GeneratorSpec s = Load(dir, "scene: flat_seabed\n");
  EXPECT_EQ(s.seed, 1u);
  EXPECT_EQ(s.depth_noise.model, DepthNoiseModel::kNone);
  EXPECT_EQ(s.depth_noise.min_depth_m, 0.0);
  EXPECT_EQ(s.depth_noise.max_incidence_deg, 90.0);
  EXPECT_TRUE(s.segmentation_noise.confusion_matrix.empty());
  EXPECT_FALSE(s.pose_drift.has_value());
}

TEST(GeneratorSpec, OverridesAndSeedApplyOverTheFile) {
  TempDir dir;
  YAML::Node overrides;
  overrides["depth_noise.preset"] = "none";
  overrides["trajectory.frames"] = 3;
  overrides["scene_options.size_x_m"] = 12.5;
  const GeneratorSpec s = Load(dir, kSpec, overrides, 42);
  EXPECT_EQ(s.seed, 42u);
  EXPECT_EQ(s.trajectory.frames, 3);
  EXPECT_EQ(std::get<CoralReefOptions>(s.scene).size_x_m, 12.5);
  EXPECT_EQ(s.depth_noise.model, DepthNoiseModel::kNone);
  EXPECT_EQ(s.depth_noise.max_depth_m, 6.0);  // the block's own key still applies
}

TEST(GeneratorSpec, ResolvedSpecReproducesTheSpec) {
  TempDir dir;
  const GeneratorSpec s = Load(dir, kSpec);
  EXPECT_EQ(s.resolved["scene_options"]["cell_m"].as<double>(), CoralReefOptions{}.cell_m);
  EXPECT_EQ(s.resolved["depth_noise"]["axial_base_m"].as<double>(), 0.0012);
  const GeneratorSpec again = ParseGeneratorSpec(s.resolved, dir / "spec.yaml");
  EXPECT_EQ(CanonicalYaml(again.resolved), CanonicalYaml(s.resolved));
  EXPECT_EQ(again.depth_noise.max_depth_m, 6.0);
  EXPECT_EQ(again.seed, 7u);
}

TEST(GeneratorSpec, ErrorsNameTheKeyAndLine) {
  TempDir dir;
  ExpectInputError([&] { Load(dir, "scene: flat_seabed\nseed: 1\nframe_rate: 3\n"); },
                   {"spec.yaml:3", "unknown key 'frame_rate'", "trajectory"});
  ExpectInputError([&] { Load(dir, "scene: flat_seabed\nscene_options:\n  cell: 0.5\n"); },
                   {"spec.yaml:3", "unknown key 'scene_options.cell'", "cell_m"});
  ExpectInputError([&] { Load(dir, "seed: 1\nscene: atlantis\n"); },
                   {"spec.yaml:2", "unknown scene 'atlantis'", "coral_reef"});
  ExpectInputError([&] { Load(dir, "scene: flat_seabed\ntrajectory: {type: spiral}\n"); },
                   {"spec.yaml:2", "trajectory.type", "unknown trajectory type 'spiral'", "lawnmower"});
  ExpectInputError([&] { Load(dir, "scene: flat_seabed\ntrajectory: {type: orbit, altitude_z_m: 3}\n"); },
                   {"unknown key 'trajectory.altitude_z_m'", "radius_m"});
  ExpectInputError([&] { Load(dir, "scene: flat_seabed\ncamera: {width: 0}\n"); },
                   {"spec.yaml:2", "camera.", "width and height must be positive"});
  ExpectInputError([&] { Load(dir, "scene: flat_seabed\nscene_options: {cell_m: -1}\n"); },
                   {"scene_options.", "cell_m"});
  ExpectInputError([&] { Load(dir, "scene: flat_seabed\ndepth_noise: {preset: kinect_v9}\n"); },
                   {"spec.yaml:2", "depth_noise.preset", "kinect_v9"});
  ExpectInputError([&] { Load(dir, "scene: flat_seabed\nrender: {ambient: bright}\n"); },
                   {"spec.yaml:2", "render.ambient has the wrong type"});
  ExpectInputError(
      [&] { Load(dir, "scene: flat_seabed\nsegmentation_noise: {confusion_matrix: [1, 0, 0]}\n"); },
      {"segmentation_noise.confusion_matrix", "n²"});
  ExpectInputError([&] { Load(dir, "scene: flat_seabed\ntrajectory: {type: tum_file}\n"); },
                   {"trajectory.file is required"});
  ExpectInputError([&] { LoadGeneratorSpec(dir / "missing.yaml"); }, {"missing.yaml", "not found"});
}

TEST(GeneratorSpec, CameraNoiseAndSegmentationPresetsResolve) {
  TempDir dir;
  const GeneratorSpec plain = Load(dir, "scene: flat_seabed\n");
  EXPECT_TRUE(plain.camera_noise.enabled());  // a generated camera is a real camera by default
  EXPECT_GT(plain.camera_noise.full_well_electrons, 0.0);
  EXPECT_EQ(plain.segmentation_noise_preset, "none");
  EXPECT_EQ(plain.segmentation_noise.similar_confusion, 0.0);

  const GeneratorSpec exact = Load(dir, "scene: flat_seabed\ncamera_noise: none\n");
  EXPECT_FALSE(exact.camera_noise.enabled());
  const GeneratorSpec tuned = Load(dir, "scene: flat_seabed\ncamera_noise: {blur_sigma_px: 0.8, bayer: false}\n");
  EXPECT_EQ(tuned.camera_noise.blur_sigma_px, 0.8);
  EXPECT_FALSE(tuned.camera_noise.bayer);
  EXPECT_EQ(tuned.camera_noise.full_well_electrons, CameraNoiseOptions{}.full_well_electrons);

  const GeneratorSpec cnn = Load(dir, "scene: indoor_room\nsegmentation_noise: {preset: cnn_like, blobs_per_frame: 1}\n");
  const SegmentationNoiseOptions preset = *SegmentationNoisePreset("cnn_like");
  EXPECT_EQ(cnn.segmentation_noise.similar_confusion, preset.similar_confusion);
  EXPECT_EQ(cnn.segmentation_noise.similar_classes, preset.similar_classes);
  EXPECT_EQ(cnn.segmentation_noise.blobs_per_frame, 1);  // the block's key overrides the preset
  EXPECT_EQ(cnn.resolved["segmentation_noise"]["preset"].as<std::string>(), "cnn_like");
  const GeneratorSpec again = ParseGeneratorSpec(cnn.resolved, dir / "spec.yaml");
  EXPECT_EQ(CanonicalYaml(again.resolved), CanonicalYaml(cnn.resolved));

  // A preset file beside the spec, with the same fields.
  WriteTextFile(dir / "my_cnn.yaml", "similar_classes: [[floor, wall]]\nsimilar_confusion: 0.3\n");
  const GeneratorSpec file = Load(dir, "scene: indoor_room\nsegmentation_noise: {preset: my_cnn.yaml}\n");
  EXPECT_EQ(file.segmentation_noise.similar_confusion, 0.3);
  ASSERT_EQ(file.segmentation_noise.similar_classes.size(), 1u);
  EXPECT_EQ(file.segmentation_noise.similar_classes[0][1], "wall");

  const GeneratorSpec room = Load(dir, "scene: indoor_room\nscene_options: {distractor_objects: 3}\n"
                                       "render: {point_light_intensity: 0.5, specular_weight: 0.3, "
                                       "smooth_shading_crease_deg: 30}\n");
  EXPECT_EQ(std::get<IndoorRoomOptions>(room.scene).distractor_objects, 3);
  EXPECT_EQ(room.render.point_light_intensity, 0.5);
  EXPECT_EQ(room.render.specular_weight, 0.3);
  EXPECT_EQ(room.render.smooth_shading_crease_deg, 30.0);
}

TEST(GeneratorSpec, NewFieldsNameTheFieldWhenInvalid) {
  TempDir dir;
  const auto expect = [&](const std::string& block, std::initializer_list<std::string> fragments) {
    ExpectInputError([&] { Load(dir, "scene: indoor_room\n" + block + "\n"); }, fragments);
  };
  expect("render: {point_light_intensity: -1}", {"spec.yaml:2", "render.point_light_intensity"});
  expect("render: {point_light_W: [0, 0]}", {"render.point_light_W"});
  expect("render: {point_light_reference_m: 0}", {"spec.yaml:2", "render.point_light_reference_m"});
  expect("render: {specular_weight: -0.5}", {"spec.yaml:2", "render.specular_weight"});
  expect("render: {specular_exponent: 0.2}", {"spec.yaml:2", "render.specular_exponent"});
  expect("render: {smooth_shading_crease_deg: 200}", {"spec.yaml:2", "render.smooth_shading_crease_deg"});
  expect("camera_noise: {vignetting: 2}", {"spec.yaml:2", "camera_noise.vignetting"});
  expect("camera_noise: {blur_sigma_px: -1}", {"spec.yaml:2", "camera_noise.blur_sigma_px"});
  expect("camera_noise: {bayer: maybe}", {"spec.yaml:2", "camera_noise.bayer has the wrong type"});
  expect("camera_noise: {full_well_electrons: 3}", {"spec.yaml:2", "camera_noise.full_well_electrons"});
  expect("camera_noise: {read_noise_electrons: -1}", {"spec.yaml:2", "camera_noise.read_noise_electrons"});
  expect("camera_noise: {gain: 2}", {"unknown key 'camera_noise.gain'", "full_well_electrons"});
  expect("camera_noise: noisy", {"spec.yaml:2", "camera_noise must be none or a map"});
  expect("scene_options: {distractor_objects: -1}", {"scene_options.", "distractor_objects"});
  expect("segmentation_noise: {preset: cnn_deep}",
         {"spec.yaml:2", "segmentation_noise.preset", "cnn_deep", "cnn_like"});
  expect("segmentation_noise: {preset: cnn_like, similar_confusion: 1.5}",
         {"spec.yaml:2", "segmentation_noise.similar_confusion"});
  expect("segmentation_noise: {similar_classes: [[floor]]}", {"segmentation_noise.similar_classes group 0"});
  expect("segmentation_noise: {similar_classes: floor}", {"segmentation_noise.similar_classes has the wrong type"});
  expect("segmentation_noise: {confusion_scale_px: 0}", {"segmentation_noise.confusion_scale_px"});
  expect("segmentation_noise: {boundary_error_px: -1}", {"segmentation_noise.boundary_error_px"});
  expect("segmentation_noise: {boundary_scale_px: -3}", {"segmentation_noise.boundary_scale_px"});
  expect("segmentation_noise: {temporal_correlation: 1}", {"segmentation_noise.temporal_correlation"});
  expect("segmentation_noise: {blob_lifetime_frames: 0}", {"segmentation_noise.blob_lifetime_frames"});
  expect("segmentation_noise: {blob_speed_px: -2}", {"segmentation_noise.blob_speed_px"});
  WriteTextFile(dir / "bad_cnn.yaml", "similar_confusion: 0.2\nblob_colour: red\n");
  expect("segmentation_noise: {preset: bad_cnn.yaml}", {"bad_cnn.yaml:2", "unknown key", "blob_colour"});
}

TEST(Trajectory, FramesGiveExactlyThatManyPosesAlongTheSamePath) {
  for (TrajectoryKind kind : {TrajectoryKind::kLawnmower, TrajectoryKind::kOrbit,
                              TrajectoryKind::kLine, TrajectoryKind::kLoop}) {
    for (int frames : {2, 7, 40}) {
      TrajectorySpec t;
      t.kind = kind;
      t.frames = frames;
      const Trajectory path = MakeTrajectory(t);
      ASSERT_EQ(path.size(), static_cast<std::size_t>(frames)) << TrajectoryKindName(kind);
      EXPECT_NEAR(path[1].stamp - path[0].stamp, 1.0 / t.timing.frame_rate_hz, 1e-12);
      // The path is the same one its own speed gives: same first pose.
      TrajectorySpec own_speed;
      own_speed.kind = kind;
      const Trajectory own = MakeTrajectory(own_speed);
      EXPECT_LT((path[0].T.translation() - own[0].T.translation()).norm(), 1e-9);
    }
  }
  TrajectorySpec loop;
  loop.kind = TrajectoryKind::kLoop;
  loop.frames = 12;
  const Trajectory closed = MakeTrajectory(loop);
  EXPECT_LT((closed.back().T.translation() - closed.front().T.translation()).norm(), 1e-9);
}

TEST(Trajectory, TumFileIsCutToFramesAndBadLinesNameTheLine) {
  TempDir dir;
  WriteTextFile(dir / "poses.txt", "# t x y z qx qy qz qw\n0.0 0 0 3 1 0 0 0\n0.1 1 0 3 1 0 0 0\n"
                                   "0.2 2 0 3 1 0 0 0\n");
  TrajectorySpec t;
  t.kind = TrajectoryKind::kTumFile;
  t.tum_file = dir / "poses.txt";
  EXPECT_EQ(MakeTrajectory(t).size(), 3u);
  t.frames = 2;
  EXPECT_EQ(MakeTrajectory(t).size(), 2u);
  t.frames = 5;
  ExpectInputError([&] { MakeTrajectory(t); }, {"trajectory.frames is 5", "only 3 poses"});

  // Relative to the spec file.
  WriteTextFile(dir / "spec.yaml", "scene: flat_seabed\ntrajectory: {type: tum_file, file: poses.txt}\n");
  EXPECT_EQ(LoadGeneratorSpec(dir / "spec.yaml").trajectory.tum_file, dir / "poses.txt");

  WriteTextFile(dir / "bad.txt", "0.0 0 0 3 1 0 0 0\n0.1 1 0 three 1 0 0 0\n");
  t.tum_file = dir / "bad.txt";
  t.frames = 0;
  ExpectInputError([&] { MakeTrajectory(t); }, {"bad.txt", "2"});
}

TEST(DiverPlacement, MovesAtConstantVelocityWithItsHeading) {
  DiverPlacement d;
  d.start_m = {1, 2, 3};
  d.velocity_mps = {0.5, 0, 0};
  d.yaw_deg = 90.0;
  const SE3d T = d.PoseAt(2.0);
  EXPECT_LT((T.translation() - Eigen::Vector3d(2, 2, 3)).norm(), 1e-12);
  EXPECT_LT((T.linear() * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitY()).norm(), 1e-12);
}

// A recorded diver path (simulate's diver.tum): poses interpolated by the time since the first
// frame, the path relative to the spec file, and clear errors.
TEST(DiverPlacement, FollowsARecordedPath) {
  TempDir dir;
  // 0 → 2 s: from x = 0 to x = 2, turning from heading +x to +y (qz = sin 45°).
  WriteTextFile(dir / "diver.tum", "10.0 0 0 -3 0 0 0 1\n12.0 2 0 -3 0 0 0.7071068 0.7071068\n");
  const std::string base = "scene: flat_seabed\ntrajectory: {type: line, frames: 3}\n";
  const GeneratorSpec spec = Load(dir, base + "diver: {path_file: diver.tum, height_m: 1.6}\n");
  ASSERT_TRUE(spec.diver.has_value());
  EXPECT_EQ(spec.diver->path_file, dir / "diver.tum");
  EXPECT_DOUBLE_EQ(spec.diver->options.height_m, 1.6);
  const SE3d mid = spec.diver->PoseAt(1.0);
  EXPECT_LT((mid.translation() - Eigen::Vector3d(1, 0, -3)).norm(), 1e-9);
  const Eigen::Vector3d heading = mid.linear() * Eigen::Vector3d::UnitX();
  EXPECT_NEAR(std::atan2(heading.y(), heading.x()), M_PI / 4, 1e-6) << "slerp half way";
  ExpectInputError([&] { spec.diver->PoseAt(5.0); }, {"diver.tum", "covers 2.0", "outside"});

  ExpectInputError(
      [&] { Load(dir, base + "diver: {path_file: diver.tum, start_m: [0, 0, 1]}\n"); },
      {"spec.yaml:3", "diver.start_m cannot be combined with diver.path_file"});
  ExpectInputError([&] { Load(dir, base + "diver: {path_file: nowhere.tum}\n"); },
                   {"nowhere.tum"});
  ExpectInputError([&] { Load(dir, base + "diver: {path_file: \"\"}\n"); },
                   {"spec.yaml:3", "diver.path_file is empty"});
  WriteTextFile(dir / "one.tum", "0.0 0 0 -3 0 0 0 1\n");
  ExpectInputError([&] { Load(dir, base + "diver: {path_file: one.tum}\n"); },
                   {"spec.yaml:3", "1 poses, at least 2"});
}

}  // namespace
}  // namespace reefmap
