// `reefmap figures` on a hand-made runs folder: run discovery, the data behind each chart, the
// camera path, class colouring and highlighting, and the files written.

#include <cmath>
#include <functional>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "reefmap/datasets/io/sequence_metadata.h"
#include "reefmap/datasets/io/tum_files.h"
#include "reefmap/datasets/map_io/ply_io.h"
#include "reefmap/experiments/figures.h"
#include "support/expect_error.h"
#include "support/temp_dir.h"

namespace reefmap {
namespace {

namespace fs = std::filesystem;
using testing::ExpectContains;
using testing::ExpectInputError;
using testing::TempDir;
using testing::WriteTextFile;

const Rgb kBackgroundRed{200, 40, 40};
const Rgb kBlue{30, 60, 230};

ClassList Classes() {
  return ClassList({{0, "background", kBackgroundRed.r, kBackgroundRed.g, kBackgroundRed.b},
                    {1, "blue_object", kBlue.r, kBlue.g, kBlue.b}});
}

// A 2 m × 2 m floor of background discs with a blue block in the middle.
MapCloud RoomCloud() {
  MapCloud cloud;
  for (int i = 0; i < 20; ++i) {
    for (int j = 0; j < 20; ++j) {
      MapElement e;
      e.p_W = {-1.0f + 0.1f * i, -1.0f + 0.1f * j, 0.0f};
      e.n_W = {0, 0, 1};
      e.radius_m = 0.07f;
      e.label = 0;
      cloud.elements.push_back(e);
    }
  }
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) {
      MapElement e;
      e.p_W = {-0.15f + 0.1f * i, -0.15f + 0.1f * j, 0.3f};
      e.n_W = {0, 0, 1};
      e.radius_m = 0.07f;
      e.label = 1;
      cloud.elements.push_back(e);
    }
  }
  return cloud;
}

// The sequence a run mapped: classes, 5 frames, a ground-truth circle 1.5 m up.
fs::path WriteSequence(const fs::path& folder) {
  fs::create_directories(folder);
  SequenceMetadata meta;
  meta.classes = Classes();
  WriteTextFile(folder / "sequence.yaml", SequenceMetadataToYaml(meta));
  std::vector<StampedPose> poses;
  std::vector<StampedPath> frames;
  for (int k = 0; k < 5; ++k) {
    const double a = 0.5 * k;
    SE3d T = SE3d::Identity();
    T.translation() = Eigen::Vector3d(1.2 * std::cos(a), 1.2 * std::sin(a), 1.5);
    poses.push_back({0.1 * k, T});
    frames.push_back({0.1 * k, "rgb/" + std::to_string(k) + ".png"});
  }
  WriteTumTrajectory(folder / "groundtruth.txt", poses);
  WriteTumIndex(folder / "rgb.txt", frames, "rgb");
  return folder;
}

struct FakeRun {
  std::string method, mapper, seed;
  std::string options_yaml = "{}";
  std::string semantics_yaml = "{model: multiclass_logodds}";
  std::vector<double> frame_ms;
  double accuracy_m = 0.01;
  double iou_background = 0.9, iou_blue = 0.5;
  std::size_t max_frames = 0;
};

FakeRun Fake(const std::string& method, const std::string& mapper, const std::string& seed) {
  FakeRun r;
  r.method = method;
  r.mapper = mapper;
  r.seed = seed;
  return r;
}

