// Maps and trajectories of other systems scored against a sequence (map_input.h, score_map.h):
// the round trip of every built-in mapper (its own map.ply and trajectory.tum re-scored give
// its run's metrics exactly), labels under another class list, meshes, OctoMaps, the frame and
// scale checks and the errors that name the file.

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <set>

#include <gtest/gtest.h>

#include "reefmap/datasets/map_io/map_file.h"
#include "reefmap/datasets/map_io/ply_io.h"
#include "reefmap/datasets/mesh_io/ply_mesh.h"
#include "reefmap/eval/geometry/mesh_cloud.h"
#include "reefmap/eval/report/metrics_report.h"
#include "reefmap/experiments/generate/observed_surface.h"
#include "reefmap/experiments/map_input.h"
#include "reefmap/experiments/mapper_registry.h"
#include "reefmap/experiments/runner.h"
#include "reefmap/experiments/score_map.h"
#include "support/expect_error.h"
#include "support/temp_dir.h"

namespace reefmap {
namespace {

namespace fs = std::filesystem;
using testing::ExpectContains;
using testing::ExpectInputError;
using testing::TempDir;
using testing::WriteTextFile;

// The evaluation block of the tests: a lower sample density than the default (speed); the round
// trip must carry it through.
constexpr const char* kEvaluation =
    "evaluation: {geometry: {sampling: {density_per_m2: 8000}}, class_area: {sampling: "
    "{density_per_m2: 8000}}}\n";

std::map<std::string, double> Flatten(const std::string& json, const std::string& source,
                                      const std::vector<std::string>& drop) {
  std::map<std::string, double> out;
  for (const auto& [pointer, value] : FlattenMetricsJson(json, source)) {
    bool keep = true;
    for (const std::string& d : drop) keep = keep && pointer.rfind(d, 0) != 0;
    if (keep) out[pointer] = value;
  }
  return out;
}

// Every mapper of the registry over a tiny generated room, scored with every map metric and
// the keyframe trajectory; shared by the tests (generated once).
class EvaluateFiles : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir;
    WriteTextFile(*dir_ / "room.yaml", R"(
scene: indoor_room
scene_options: {blue_objects: 2, other_objects: 2}
seed: 1
camera: {fx: 66, fy: 66, cx: 39.5, cy: 29.5, width: 80, height: 60}
trajectory: {type: orbit, frames: 8, rate_hz: 10, centre_m: [0, 0, 0.3], radius_m: 1.5, height_above_m: 1.0, revolutions: 0.3}
)");
    std::string methods;
    for (const std::string& m : MapperNames()) {
      methods += "  - {name: " + m + ", mapper: " + m + "}\n";
    }
    WriteTextFile(*dir_ / "exp.yaml", "experiment: rt\ndatasets:\n  - {name: room, generate: room.yaml}\n"
                                      "methods:\n" + methods +
                                      "seeds: [3]\nmetrics: [geometry, semantics, class_area, trajectory, runtime]\n" +
                                      kEvaluation);
    RunnerOptions options;
    options.runs_root = *dir_ / "runs";
    options.show_progress = false;
    const RunnerSummary summary =
        RunExperiment(LoadExperimentConfig(*dir_ / "exp.yaml", MapperNames()), options);
    ASSERT_TRUE(summary.failures.empty()) << summary.failures.front();
    const YAML::Node resolved =
        YAML::LoadFile((RunFolder("surfel") / "config.resolved.yaml").string());
    sequence_ = new fs::path(resolved["dataset"]["sequence_folder"].as<std::string>());
  }
  static void TearDownTestSuite() {
    delete sequence_;
    delete dir_;
  }

