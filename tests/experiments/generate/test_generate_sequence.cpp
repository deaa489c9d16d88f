// GenerateSequence: read-back through the Foundation reader, exact depth, determinism, the
// observed surface (scene_visible.bin), the diver, and no output folder after a failure.

#include <cmath>
#include <random>
#include <set>

#include <gtest/gtest.h>

#include "reefmap/datasets/mesh_io/ply_mesh.h"
#include "reefmap/datasets/render/renderer.h"
#include "reefmap/datasets/scenes/scene_classes.h"
#include "reefmap/datasets/sequence_reader.h"
#include "reefmap/experiments/generate/generate_sequence.h"
#include "reefmap/experiments/generate/observed_surface.h"
#include "support/expect_error.h"
#include "support/temp_dir.h"

namespace reefmap {
namespace {

namespace fs = std::filesystem;
using testing::ExpectInputError;
using testing::TempDir;
using testing::WriteTextFile;

// A flat seabed seen from 3 m straight down, 64×48 pixels.
const char* kSeabedSpec = R"(scene: flat_seabed
scene_options: {size_x_m: 10.0, size_y_m: 10.0, cell_m: 0.5}
seed: 3
camera: {fx: 40, fy: 40, cx: 31.5, cy: 23.5, width: 64, height: 48}
trajectory: {type: lawnmower, frames: 5, x_min_m: -1, x_max_m: 1, y_min_m: 0, y_max_m: 0, altitude_z_m: 3}
)";

// The same with every noise model on.
const char* kNoisySpec = R"(scene: indoor_room
scene_options: {size_x_m: 4.0, size_y_m: 4.0, blue_objects: 2, other_objects: 2}
seed: 5
camera: {fx: 40, fy: 40, cx: 31.5, cy: 23.5, width: 64, height: 48}
trajectory: {type: orbit, frames: 4, radius_m: 1.2, height_above_m: 1.0}
depth_noise: {preset: kinect_v1}
segmentation_noise: {blobs_per_frame: 2, blob_min_radius_px: 2, blob_max_radius_px: 5}
pose_drift: {translation_sigma_m_per_sqrt_m: 0.05}
diver: {start_m: [0, 0, 0.6], velocity_mps: [0.3, 0, 0], height_m: 1.0}
)";

GeneratorSpec SpecFrom(const TempDir& dir, const std::string& text,
                       std::optional<std::uint64_t> seed = std::nullopt) {
  WriteTextFile(dir / "spec.yaml", text);
  return LoadGeneratorSpec(dir / "spec.yaml", YAML::Node(), seed);
}

std::vector<fs::path> FilesUnder(const fs::path& folder) {
  std::vector<fs::path> files;
  for (const auto& e : fs::recursive_directory_iterator(folder)) {
    if (e.is_regular_file()) files.push_back(fs::relative(e.path(), folder));
  }
  std::sort(files.begin(), files.end());
  return files;
}