fs::path WriteRun(const fs::path& runs, const std::string& experiment, const fs::path& sequence,
                  const FakeRun& r) {
  const fs::path folder = runs / experiment / "room" / r.method / r.seed;
  fs::create_directories(folder);
  WriteTextFile(folder / "config.resolved.yaml",
                "experiment: " + experiment + "\ndataset:\n  name: room\n  max_frames: " +
                    std::to_string(r.max_frames) + "\n  sequence_folder: " + sequence.string() +
                    "\nmethod:\n  name: \"" + r.method + "\"\n  mapper: " + r.mapper + "\n  options: " +
                    r.options_yaml + "\n  semantics: " + r.semantics_yaml + "\nseed: " + r.seed + "\n");
  std::string csv = "frame,superpixels_ms,total_ms\n";
  for (std::size_t f = 0; f < r.frame_ms.size(); ++f) {
    csv += std::to_string(f) + ",0.5," + std::to_string(r.frame_ms[f]) + "\n";
  }
  WriteTextFile(folder / "timings.csv", csv);
  WriteTextFile(folder / "metrics.json",
                "{\"geometry\": {\"accuracy_m\": {\"mean\": " + std::to_string(r.accuracy_m) +
                    "}}, \"map_semantics\": {\"area_weighted\": {\"per_class\": {"
                    "\"blue_object\": {\"iou\": " + std::to_string(r.iou_blue) +
                    "}, \"background\": {\"iou\": " + std::to_string(r.iou_background) + "}}}}}\n");
  MapCloud cloud = RoomCloud();
  for (MapElement& e : cloud.elements) e.r = e.g = e.b = 128;  // the PLY's own colours are not used
  WriteCloudPly(folder / "map.ply", cloud);
  WriteTextFile(folder / "run.json", "{\"config_hash\": \"0\", \"status\": \"complete\"}\n");
  return folder;
}

// thesis_tiny/room: a binary surfel run, a voxel size sweep over two seeds.
fs::path WriteTinyRuns(const TempDir& dir) {
  const fs::path sequence = WriteSequence(dir / "sequence");
  const fs::path runs = dir / "runs";
  FakeRun surfel = Fake("surfel", "surfel", "1");
  surfel.semantics_yaml = "{model: binary_logodds, binary_class_index: 1, binary_rest_index: 0}";
  surfel.frame_ms = {5, 6, 7};
  surfel.accuracy_m = 0.002;
  WriteRun(runs, "thesis_tiny", sequence, surfel);
  for (const std::string seed : {"1", "2"}) {
    for (const std::string size : {"0.05", "0.1"}) {
      FakeRun voxel = Fake("voxel+voxel_size_m=" + size, "voxel", seed);
      voxel.options_yaml = "{voxel_size_m: " + size + ", truncation_distance_m: 0.3}";
      voxel.frame_ms = seed == "1" ? std::vector<double>{2, 4} : std::vector<double>{4, 8};
      voxel.accuracy_m = std::stod(size) * (seed == "1" ? 0.2 : 0.4);
      voxel.iou_blue = seed == "1" ? 0.4 : 0.6;
      WriteRun(runs, "thesis_tiny", sequence, voxel);
    }
  }
  return runs / "thesis_tiny";
}

TEST(Figures, LoadsEveryCompleteRunInOrder) {
  TempDir dir;
  const fs::path runs = WriteTinyRuns(dir);
  fs::create_directories(runs / "room" / "half_done" / "1");  // no run.json: not a run
  const std::vector<RunRecord> records = LoadRunRecords(runs);
  ASSERT_EQ(records.size(), 5u);
  EXPECT_EQ(records[0].method, "surfel");
  EXPECT_EQ(records[1].method, "voxel+voxel_size_m=0.05");
  EXPECT_EQ(records[1].seed, "1");
  EXPECT_EQ(records[2].seed, "2");
  EXPECT_EQ(records[0].group, "room");
  EXPECT_EQ(records[0].mapper, "surfel");
  ExpectInputError([&] { LoadRunRecords(dir / "nowhere"); }, {"nowhere", "not found"});
}

TEST(Figures, ShardCopiesOfARunCountOnceAndExperimentsPrefixTheGroup) {
  TempDir dir;
  const fs::path sequence = WriteSequence(dir / "sequence");
  FakeRun a = Fake("surfel", "surfel", "1");
  a.frame_ms = {1, 2};
  WriteRun(dir / "runs" / "shard1", "exp_a", sequence, a);
  WriteRun(dir / "runs" / "shard2", "exp_a", sequence, a);
  WriteRun(dir / "runs" / "shard2", "exp_b", sequence, a);
  const std::vector<RunRecord> records = LoadRunRecords(dir / "runs");
  ASSERT_EQ(records.size(), 2u);
  EXPECT_EQ(records[0].group, "exp_a/room");
  EXPECT_EQ(records[1].group, "exp_b/room");
}