  static fs::path RunFolder(const std::string& method) { return *dir_ / "runs" / "rt" / "room" / method / "3"; }
  static SequenceInfo Info() { return OpenSequence(*sequence_)->info(); }
  static EvaluationOptions Scoring() {
    return ReadEvaluationOptions(YAML::Load(std::string(kEvaluation))["evaluation"], "test");
  }
  static ScoringRequest Request() {
    ScoringRequest r;
    r.metrics = {"geometry", "semantics", "class_area", "trajectory"};
    r.evaluation = YAML::Load(std::string(kEvaluation))["evaluation"];
    r.seed = 3;
    return r;
  }
  // The triangles of the scene the cameras saw (some part of each), with their classes: the
  // surface a perfect map covers.
  static Scene ObservedScene() {
    const Scene scene = ReadPlyMesh(Info().scene_mesh);
    const GroundTruthSurface truth = LoadGroundTruthSurface(*sequence_, Info().scene_mesh);
    Scene observed;
    observed.classes = scene.classes;
    observed.mesh.vertices = scene.mesh.vertices;
    for (std::size_t t = 0; t < scene.mesh.num_triangles(); ++t) {
      if (!truth.IsObserved(t)) continue;
      observed.mesh.AddTriangle(scene.mesh.triangles[t], scene.mesh.class_ids[t],
                                scene.mesh.instance_ids[t], scene.mesh.colors[t]);
    }
    return observed;
  }
  // The observed surface as a perfect labelled map: samples of the scene labelled by their
  // triangle, those on a part the cameras saw.
  static MapCloud PerfectMap() {
    const Scene scene = ReadPlyMesh(Info().scene_mesh);
    const GroundTruthSurface truth = LoadGroundTruthSurface(*sequence_, Info().scene_mesh);
    MapMesh mesh;
    mesh.vertices_W = scene.mesh.vertices;
    mesh.triangles = scene.mesh.triangles;
    SurfaceSamplingOptions sampling;
    sampling.density_per_m2 = 2000;
    const MeshSurfaceCloud samples = SampleMeshSurface(mesh, scene.mesh.class_ids, sampling, 5);
    MapCloud map;
    for (std::size_t i = 0; i < samples.cloud.elements.size(); ++i) {
      const MapElement& e = samples.cloud.elements[i];
      if (truth.IsObservedAt(samples.triangle[i], e.p_W.cast<double>())) map.elements.push_back(e);
    }
    return map;
  }

  static TempDir* dir_;
  static fs::path* sequence_;
};
TempDir* EvaluateFiles::dir_ = nullptr;
fs::path* EvaluateFiles::sequence_ = nullptr;

TEST_F(EvaluateFiles, EveryMappersOwnOutputRescoresToItsRunsMetrics) {
  for (const std::string& mapper : MapperNames()) {
    SCOPED_TRACE(mapper);
    const fs::path run = RunFolder(mapper);
    // The scoring of the run, as its resolved config records it.
    const YAML::Node resolved = YAML::LoadFile((run / "config.resolved.yaml").string());
    ScoringRequest request;
    for (const auto& g : resolved["metrics"]) request.metrics.push_back(g.as<std::string>());
    request.evaluation = resolved["evaluation"];
    request.seed = resolved["seed"].as<std::uint64_t>();
    MapFiles files;
    files.map = run / "map.ply";
    if (fs::exists(run / "trajectory.tum")) files.trajectory = run / "trajectory.tum";
    const SequenceInfo info = Info();
    const FileScoring scored = ScoreMapFiles(files, *sequence_, info, request);

    const auto expected = Flatten(testing::ReadTextFile(run / "metrics.json"), "run",
                                  {"/runtime", "/frame_segmentation", "/fusion", "/ate_input"});
    const auto actual = Flatten(MetricsToJson(scored.report), "evaluate", {"/input"});
    ASSERT_GT(expected.size(), 50u);
    EXPECT_EQ(expected.count("/geometry/thresholds/0.02/fscore"), 1u);
    EXPECT_EQ(expected.count("/map_semantics/area_weighted/mean_iou"), 1u);
    // Mappers with keyframes write them, and their run has a keyframe ATE.
    EXPECT_EQ(expected.count("/ate/translation_error_m/rmse"), fs::exists(run / "trajectory.tum") ? 1u : 0u);
    if (mapper == "surfel") {
      EXPECT_TRUE(fs::exists(run / "trajectory.tum"));
    }
    ASSERT_EQ(actual.size(), expected.size());
    for (const auto& [pointer, value] : expected) {
      ASSERT_EQ(actual.count(pointer), 1u) << pointer;
      const double got = actual.at(pointer);
      if (std::isnan(value)) {
        EXPECT_TRUE(std::isnan(got)) << pointer;
      } else {
        EXPECT_EQ(got, value) << pointer;  // identical, not close
      }
    }
    EXPECT_EQ(scored.report.input->num_elements, ReadCloudPly(run / "map.ply").elements.size());
    EXPECT_TRUE(scored.report.input->warnings.empty()) << scored.report.input->warnings.front();
  }
}

