// The observed surface a generated sequence carries (scene_visible.bin) as the scorer sees it:
// the completeness denominator of a half-seen wall, an oracle map of the ground-truth depth on
// the quickstart scenes, and the message for folders without it.

#include <cmath>

#include <gtest/gtest.h>

#include "reefmap/datasets/noise/depth_noise.h"
#include "reefmap/datasets/render/renderer.h"
#include "reefmap/datasets/sequence_reader.h"
#include "reefmap/eval/geometry/geometry_metrics.h"
#include "reefmap/experiments/generate/generate_sequence.h"
#include "reefmap/experiments/generate/observed_surface.h"
#include "support/expect_error.h"
#include "support/temp_dir.h"

namespace reefmap {
namespace {

namespace fs = std::filesystem;
using testing::TempDir;
using testing::WriteTextFile;

GeometryResult Score(const MapCloud& map, const GroundTruthSurface& truth,
                     double density_per_m2 = SurfaceSamplingOptions{}.density_per_m2) {
  GeometryOptions options;
  options.sampling.density_per_m2 = density_per_m2;
  std::mt19937_64 rng(1);
  return EvaluateGeometry(map, truth, options, rng);
}

// A 4 m × 2 m floor of two triangles (an imported OBJ) seen straight down from 2 m by one
// frame whose image spans x ∈ [0, 4]: half of it is seen.
TEST(ObservedSurface, WallOfTwoTrianglesSeenHalfIsHalfTheDenominator) {
  TempDir dir;
  WriteTextFile(dir / "wall.obj",
                "v -2 -1 0\nv 2 -1 0\nv 2 1 0\nv -2 1 0\nf 1 2 3\nf 1 3 4\n");
  // Camera above (2, 0, 2) looking down (180° about x): TUM qx qy qz qw = 1 0 0 0.
  WriteTextFile(dir / "pose.tum", "0.0 2 0 2 1 0 0 0\n");
  WriteTextFile(dir / "spec.yaml", "scene: mesh_file\n"
                                   "scene_options: {path: wall.obj, class_name: wall}\n"
                                   "camera: {fx: 32, fy: 32, cx: 31.5, cy: 23.5, width: 64, height: 48}\n"
                                   "trajectory: {type: tum_file, file: pose.tum}\n");
  const GenerateSummary summary = GenerateSequence(LoadGeneratorSpec(dir / "spec.yaml"), dir / "seq");
  EXPECT_EQ(summary.triangles, 2u);
  EXPECT_EQ(summary.observed_triangles, 2u);
  EXPECT_NEAR(summary.visible_area_m2, 4.0, 0.08);
  auto reader = OpenSequence(dir / "seq");
  EXPECT_EQ(reader->info().provenance.at("visible_surface"), kVisibleSurfaceFile);
  const GroundTruthSurface truth = LoadGroundTruthSurface(dir / "seq", reader->info().scene_mesh);
  EXPECT_EQ(truth.mesh().num_triangles(), 2u);  // accuracy against the whole wall

  // A map of the seen half only is complete; one of the whole wall no more so, and accurate.
  MapCloud half, whole;
  for (int i = 0; i <= 400; ++i) {
    for (int j = 0; j <= 200; ++j) {
      MapElement e;
      e.p_W = Eigen::Vector3f(-2.0f + 0.01f * i, -1.0f + 0.01f * j, 0.0f);
      e.n_W = Eigen::Vector3f::UnitZ();
      e.radius_m = 0.0071f;
      whole.elements.push_back(e);
      if (e.p_W.x() >= 0.0f) half.elements.push_back(e);
    }
  }
  const GeometryResult r = Score(half, truth);
  EXPECT_NEAR(r.observed_area_m2, 4.0, 0.02 * 4.0);
  EXPECT_GT(r.thresholds[0].completeness, 0.99);
  const GeometryResult w = Score(whole, truth);
  EXPECT_GT(w.thresholds[0].completeness, 0.99);
  EXPECT_EQ(w.thresholds[0].precision, 1.0);  // the unseen half is still the wall
  // Elements only on the unseen half cover nothing that was seen.
  MapCloud unseen;
  for (const MapElement& e : whole.elements) {
    if (e.p_W.x() < -0.05f) unseen.elements.push_back(e);
  }
  EXPECT_LT(Score(unseen, truth).thresholds[2].completeness, 0.01);
}

// The oracle: every frame's noise-free depth within the sensor's range and incidence limit,
// back-projected, each pixel a disc over its footprint on the surface. It must cover the
// observed surface (nothing counted as seen that no pixel saw) and lie on the mesh.
void ExpectOracleScoresFull(const std::string& spec_name, double max_depth_m = 0.0) {
  TempDir dir;
  YAML::Node overrides;
  overrides["trajectory.frames"] = 6;
  if (max_depth_m > 0.0) overrides["depth_noise.max_depth_m"] = max_depth_m;
  const GeneratorSpec spec = LoadGeneratorSpec(
      fs::path(REEFMAP_SOURCE_DIR) / "experiments/configs/scenes" / spec_name, overrides);
  GenerateSequence(spec, dir / "seq");
  const GroundTruthSurface truth = LoadGroundTruthSurface(dir / "seq", dir / "seq" / kSceneMeshFile);

  const Scene scene = BuildScene(spec.scene, spec.seed);
  Renderer renderer(scene.mesh, spec.render);
  DepthNoiseOptions sensor = spec.depth_noise;  // the sequence's range and incidence, no noise
  sensor.model = DepthNoiseModel::kNone;
  std::mt19937_64 unused(0);
  MapCloud oracle;
  const Trajectory path = MakeTrajectory(spec.trajectory);
  ASSERT_EQ(path.size(), 6u);
  const PinholeCamera& cam = spec.camera;
  for (const StampedPose& pose : path) {
    const RenderedFrame f = renderer.Render(cam, pose.T);
    const cv::Mat depth = ApplyDepthNoise(f.depth_m, f.normals_C, cam, sensor, unused);
    for (int v = 0; v < depth.rows; ++v) {
      for (int u = 0; u < depth.cols; ++u) {
        const float z = depth.at<float>(v, u);
        if (!(z > 0.0f)) continue;
        const cv::Vec3f n = f.normals_C.at<cv::Vec3f>(v, u);
        const Eigen::Vector3d n_C(n[0], n[1], n[2]);
        const Eigen::Vector3d p_C = cam.BackProject(u, v, z);
        const double cos_view = std::abs(n_C.dot(p_C.normalized()));
        MapElement e;
        e.p_W = (pose.T * p_C).cast<float>();
        e.n_W = (pose.T.rotation() * n_C).cast<float>();
        // Half the diagonal of the pixel's footprint, stretched along the slope.
        const double side = z / std::abs(cam.fx);
        e.radius_m = static_cast<float>(0.5 * side * std::sqrt(1.0 + 1.0 / (cos_view * cos_view)));
        oracle.elements.push_back(e);
      }
    }
  }
  // 2·10⁴ samples per m² (7 mm apart) resolve 1 cm coverage and keep the test short.
  const GeometryResult r = Score(oracle, truth, 2e4);
  SCOPED_TRACE(spec_name + ": observed " + std::to_string(r.observed_area_m2) + " m²");
  EXPECT_GT(r.observed_area_m2, 1.0);
  EXPECT_GE(r.thresholds[0].completeness, 0.99);        // τ = 1 cm
  EXPECT_GE(r.thresholds[0].precision_centres, 0.999);  // pixels lie on the mesh
  EXPECT_GE(r.thresholds[0].precision_extent, 0.999);
}

TEST(ObservedSurface, OracleMapIsCompleteAndPreciseOnTheRoom) { ExpectOracleScoresFull("room_small.yaml"); }
TEST(ObservedSurface, OracleMapIsCompleteAndPreciseOnTheReef) { ExpectOracleScoresFull("reef_small.yaml"); }
// Both specs see every surface within their 6 m range, so there the depth range never decides;
// at 2.5 m the room's far walls and floor lie beyond it, and counting them as seen (no range
// check in the visibility) must cost the oracle its completeness.
TEST(ObservedSurface, OracleMapIsCompleteAndPreciseOnTheRoomWithAShortRange) {
  ExpectOracleScoresFull("room_small.yaml", 2.5);
}

TEST(ObservedSurface, FolderWithoutTheFileNamesItAndSaysWhy) {
  TempDir dir;
  WriteTextFile(dir / "old" / "scene_observed.ply", "ply\n");
  testing::ExpectInputError(
      [&] { LoadGroundTruthSurface(dir / "old", dir / "old" / kSceneMeshFile); },
      {(dir / "old").string(), "scene_visible.bin", "older reefmap", "regenerate"});
}

}  // namespace
}  // namespace reefmap