TEST(Figures, RuntimeIsTheMeanOverSeedsPerFrame) {
  TempDir dir;
  std::vector<std::string> notes;
  const std::vector<NamedLinePlot> plots = RuntimeFigures(LoadRunRecords(WriteTinyRuns(dir)), &notes);
  ASSERT_EQ(plots.size(), 1u);
  EXPECT_EQ(plots[0].name, "runtime_room");
  const auto& series = plots[0].plot.series;
  ASSERT_EQ(series.size(), 3u);
  EXPECT_EQ(series[0].label, "surfel");
  EXPECT_EQ(series[0].y, (std::vector<double>{5, 6, 7}));
  EXPECT_EQ(series[1].label, "voxel+voxel_size_m=0.05");
  EXPECT_EQ(series[1].x, (std::vector<double>{0, 1}));
  EXPECT_EQ(series[1].y, (std::vector<double>{3, 6}));
  EXPECT_NE(plots[0].plot.y_label.find("[ms]"), std::string::npos);
}

TEST(Figures, MalformedTimingsNameFileAndLine) {
  TempDir dir;
  const fs::path runs = WriteTinyRuns(dir);
  const fs::path csv = runs / "room" / "surfel" / "1" / "timings.csv";
  WriteTextFile(csv, "frame,superpixels_ms,total_ms\n0,1,2\n1,1,abc\n");
  ExpectInputError([&] { RuntimeFigures(LoadRunRecords(runs), nullptr); }, {"timings.csv:3", "total_ms 'abc'"});
  WriteTextFile(csv, "frame,superpixels_ms\n0,1\n");
  ExpectInputError([&] { RuntimeFigures(LoadRunRecords(runs), nullptr); }, {"timings.csv:1", "total_ms"});
}

TEST(Figures, AccuracyAgainstTheSweptVoxelSize) {
  TempDir dir;
  std::vector<std::string> notes;
  const std::vector<NamedLinePlot> plots = ResolutionFigures(LoadRunRecords(WriteTinyRuns(dir)), &notes);
  ASSERT_EQ(plots.size(), 1u);
  EXPECT_EQ(plots[0].name, "accuracy_vs_resolution_room");
  ASSERT_EQ(plots[0].plot.series.size(), 1u) << "the surfel run sweeps nothing";
  const PlotSeries& voxel = plots[0].plot.series[0];
  EXPECT_EQ(voxel.label, "voxel");
  ASSERT_EQ(voxel.x.size(), 2u);
  EXPECT_DOUBLE_EQ(voxel.x[0], 5.0);
  EXPECT_DOUBLE_EQ(voxel.x[1], 10.0);
  // Mean over seeds of size · 0.2 and size · 0.4, in centimetres.
  EXPECT_NEAR(voxel.y[0], 100.0 * 0.05 * 0.3, 1e-9);
  EXPECT_NEAR(voxel.y[1], 100.0 * 0.1 * 0.3, 1e-9);
  EXPECT_TRUE(notes.empty());
}

TEST(Figures, NoSweepIsANoteNotAFigure) {
  TempDir dir;
  const fs::path sequence = WriteSequence(dir / "sequence");
  FakeRun a = Fake("surfel", "surfel", "1");
  a.frame_ms = {1};
  WriteRun(dir / "runs", "exp", sequence, a);
  FakeRun b = Fake("voxel", "voxel", "1");
  b.options_yaml = "{voxel_size_m: 0.05}";
  b.frame_ms = {1};
  WriteRun(dir / "runs", "exp", sequence, b);
  std::vector<std::string> notes;
  EXPECT_TRUE(ResolutionFigures(LoadRunRecords(dir / "runs"), &notes).empty());
  ASSERT_EQ(notes.size(), 1u);
  ExpectContains(notes[0], "skipped");
}