TEST_F(EvaluateFiles, OctoMapFilesGiveTheRunsCellsAsLeaves) {
  const fs::path run = RunFolder("octomap");
  const MapCloud voxels = ReadCloudPly(run / "map.ply");
  const MapInput tree = LoadMapInput(run / "map.ot", Info(), Scoring(), {});
  EXPECT_EQ(tree.report.map_kind, "octree");
  // Every voxel of the run lies in one leaf, and the leaves hold exactly the run's voxels.
  const double res = 2.0 * voxels.elements.at(0).radius_m;
  double leaf_voxels = 0.0;
  for (const MapElement& leaf : tree.cloud.elements) leaf_voxels += std::pow(2.0 * leaf.radius_m / res, 3);
  EXPECT_NEAR(leaf_voxels, static_cast<double>(voxels.elements.size()), 1e-6);
  std::size_t inside = 0;
  for (const MapElement& v : voxels.elements) {
    for (const MapElement& leaf : tree.cloud.elements) {
      if (((v.p_W - leaf.p_W).cwiseAbs().array() < leaf.radius_m).all()) {
        ++inside;
        break;
      }
    }
  }
  EXPECT_EQ(inside, voxels.elements.size());
  // An .ot holds no labels: scored for geometry only, and the warning says so (not mIoU 0).
  MapFiles files;
  files.map = run / "map.ot";
  const FileScoring scored = ScoreMapFiles(files, *sequence_, Info(), Request());
  EXPECT_TRUE(scored.report.geometry.has_value());
  EXPECT_FALSE(scored.report.map_semantics.has_value());
  EXPECT_FALSE(scored.report.class_area.has_value());
  ASSERT_EQ(scored.report.input->warnings.size(), 1u);
  ExpectContains(scored.report.input->warnings[0], "not scored: semantics and class_area");
}