TEST(GenerateSequence, ReadsBackWithTheRenderersDepthAndLabels) {
  TempDir dir;
  const GeneratorSpec spec = SpecFrom(dir, kSeabedSpec);
  const GenerateSummary summary = GenerateSequence(spec, dir / "seq");
  EXPECT_EQ(summary.frames, 5u);
  EXPECT_EQ(summary.scene, "flat_seabed");
  EXPECT_EQ(summary.triangles, 2u * 20 * 20);

  auto reader = OpenSequence(dir / "seq");
  const SequenceInfo& info = reader->info();
  EXPECT_EQ(info.num_frames, 5u);
  EXPECT_EQ(info.camera, spec.camera);
  ASSERT_EQ(info.classes.size(), 1u);
  EXPECT_EQ(info.classes[0].name, "sand");
  EXPECT_TRUE(info.has_labels);
  EXPECT_TRUE(info.has_gt_labels);
  EXPECT_EQ(info.scene_mesh, dir / "seq" / "scene.ply");
  EXPECT_EQ(info.provenance.at("seed"), "3");
  EXPECT_EQ(info.provenance.at("scene"), "flat_seabed");
  EXPECT_TRUE(fs::is_regular_file(dir / "seq" / kResolvedSpecFile));
  EXPECT_FALSE(fs::exists(dir / "seq" / "odometry.txt"));

  // Reference: the renderer on its own, depth quantised as the PNG stores it.
  const Scene scene = BuildScene(spec.scene, spec.seed);
  Renderer renderer(scene.mesh, spec.render);
  const Trajectory path = MakeTrajectory(spec.trajectory);
  for (std::size_t i = 0; i < path.size(); ++i) {
    const ReadResult r = reader->Next();
    ASSERT_EQ(r.kind, ReadResult::Kind::kFrame) << r.reason;
    const RenderedFrame ref = renderer.Render(spec.camera, path[i].T);
    EXPECT_NEAR(r.frame.stamp, path[i].stamp, 1e-6);
    EXPECT_LT((r.frame.T_W_C.translation() - path[i].T.translation()).norm(), 1e-6);
    std::size_t mismatches = 0;
    for (int v = 0; v < ref.depth_m.rows; ++v) {
      for (int u = 0; u < ref.depth_m.cols; ++u) {
        const double z = ref.depth_m.at<float>(v, u);
        const float expected = static_cast<float>(std::round(z * spec.depth_scale) / spec.depth_scale);
        if (r.frame.depth_m.at<float>(v, u) != expected) ++mismatches;
        if (r.frame.gt_labels.at<std::uint16_t>(v, u) != ref.labels.at<std::uint16_t>(v, u)) ++mismatches;
        // Without segmentation noise the input labels are the ground truth.
        if (r.frame.labels.at<std::uint16_t>(v, u) != ref.labels.at<std::uint16_t>(v, u)) ++mismatches;
      }
    }
    EXPECT_EQ(mismatches, 0u) << "frame " << i;
    EXPECT_NEAR(r.frame.depth_m.at<float>(24, 32), 3.0, 1e-3);
  }
}

TEST(GenerateSequence, ObservedSurfaceIsWhatTheCameraSaw) {
  TempDir dir;
  const GeneratorSpec spec = SpecFrom(dir, kSeabedSpec);
  const GenerateSummary summary = GenerateSequence(spec, dir / "seq");
  const GroundTruthSurface truth = LoadGroundTruthSurface(dir / "seq", dir / "seq" / kSceneMeshFile);
  EXPECT_EQ(truth.mesh().num_triangles(), summary.triangles);  // the whole scene, for accuracy
  EXPECT_LT(summary.observed_triangles, summary.triangles);
  EXPECT_NEAR(truth.observed_area_m2(), summary.visible_area_m2, 1e-6 * summary.visible_area_m2);

  // Reference: on an unoccluded plane without range limits a point is seen iff it projects
  // into some image; the seen area by Monte Carlo over the 10 m × 10 m seabed.
  const Trajectory path = MakeTrajectory(spec.trajectory);
  auto projects = [&](const Eigen::Vector3d& p_W) {
    for (const StampedPose& pose : path) {
      Eigen::Vector2d uv;
      if (spec.camera.Project(pose.T.inverse() * p_W, &uv) && spec.camera.InImage(uv)) return true;
    }
    return false;
  };
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> uniform(-5.0, 5.0);
  const int n = 200000;
  int seen = 0;
  for (int k = 0; k < n; ++k) seen += projects({uniform(rng), uniform(rng), 0.0});
  const double reference_m2 = 100.0 * seen / n;
  EXPECT_NEAR(truth.observed_area_m2(), reference_m2, 0.015 * reference_m2);
  EXPECT_LT(reference_m2, 50.0);  // well below the whole seabed
}

TEST(GenerateSequence, SameSeedGivesByteIdenticalFiles) {
  TempDir dir;
  const GeneratorSpec spec = SpecFrom(dir, kNoisySpec);
  GenerateSequence(spec, dir / "a");
  GenerateSequence(spec, dir / "b");
  GenerateSequence(SpecFrom(dir, kNoisySpec, 6), dir / "c");
  const std::vector<fs::path> files = FilesUnder(dir / "a");
  ASSERT_EQ(files, FilesUnder(dir / "b"));
  EXPECT_NE(std::find(files.begin(), files.end(), fs::path("odometry.txt")), files.end());
  std::size_t differ_other_seed = 0;
  for (const fs::path& f : files) {
    EXPECT_EQ(testing::ReadTextFile(dir / "a" / f), testing::ReadTextFile(dir / "b" / f)) << f;
    if (testing::ReadTextFile(dir / "a" / f) != testing::ReadTextFile(dir / "c" / f)) ++differ_other_seed;
  }
  // Another seed changes the scene, the noise and the drift.
  EXPECT_GT(differ_other_seed, files.size() / 2);
}