TEST(Figures, PerClassIouBarsInClassOrderWithTheSpreadOverSeeds) {
  TempDir dir;
  std::vector<std::string> notes;
  const std::vector<NamedBarChart> charts = IouFigures(LoadRunRecords(WriteTinyRuns(dir)), &notes);
  ASSERT_EQ(charts.size(), 1u);
  const BarChart& c = charts[0].chart;
  EXPECT_EQ(c.categories, (std::vector<std::string>{"background", "blue_object"})) << "the sequence's order";
  ASSERT_EQ(c.groups.size(), 3u);
  EXPECT_EQ(c.groups[0].label, "surfel");
  EXPECT_NEAR(c.groups[0].values[1], 50.0, 1e-9);
  EXPECT_NEAR(c.groups[1].values[1], 50.0, 1e-9);  // seeds 40 % and 60 %
  ASSERT_EQ(c.groups[1].errors.size(), 2u);
  EXPECT_NEAR(c.groups[1].errors[1], std::sqrt(200.0), 1e-9);  // sample std of {40, 60}
  EXPECT_NEAR(c.groups[1].errors[0], 0.0, 1e-9);
}

TEST(Figures, CameraPathFromTheSequenceCutAtMaxFramesOrFromTheRun) {
  TempDir dir;
  const fs::path sequence = WriteSequence(dir / "sequence");
  FakeRun r = Fake("surfel", "surfel", "1");
  r.frame_ms = {1};
  r.max_frames = 3;
  const fs::path folder = WriteRun(dir / "runs", "exp", sequence, r);
  std::vector<std::string> notes;
  const RunRecord run = LoadRunRecords(dir / "runs").front();
  const std::vector<Eigen::Vector3d> path = RunCameraPath(run, &notes);
  ASSERT_EQ(path.size(), 3u) << "the frames the run mapped";
  EXPECT_NEAR(path[0].x(), 1.2, 1e-9);
  EXPECT_NEAR(path[0].z(), 1.5, 1e-9);
  SE3d T = SE3d::Identity();
  T.translation() = Eigen::Vector3d(7, 8, 9);
  WriteTumTrajectory(folder / "trajectory.tum", {{0.0, T}, {0.1, T}});
  const std::vector<Eigen::Vector3d> own = RunCameraPath(run, &notes);
  ASSERT_EQ(own.size(), 2u);
  EXPECT_DOUBLE_EQ(own[0].x(), 7.0);
  EXPECT_TRUE(notes.empty());
  fs::remove(folder / "trajectory.tum");
  fs::remove(sequence / "groundtruth.txt");
  EXPECT_TRUE(RunCameraPath(run, &notes).empty());
  ASSERT_EQ(notes.size(), 1u);
  ExpectContains(notes[0], "no camera path");
}

TEST(Figures, ClassColoursAndHighlighting) {
  const ClassList classes = Classes();
  EXPECT_EQ(BinaryClassOfInterest(RunRecord{{}, "", "", "", "", "", YAML::Load("{method: {semantics: {model: binary_logodds, binary_class_index: 1}}}"), ""}, classes),
            "blue_object");
  EXPECT_EQ(BinaryClassOfInterest(RunRecord{{}, "", "", "", "", "", YAML::Load("{method: {semantics: {model: bayesian}}}"), ""}, classes), "");

  MapCloud cloud = RoomCloud();
  cloud.elements[0].label = kUnknownClassId;
  const MapFigure by_class = MakeMapFigure(cloud, classes, {{0, 0, 1}, {1, 0, 1}}, "", "t");
  EXPECT_EQ(by_class.cloud.elements[1].r, kBackgroundRed.r);
  EXPECT_EQ(by_class.cloud.elements.back().b, kBlue.b);
  ASSERT_EQ(by_class.render.legend.size(), 4u);  // background, blue_object, unknown, camera path
  EXPECT_EQ(by_class.render.legend[0].name, "background");
  EXPECT_EQ(by_class.render.legend[2].name, "unknown");
  EXPECT_TRUE(by_class.render.legend[3].line);
  ASSERT_EQ(by_class.lines.size(), 1u);

  const MapFigure highlighted = MakeMapFigure(cloud, classes, {}, "blue_object", "t");
  const MapElement& floor = highlighted.cloud.elements[1];
  EXPECT_TRUE(floor.r == floor.g && floor.g == floor.b) << "other classes are grey";
  EXPECT_EQ(highlighted.cloud.elements.back().b, kBlue.b);
  EXPECT_TRUE(highlighted.lines.empty());
  ASSERT_EQ(highlighted.render.legend.size(), 2u);
  EXPECT_EQ(highlighted.render.legend[0].name, "blue_object");

  ExpectInputError([&] { MakeMapFigure(cloud, classes, {}, "coral", "t"); }, {"'coral'", "background, blue_object"});
  const MapFigure no_classes = MakeMapFigure(cloud, ClassList{}, {}, "", "t");
  EXPECT_EQ(no_classes.render.legend[0].name, "class 0");
}