// Labels of another system: their ids through a class map give the same semantic scores as the
// sequence's own ids; ignore, unmapped ids and their errors.
TEST_F(EvaluateFiles, PcdWithLabelsUnderAnotherClassList) {
  const SequenceInfo info = Info();
  MapCloud map = PerfectMap();
  ASSERT_GT(map.elements.size(), 1000u);
  // Their id of class index c is 100 + 3c; 99 is "ignore" in their class map.
  std::string class_map;
  for (std::size_t c = 0; c < info.classes.size(); ++c) {
    class_map += std::to_string(100 + 3 * c) + ": " + info.classes[c].name + "\n";
  }
  class_map += "99: ignore\n";
  WriteTextFile(*dir_ / "their_classes.yaml", class_map);
  for (std::size_t i = 0; i < map.elements.size(); i += 10) map.elements[i].label = kUnknownClassId;

  const auto write_pcd = [&](const fs::path& path, std::optional<double> extra_label) {
    std::string text = "VERSION 0.7\nFIELDS x y z normal_x normal_y normal_z radius area label\n"
                       "SIZE 4 4 4 4 4 4 4 4 4\nTYPE F F F F F F F F U\nCOUNT 1 1 1 1 1 1 1 1 1\n";
    const std::size_t n = map.elements.size() + (extra_label ? 1 : 0);
    text += "WIDTH " + std::to_string(n) + "\nHEIGHT 1\nPOINTS " + std::to_string(n) + "\nDATA ascii\n";
    char line[256];
    for (const MapElement& e : map.elements) {
      const int their = e.label == kUnknownClassId ? 99 : 100 + 3 * static_cast<int>(*info.classes.IndexOfId(e.label));
      std::snprintf(line, sizeof(line), "%.9g %.9g %.9g %.9g %.9g %.9g %.9g %.9g %d\n", e.p_W.x(),
                    e.p_W.y(), e.p_W.z(), e.n_W.x(), e.n_W.y(), e.n_W.z(), e.radius_m, e.area_m2, their);
      text += line;
    }
    if (extra_label) {
      const MapElement& e = map.elements[0];
      std::snprintf(line, sizeof(line), "%.9g %.9g %.9g 0 0 1 0.001 1e-6 %.0f\n", e.p_W.x(), e.p_W.y(),
                    e.p_W.z(), *extra_label);
      text += line;
    }
    WriteTextFile(path, text);
  };
  write_pcd(*dir_ / "theirs.pcd", std::nullopt);
  WriteCloudPly(*dir_ / "ours.ply", map);

  MapFiles theirs;
  theirs.map = *dir_ / "theirs.pcd";
  theirs.options.class_map = *dir_ / "their_classes.yaml";
  MapFiles ours;
  ours.map = *dir_ / "ours.ply";
  const FileScoring a = ScoreMapFiles(theirs, *sequence_, info, Request());
  const FileScoring b = ScoreMapFiles(ours, *sequence_, info, Request());
  ASSERT_TRUE(a.report.map_semantics && b.report.map_semantics);
  EXPECT_EQ(Flatten(MetricsToJson(a.report), "a", {"/input"}),
            Flatten(MetricsToJson(b.report), "b", {"/input"}));
  // A perfect labelling of what was labelled: the matched, labelled elements right (precision
  // of each predicted class; short of 1 only where an object's face rests on the floor, two
  // coincident surfaces of different classes), and the ignored tenth is "no prediction",
  // against recall only.
  const ClassificationScores& per_element = a.report.map_semantics->per_element;
  for (const ClassScores& c : per_element.per_class) {
    if (c.predicted > 0) {
      EXPECT_GT(c.precision, 0.97);
    }
  }
  double no_prediction = 0.0;
  for (std::size_t c = 0; c < per_element.confusion.num_classes(); ++c) {
    no_prediction += per_element.confusion.At(c, per_element.confusion.no_prediction());
  }
  EXPECT_NEAR(no_prediction / per_element.total, 0.1, 0.01);
  EXPECT_EQ(a.report.input->num_ignored_labels, (map.elements.size() + 9) / 10);
  EXPECT_EQ(a.report.input->label_field, "label");
  EXPECT_EQ(a.report.input->labels_on, "elements");

  // An id their class map does not name: an error naming the file, the point and the id, or
  // unknown with ignore_unmapped_ids.
  write_pcd(*dir_ / "unmapped.pcd", 55.0);
  theirs.map = *dir_ / "unmapped.pcd";
  ExpectInputError([&] { ScoreMapFiles(theirs, *sequence_, info, Request()); },
                   {"unmapped.pcd", "point " + std::to_string(map.elements.size()), "label 55",
                    "their_classes.yaml", "does not name"});
  theirs.options.ignore_unmapped_ids = true;
  EXPECT_EQ(ScoreMapFiles(theirs, *sequence_, info, Request()).report.input->num_unmapped_labels, 1u);
  // Without a class map their ids are not the sequence's.
  MapFiles no_map;
  no_map.map = *dir_ / "theirs.pcd";
  ExpectInputError([&] { ScoreMapFiles(no_map, *sequence_, info, Request()); },
                   {"theirs.pcd", "point 0 has label 99", "not a class id of the sequence", "class_map"});
}