TEST(GenerateSequence, DiverIsRenderedButNotPartOfTheSceneMesh) {
  TempDir dir;
  GenerateSequence(SpecFrom(dir, kNoisySpec), dir / "seq");
  SequenceReadOptions odometry;
  odometry.pose_source = PoseSource::kOdometry;
  auto reader = OpenSequence(dir / "seq", odometry);
  ASSERT_TRUE(reader->info().classes.ContainsId(scene_classes::kDiver));
  std::size_t diver_pixels = 0;
  double drift_m = 0.0;
  for (ReadResult r = reader->Next(); r.kind != ReadResult::Kind::kEnd; r = reader->Next()) {
    ASSERT_EQ(r.kind, ReadResult::Kind::kFrame) << r.reason;
    ASSERT_TRUE(r.frame.T_W_C_gt.has_value());  // drifting odometry beside the exact pose
    drift_m = std::max(drift_m, (r.frame.T_W_C.translation() - r.frame.T_W_C_gt->translation()).norm());
    diver_pixels += static_cast<std::size_t>(cv::countNonZero(r.frame.gt_labels == scene_classes::kDiver));
  }
  EXPECT_GT(diver_pixels, 50u);
  EXPECT_GT(drift_m, 1e-3);
  const Scene mesh = ReadPlyMesh(dir / "seq" / "scene.ply");
  EXPECT_EQ(mesh.mesh.ClassArea(scene_classes::kDiver), 0.0);
}

TEST(GenerateSequence, FailureMidwayLeavesNoOutputFolder) {
  TempDir dir;
  // Frames 0 and 1 look down at the seabed; frame 2 is below it, looking up at its back.
  WriteTextFile(dir / "poses.txt",
                "0.0 0 0 3 1 0 0 0\n0.1 0.5 0 3 1 0 0 0\n0.2 0 0 -2 0 0 0 1\n0.3 0 0 3 1 0 0 0\n");
  const GeneratorSpec spec = SpecFrom(
      dir, "scene: flat_seabed\nscene_options: {size_x_m: 10, size_y_m: 10}\n"
           "camera: {fx: 40, fy: 40, cx: 31.5, cy: 23.5, width: 64, height: 48}\n"
           "trajectory: {type: tum_file, file: poses.txt}\n");
  ExpectInputError([&] { GenerateSequence(spec, dir / "seq"); }, {"frame 2", "inside"});
  EXPECT_FALSE(fs::exists(dir / "seq"));
  for (const auto& e : fs::directory_iterator(dir.path())) {
    EXPECT_TRUE(e.path().filename() == "poses.txt" || e.path().filename() == "spec.yaml")
        << "left behind: " << e.path();
  }
}

TEST(GenerateSequence, BadInputNamesTheProblem) {
  TempDir dir;
  GeneratorSpec spec = SpecFrom(dir, kSeabedSpec);
  GenerateSequence(spec, dir / "seq");
  ExpectInputError([&] { GenerateSequence(spec, dir / "seq"); }, {"exists"});
  GenerateOptions overwrite;
  overwrite.overwrite = true;
  EXPECT_EQ(GenerateSequence(spec, dir / "seq", overwrite).frames, 5u);

  spec.segmentation_noise.confusion_matrix = {{0.5, 0.5}, {0.5, 0.5}};
  ExpectInputError([&] { GenerateSequence(spec, dir / "other"); },
                   {"segmentation_noise.confusion_matrix is 2×2", "1 classes (sand)"});
  EXPECT_FALSE(fs::exists(dir / "other"));

  const GeneratorSpec mesh = SpecFrom(dir, "scene: mesh_file\nscene_options: {path: nowhere.ply}\n");
  ExpectInputError([&] { GenerateSequence(mesh, dir / "mesh"); }, {"nowhere.ply"});
  EXPECT_FALSE(fs::exists(dir / "mesh"));
}

}  // namespace
}  // namespace reefmap