// Pixels whose colour is clearly of one hue (shading scales all channels alike).
int CountPixels(const cv::Mat& bgr, const std::function<bool(int, int, int)>& is) {
  int n = 0;
  for (int y = 0; y < bgr.rows; ++y) {
    for (int x = 0; x < bgr.cols; ++x) {
      const cv::Vec3b p = bgr.at<cv::Vec3b>(y, x);
      if (is(p[2], p[1], p[0])) ++n;
    }
  }
  return n;
}
bool Reddish(int r, int g, int b) { return r > 100 && r > 2 * g && r > 2 * b; }
bool Bluish(int r, int g, int b) { return b > 100 && b > 2 * r && b > 2 * g; }
bool Greenish(int r, int g, int b) { return g > 100 && g > 2 * r && g > 2 * b; }

TEST(Figures, WritesEveryFigureAndTheThesisStyleHighlight) {
  TempDir dir;
  const fs::path runs = WriteTinyRuns(dir);
  FigureOptions options;
  options.view.width_px = 320;
  options.view.height_px = 240;
  const FigureReport report = WriteFigures(runs, options);
  const fs::path out = runs / "figures";
  for (const char* f : {"runtime_room.png", "runtime_room.svg", "accuracy_vs_resolution_room.png",
                        "accuracy_vs_resolution_room.svg", "iou_room.png", "iou_room.svg",
                        "maps/room/surfel_seed1.png", "maps/room/surfel_seed1_blue_object.png",
                        "maps/room/voxel+voxel_size_m=0.05_seed2.png", "tiny_semantic_surfels.png"}) {
    EXPECT_TRUE(fs::exists(out / f)) << f;
  }
  EXPECT_FALSE(fs::exists(out / "maps/room/voxel+voxel_size_m=0.05_seed1_blue_object.png"))
      << "only binary runs highlight without --highlight-class";
  EXPECT_EQ(report.written.size(), 6u + 5u + 1u + 1u);
  for (const fs::path& f : report.written) EXPECT_TRUE(fs::exists(f)) << f;

  const cv::Mat classes = cv::imread((out / "maps/room/surfel_seed1.png").string());
  const cv::Mat highlight = cv::imread((out / "tiny_semantic_surfels.png").string());
  ASSERT_EQ(highlight.cols, 320);
  ASSERT_EQ(highlight.rows, 240);
  EXPECT_GT(CountPixels(classes, Reddish), 2000) << "the floor in its class colour";
  EXPECT_GT(CountPixels(classes, Bluish), 200);
  EXPECT_LT(CountPixels(highlight, Reddish), 20) << "the floor greyed out";
  EXPECT_GT(CountPixels(highlight, Bluish), 200) << "the blue class in blue";
  EXPECT_GT(CountPixels(highlight, Greenish), 100) << "the camera path in green";
}

TEST(Figures, HighlightingAClassNoRunKnowsFailsBeforeWriting) {
  TempDir dir;
  const fs::path runs = WriteTinyRuns(dir);
  FigureOptions options;
  options.highlight_class = "coral";
  ExpectInputError([&] { WriteFigures(runs, options); }, {"--highlight-class 'coral'", "background, blue_object"});
  EXPECT_FALSE(fs::exists(runs / "figures"));
  options.highlight_class = "background";
  options.view.width_px = 160;
  options.view.height_px = 120;
  options.svg = false;
  WriteFigures(runs, options);
  EXPECT_TRUE(fs::exists(runs / "figures/maps/room/voxel+voxel_size_m=0.1_seed2_background.png"));
  EXPECT_FALSE(fs::exists(runs / "figures/runtime_room.svg"));
}

TEST(Figures, AFolderWithoutRunsIsAnError) {
  TempDir dir;
  fs::create_directories(dir / "empty");
  ExpectInputError([&] { WriteFigures(dir / "empty", {}); }, {"empty", "no complete run"});
}

}  // namespace
}  // namespace reefmap