TEST_F(EvaluateFiles, MeshesAreScoredOnTheirSurface) {
  const SequenceInfo info = Info();
  // The observed triangles, as a PLY mesh with per-face classes: on the scene everywhere,
  // covering what was observed, labelled right.
  const Scene observed = ObservedScene();
  WritePlyMesh(observed, *dir_ / "observed_mesh.ply");
  double area_m2 = 0.0;  // the mesh's area, triangle by triangle
  for (const Eigen::Vector3i& t : observed.mesh.triangles) {
    const Eigen::Vector3d a = observed.mesh.vertices[t[0]].cast<double>();
    const Eigen::Vector3d b = observed.mesh.vertices[t[1]].cast<double>();
    const Eigen::Vector3d c = observed.mesh.vertices[t[2]].cast<double>();
    area_m2 += 0.5 * (b - a).cross(c - a).norm();
  }
  MapFiles files;
  files.map = *dir_ / "observed_mesh.ply";
  files.options.label_field = "class_id";
  const FileScoring scored = ScoreMapFiles(files, *sequence_, info, Request());
  const InputReport& in = *scored.report.input;
  EXPECT_EQ(in.map_kind, "mesh");
  EXPECT_EQ(in.num_faces, observed.mesh.num_triangles());
  EXPECT_EQ(in.labels_on, "faces");
  EXPECT_NEAR(in.mesh_area_m2, area_m2, 1e-4 * area_m2);
  EXPECT_LE(scored.report.geometry->observed_area_m2, in.mesh_area_m2 * (1 + 1e-6))
      << "the observed surface is part of these triangles";
  EXPECT_NEAR(static_cast<double>(in.num_elements), in.mesh_area_m2 * 8000, in.num_faces);
  const GeometryResult& g = *scored.report.geometry;
  // Each sample is a disc of area 1/ρ on its face: only where it overhangs an edge of the
  // mesh does it leave the scene, by at most its radius.
  const double disc_radius_m = std::sqrt(1.0 / (M_PI * 8000.0));
  EXPECT_LT(g.accuracy_m.max, disc_radius_m + 1e-4);
  EXPECT_LT(g.accuracy_m.median, 1e-4);
  EXPECT_EQ(g.thresholds[0].precision, 1.0);
  EXPECT_GT(g.thresholds[0].completeness, 0.99);
  // The face labels as read: the same scores as the mesh's own samples labelled by its classes
  // (a triangle seen in part is labelled whole, and its unseen part is judged by the observed
  // surface nearest to it, so the mIoU is high but not 1).
  MapMesh direct;
  direct.vertices_W = observed.mesh.vertices;
  direct.triangles = observed.mesh.triangles;
  const MapCloud samples =
      SampleMeshSurface(direct, observed.mesh.class_ids, Scoring().geometry.sampling, 3).cloud;
  MetricsReport expected;
  expected.classes = info.classes;
  ScoreMap(samples, {}, *sequence_, info, Request(), &expected);
  EXPECT_EQ(Flatten(MetricsToJson(scored.report), "file", {"/input"}),
            Flatten(MetricsToJson(expected), "direct", {}));
  EXPECT_GT(scored.report.map_semantics->area_weighted.mean_iou, 0.9);

  // Moved by 2 cm along each axis, every axis-aligned surface (floor, walls, boxes) lies 2 cm off
  // its plane: few samples stay within 1 cm.
  Scene up = observed;
  for (Eigen::Vector3f& v : up.mesh.vertices) v += Eigen::Vector3f(0.02f, 0.02f, 0.02f);
  WritePlyMesh(up, *dir_ / "up.ply");
  files.map = *dir_ / "up.ply";
  const FileScoring shifted = ScoreMapFiles(files, *sequence_, info, Request());
  EXPECT_LT(shifted.report.geometry->thresholds[0].precision, 0.5);
  EXPECT_GT(shifted.report.geometry->thresholds[2].precision, 0.9) << "all within 5 cm";
}

TEST_F(EvaluateFiles, MapsFarFromTheSceneAreErrorsThatSayWhy) {
  const SequenceInfo info = Info();
  MapCloud mm = PerfectMap();
  for (MapElement& e : mm.elements) e.p_W *= 1000.0f;
  WriteCloudPly(*dir_ / "mm.ply", mm);
  ExpectInputError([&] { LoadMapInput(*dir_ / "mm.ply", info, Scoring(), {}); },
                   {"mm.ply", "median distance", "wrong frame or units?", "millimetres"});
  // Within the limit it is scored, with a warning.
  MapInputOptions lenient;
  lenient.max_median_distance_m = 0.0;
  const MapInput scored = LoadMapInput(*dir_ / "mm.ply", info, Scoring(), lenient);
  ASSERT_EQ(scored.report.warnings.size(), 1u);
  ExpectContains(scored.report.warnings[0], "millimetres");

  // In the first camera's frame instead of the world's.
  const std::vector<StampedPose> truth = ReadGroundTruthTrajectory(info);
  MapCloud camera = PerfectMap();
  const SE3d T_C0_W = Inverse(truth.front().T);
  for (MapElement& e : camera.elements) e.p_W = (T_C0_W * e.p_W.cast<double>()).cast<float>();
  WriteCloudPly(*dir_ / "camera.ply", camera);
  const MapFrameCheck check = CheckMapFrame(camera, info.scene_mesh, truth.front().T);
  EXPECT_GT(check.median_distance_m, 0.2);
  EXPECT_LT(check.better_median_distance_m, 1e-3);
  ExpectContains(check.better_transform, "first camera's frame");
}

// The y flip on a scene that is not symmetric in y (a plate at y ∈ [2, 3]).
TEST(CheckMapFrame, NamesTheTransformThatFitsFarBetter) {
  TempDir dir;
  Scene scene;
  scene.mesh.vertices = {{0, 2, 0}, {1, 2, 0}, {1, 3, 0}, {0, 3, 0}};
  scene.mesh.AddTriangle({0, 1, 2}, 0, kNoInstanceId, {1, 1, 1});
  scene.mesh.AddTriangle({0, 2, 3}, 0, kNoInstanceId, {1, 1, 1});
  scene.classes.Add({0, "plate", 1, 1, 1});
  WritePlyMesh(scene, dir / "scene.ply");
  MapCloud on, flipped, mm_camera;
  const SE3d T_W_C0 = MakeSE3(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 0).normalized()).toRotationMatrix(),
                              Eigen::Vector3d(0.5, 1.0, 2.0));
  for (int i = 0; i < 10; ++i) {
    for (int j = 0; j < 10; ++j) {
      MapElement e;
      e.p_W = Eigen::Vector3f(0.05f + 0.1f * i, 2.05f + 0.1f * j, 0.0f);
      on.elements.push_back(e);
      e.p_W.y() = -e.p_W.y();
      flipped.elements.push_back(e);
      e.p_W = (1000.0 * (Inverse(T_W_C0) * on.elements.back().p_W.cast<double>())).cast<float>();
      mm_camera.elements.push_back(e);
    }
  }
  const MapFrameCheck good = CheckMapFrame(on, dir / "scene.ply", T_W_C0);
  EXPECT_LT(good.median_distance_m, 1e-6);
  EXPECT_TRUE(good.better_transform.empty());
  const MapFrameCheck flip = CheckMapFrame(flipped, dir / "scene.ply", T_W_C0);
  EXPECT_GT(flip.median_distance_m, 3.5);
  EXPECT_EQ(flip.better_transform, "flipping y (ICL-NUIM's y axis: y → −y)");
  EXPECT_LT(flip.better_median_distance_m, 1e-6);
  const MapFrameCheck both = CheckMapFrame(mm_camera, dir / "scene.ply", T_W_C0);
  ExpectContains(both.better_transform, "millimetres");
  ExpectContains(both.better_transform, "first camera's frame");
  EXPECT_LT(both.better_median_distance_m, 1e-5);
  // A map 4 mm off a floor through the origin: a thousandfold shrink would put it on the floor
  // too, but a map that close is in the right frame and units and gets no suggestion.
  Scene floor;
  floor.mesh.vertices = {{-2, -2, 0}, {2, -2, 0}, {2, 2, 0}, {-2, 2, 0}};
  floor.mesh.AddTriangle({0, 1, 2}, 0, kNoInstanceId, {1, 1, 1});
  floor.mesh.AddTriangle({0, 2, 3}, 0, kNoInstanceId, {1, 1, 1});
  floor.classes.Add({0, "floor", 1, 1, 1});
  WritePlyMesh(floor, dir / "floor.ply");
  MapCloud near_floor;
  for (int i = 0; i < 100; ++i) {
    MapElement e;
    e.p_W = Eigen::Vector3f(-1.5f + 0.03f * i, 0.02f * i - 1.0f, 0.004f);
    near_floor.elements.push_back(e);
  }
  const MapFrameCheck close = CheckMapFrame(near_floor, dir / "floor.ply", T_W_C0);
  EXPECT_NEAR(close.median_distance_m, 0.004, 1e-6);
  EXPECT_TRUE(close.better_transform.empty()) << close.better_transform;
  // Without a first pose the camera-frame transforms are not tried.
  EXPECT_EQ(CheckMapFrame(mm_camera, dir / "scene.ply", std::nullopt).better_transform.find("camera"),
            std::string::npos);
}

// A trajectory with a spatial offset and a scale: Sim(3) finds both, SE(3) reports the scale;
// stamps that do not overlap are an error naming the file, which a time offset repairs.
TEST_F(EvaluateFiles, TrajectoryWithOffsetAndScale) {
  const SequenceInfo info = Info();
  const std::vector<StampedPose> truth = ReadGroundTruthTrajectory(info);
  ASSERT_GE(truth.size(), 8u);
  std::vector<StampedPose> estimate = truth;
  for (StampedPose& p : estimate) {
    p.T.translation() = 2.5 * p.T.translation() + Eigen::Vector3d(10.0, -4.0, 1.0);
  }
  WriteTumTrajectory(*dir_ / "scaled.tum", estimate, true);
  MapFiles files;
  files.map = RunFolder("voxel") / "map.ply";
  files.trajectory = *dir_ / "scaled.tum";
  const FileScoring se3 = ScoreMapFiles(files, *sequence_, info, Request());
  ASSERT_TRUE(se3.report.ate);
  EXPECT_EQ(se3.report.ate->num_pairs, truth.size());
  EXPECT_GT(se3.report.ate->translation_error_m.rmse, 0.1);
  ASSERT_EQ(se3.report.input->warnings.size(), 1u) << ::testing::PrintToString(se3.report.input->warnings);
  ExpectContains(se3.report.input->warnings[0], "scale is off");
  ExpectContains(se3.report.input->warnings[0], "2.500×");
  ScoringRequest sim3 = Request();
  sim3.evaluation["trajectory"]["alignment"] = "sim3";
  const FileScoring fit = ScoreMapFiles(files, *sequence_, info, sim3);
  EXPECT_LT(fit.report.ate->translation_error_m.rmse, 1e-6);
  EXPECT_NEAR(fit.report.ate->scale, 0.4, 1e-6);
  EXPECT_TRUE(fit.report.input->warnings.empty());

  std::vector<StampedPose> late = truth;
  for (StampedPose& p : late) p.stamp += 100.0;
  WriteTumTrajectory(*dir_ / "late.tum", late, true);
  files.trajectory = *dir_ / "late.tum";
  ExpectInputError([&] { ScoreMapFiles(files, *sequence_, info, Request()); },
                   {"late.tum", "no overlapping stamps"});
  files.time_offset_s = -100.0;
  const FileScoring shifted = ScoreMapFiles(files, *sequence_, info, Request());
  EXPECT_LT(shifted.report.ate->translation_error_m.rmse, 1e-6);
  EXPECT_EQ(shifted.report.input->trajectory_time_offset_s, -100.0);
}

TEST_F(EvaluateFiles, BadMapFilesNameTheFile) {
  const SequenceInfo info = Info();
  WriteTextFile(*dir_ / "none.ply", "ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\n"
                                    "property float y\nproperty float z\nend_header\n");
  ExpectInputError([&] { LoadMapInput(*dir_ / "none.ply", info, Scoring(), {}); }, {"none.ply", "no vertices"});
  WriteTextFile(*dir_ / "nan.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n"
                                   "property float y\nproperty float z\nend_header\n0 inf 0\n");
  ExpectInputError([&] { LoadMapInput(*dir_ / "nan.ply", info, Scoring(), {}); },
                   {"nan.ply", "non-finite coordinate"});
}

}  // namespace
}  // namespace reefmap
