#include <algorithm>
#include <set>

#include <gtest/gtest.h>

#include "reefmap/experiments/evaluation_options.h"
#include "reefmap/experiments/experiment_config.h"
#include "reefmap/experiments/run_store.h"
#include "support/expect_error.h"
#include "support/temp_dir.h"

namespace reefmap {
namespace {

namespace fs = std::filesystem;
using testing::ExpectInputError;
using testing::TempDir;
using testing::WriteTextFile;

const std::vector<std::string> kMappers = {"surfel", "octomap", "voxel"};

// A config with a generated dataset whose spec file exists beside it.
fs::path WriteConfig(const TempDir& dir, const std::string& body) {
  WriteTextFile(dir / "scene.yaml", "scene: flat_seabed\n");
  WriteTextFile(dir / "exp.yaml", body);
  return dir / "exp.yaml";
}

TEST(ExperimentConfig, ExpandsSweepsIntoTheFullMatrix) {
  TempDir dir;
  const auto file = WriteConfig(dir, R"(
experiment: sweep test
datasets:
  - name: flat
    generate: scene.yaml
    sweep: {noise.depth.preset: [none, kinect_v1]}
methods:
  - name: octo
    mapper: octomap
    options: {max_range_m: 5}
    sweep: {options.resolution_m: [0.02, 0.05, 0.1]}
  - mapper: surfel
seeds: [3, 4]
)");
  const ExperimentConfig c = LoadExperimentConfig(file, kMappers);
  EXPECT_EQ(c.experiment, "sweep_test");
  ASSERT_EQ(c.datasets.size(), 2u);
  ASSERT_EQ(c.methods.size(), 4u);
  EXPECT_EQ(c.methods[0].name, "octo+resolution_m=0.02");
  EXPECT_EQ(c.methods[0].options["resolution_m"].as<double>(), 0.02);
  EXPECT_EQ(c.methods[0].options["max_range_m"].as<double>(), 5.0) << "sweeps keep other options";
  EXPECT_EQ(c.methods[3].name, "surfel");
  EXPECT_EQ(c.datasets[1].overrides["noise.depth.preset"].as<std::string>(), "kinect_v1");
  const auto runs = c.Runs();
  EXPECT_EQ(runs.size(), 2u * 4u * 2u);
  // Seed by seed, then dataset by dataset: the first 8 runs are every dataset × method of the
  // first seed.
  for (std::size_t i = 0; i < runs.size(); ++i) {
    EXPECT_EQ(runs[i].seed, runs[0].seed + (i < 8 ? 0 : 1)) << i;
    EXPECT_EQ(runs[i].dataset.name, c.datasets[(i / 4) % 2].name) << i;
    EXPECT_EQ(runs[i].method.name, c.methods[i % 4].name) << i;
  }
  std::set<std::string> folders, hashes;
  for (const RunSpec& r : runs) {
    folders.insert(r.RelativeFolder().string());
    hashes.insert(r.Hash());
  }
  EXPECT_EQ(folders.size(), runs.size());
  EXPECT_EQ(hashes.size(), runs.size());
}

// A method's `datasets:` keeps it to some datasets: every variant of a named entry's sweep, or
// one expanded name. The other methods still run everywhere, and the hash of a run that exists
// does not depend on the filter.
TEST(ExperimentConfig, AMethodsDatasetsListKeepsItToThoseDatasets) {
  TempDir dir;
  const std::string body = R"(
experiment: only
datasets:
  - name: small
    generate: scene.yaml
    sweep: {noise.depth.preset: [none, kinect_v1]}
  - name: big
    generate: scene.yaml
  - name: small+dark
    generate: scene.yaml
methods:
  - name: octo
    mapper: octomap
    sweep: {options.resolution_m: [0.05, 0.1]}
  - name: octo
    mapper: octomap
    options: {resolution_m: 0.02}
    sweep: {options.max_range_m: [5.0]}
    datasets: [small]
  - name: vox
    mapper: voxel
    datasets: [big, small+preset=kinect_v1]
seeds: [1, 2]
)";
  const ExperimentConfig c = LoadExperimentConfig(WriteConfig(dir, body), kMappers);
  ASSERT_EQ(c.datasets.size(), 4u);
  std::multiset<std::string> pairs;
  for (const RunSpec& r : c.Runs()) pairs.insert(r.dataset.name + " " + r.method.name);
  const std::multiset<std::string> expected = {
      "small+preset=none octo+resolution_m=0.05", "small+preset=none octo+resolution_m=0.1",
      "small+preset=none octo+max_range_m=5.0",
      "small+preset=kinect_v1 octo+resolution_m=0.05", "small+preset=kinect_v1 octo+resolution_m=0.1",
      "small+preset=kinect_v1 octo+max_range_m=5.0", "small+preset=kinect_v1 vox",
      "big octo+resolution_m=0.05", "big octo+resolution_m=0.1", "big vox",
      // An entry whose own name extends "small" with '+' is not one of small's variants.
      "small+dark octo+resolution_m=0.05", "small+dark octo+resolution_m=0.1"};
  std::multiset<std::string> twice;
  for (const std::string& p : expected) twice.insert({p, p});  // two seeds
  EXPECT_EQ(pairs, twice);

  // The same runs without the filter have the same hashes.
  std::string unfiltered = body;
  for (const char* line : {"    datasets: [small]\n", "    datasets: [big, small+preset=kinect_v1]\n"}) {
    unfiltered.erase(unfiltered.find(line), std::string(line).size());
  }
  std::set<std::string> all_hashes;  // same folder: the dataset's spec path enters the hash
  for (const RunSpec& r : LoadExperimentConfig(WriteConfig(dir, unfiltered), kMappers).Runs()) {
    all_hashes.insert(r.Hash());
  }
  EXPECT_EQ(all_hashes.size(), 4u * 4u * 2u);
  for (const RunSpec& r : c.Runs()) EXPECT_EQ(all_hashes.count(r.Hash()), 1u) << r.RelativeFolder();

  // A name that matches no dataset is an error at the line of the list, naming the method entry
  // and the datasets there are; "smal" is not a prefix match.
  for (const char* bad : {"smal", "big+preset=none"}) {
    std::string wrong = body;
    wrong.replace(wrong.find("datasets: [small]"), 17, std::string("datasets: [") + bad + "]");
    ExpectInputError([&] { LoadExperimentConfig(WriteConfig(dir, wrong), kMappers); },
                     {"exp.yaml:19", "methods[1].datasets", std::string("'") + bad + "'",
                      "small+preset=none, small+preset=kinect_v1, big, small+dark"});
  }
  // Per-method table rows would average a filtered method over fewer datasets than the rest.
  ExpectInputError(
      [&] { LoadExperimentConfig(WriteConfig(dir, body + "table: {rows: method}\n"), kMappers); },
      {"exp.yaml:19", "methods[1].datasets", "table.rows: method", "dataset/method"});
  std::string empty = body;
  empty.replace(empty.find("datasets: [small]"), 17, "datasets: []");
  ExpectInputError([&] { LoadExperimentConfig(WriteConfig(dir, empty), kMappers); },
                   {"exp.yaml:", "methods[1].datasets must be a non-empty list"});
}

// precision@2cm is a column by name (F@2cm's other half), shown only when a table asks for it.
TEST(ExperimentConfig, PrecisionAt2cmIsANamedColumnOutsideTheDefaultTable) {
  TempDir dir;
  const ExperimentConfig c = LoadExperimentConfig(
      WriteConfig(dir, "experiment: x\ndatasets:\n  - {name: a, generate: scene.yaml}\n"
                       "methods:\n  - {mapper: voxel}\n"
                       "table: {metrics: [completeness@2cm, precision@2cm]}\n"),
      kMappers);
  ASSERT_EQ(c.table.columns.size(), 2u);
  const MetricColumnSpec& precision = c.table.columns[1];
  EXPECT_EQ(precision.column.name, "precision@2cm");
  EXPECT_EQ(precision.json_pointer, "/geometry/thresholds/0.02/precision");
  EXPECT_EQ(precision.scale, 100.0);
  EXPECT_EQ(precision.column.unit, "%");
  EXPECT_EQ(precision.column.direction, MetricDirection::kHigherIsBetter);
  for (const MetricColumnSpec& d : DefaultTableColumns()) EXPECT_NE(d.column.name, "precision@2cm");
  const auto names = TableColumnNames();
  EXPECT_NE(std::find(names.begin(), names.end(), "precision@2cm"), names.end());
}

// Parallel workers (reefmap run --jobs) change the YAML of their own run while others read
// theirs: runs must not share a node with each other or with the config, or yaml-cpp's shared
// memory is written from two threads at once (it crashed --jobs 2 on sweeps).
TEST(ExperimentConfig, EveryRunOwnsItsYaml) {
  TempDir dir;
  const auto file = WriteConfig(dir, R"(
experiment: own
datasets:
  - {name: flat, generate: scene.yaml, overrides: {trajectory.frames: 4}, sweep: {noise.depth.preset: [none, kinect_v1]}}
methods:
  - {name: octo, mapper: octomap, options: {resolution_m: 0.1}, semantics: {num_classes: 3}}
seeds: [1, 2]
)");
  const ExperimentConfig c = LoadExperimentConfig(file, kMappers);
  ASSERT_EQ(c.datasets.size(), 2u);
  EXPECT_EQ(c.datasets[0].overrides["noise.depth.preset"].as<std::string>(), "none");
  EXPECT_EQ(c.datasets[1].overrides["noise.depth.preset"].as<std::string>(), "kinect_v1");
  std::vector<RunSpec> runs = c.Runs();
  ASSERT_EQ(runs.size(), 4u);
  for (std::size_t i = 0; i < runs.size(); ++i) {
    for (std::size_t j = 0; j < runs.size(); ++j) {
      if (i == j) continue;
      EXPECT_FALSE(runs[i].method.options.is(runs[j].method.options)) << i << " " << j;
      EXPECT_FALSE(runs[i].method.semantics.is(runs[j].method.semantics)) << i << " " << j;
      EXPECT_FALSE(runs[i].dataset.overrides.is(runs[j].dataset.overrides)) << i << " " << j;
    }
    EXPECT_FALSE(runs[i].method.options.is(c.methods[0].options));
  }
  runs[0].method.options["resolution_m"] = 0.5;
  runs[0].dataset.overrides["trajectory.frames"] = 9;
  EXPECT_EQ(runs[1].method.options["resolution_m"].as<double>(), 0.1);
  EXPECT_EQ(c.methods[0].options["resolution_m"].as<double>(), 0.1);
  for (std::size_t i = 1; i < runs.size(); ++i) {
    EXPECT_EQ(runs[i].dataset.overrides["trajectory.frames"].as<int>(), 4) << i;
  }
  EXPECT_EQ(c.datasets[0].overrides["trajectory.frames"].as<int>(), 4);
}

TEST(ExperimentConfig, AnchorsMergeKeysAndIncludesShareBlocks) {
  TempDir dir;
  WriteTextFile(dir / "common.yaml", "seeds: [7]\nmetrics: [geometry, runtime]\n");
  const auto file = WriteConfig(dir, R"(
include: common.yaml
experiment: shared
defaults: &octo {mapper: octomap, options: {resolution_m: 0.05}}
datasets:
  - {name: flat, generate: scene.yaml}
methods:
  - <<: *octo
    name: octo_a
  - <<: *octo
    name: octo_b
    options: {resolution_m: 0.1}
)");
  // 'defaults' is not a known key: anchors must live inside known keys.
  ExpectInputError([&] { LoadExperimentConfig(file, kMappers); }, {"exp.yaml:4", "unknown key 'defaults'"});
  WriteTextFile(file, R"(
include: common.yaml
experiment: shared
definitions:
  octo: &octo {mapper: octomap, options: {resolution_m: 0.05}}
datasets:
  - {name: flat, generate: scene.yaml}
methods:
  - <<: *octo
    name: octo_a
  - <<: *octo
    name: octo_b
    options: {resolution_m: 0.1}
)");
  const ExperimentConfig c = LoadExperimentConfig(file, kMappers);
  ASSERT_EQ(c.methods.size(), 2u);
  EXPECT_EQ(c.methods[1].mapper, "octomap");
  EXPECT_EQ(c.methods[1].options["resolution_m"].as<double>(), 0.1);
  EXPECT_EQ(c.seeds, std::vector<std::uint64_t>{7});
  EXPECT_EQ(c.metrics, (std::vector<std::string>{"geometry", "runtime"}));
}

TEST(ExperimentConfig, ErrorsNameKeyAndLine) {
  TempDir dir;
  auto file = WriteConfig(dir, "experiment: x\ndatasets:\n  - {name: a, generate: scene.yaml}\n"
                               "methods:\n  - {mapper: octomap, resolutoin_m: 1}\n");
  ExpectInputError([&] { LoadExperimentConfig(file, kMappers); },
                   {"exp.yaml:5", "unknown key 'methods[0].resolutoin_m'"});
  file = WriteConfig(dir, "experiment: x\ndatasets:\n  - {name: a, generate: scene.yaml}\n"
                          "methods:\n  - {mapper: kinectfusion}\n");
  ExpectInputError([&] { LoadExperimentConfig(file, kMappers); },
                   {"exp.yaml:5", "unknown mapper 'kinectfusion'", "octomap"});
  file = WriteConfig(dir, "experiment: x\ndatasets:\n  - {name: a, sequence: /no/such/folder}\n"
                          "methods:\n  - {mapper: voxel}\n");
  ExpectInputError([&] { LoadExperimentConfig(file, kMappers); },
                   {"exp.yaml:3", "/no/such/folder", "not found"});
  file = WriteConfig(dir, "experiment: x\ndatasets:\n  - {name: a, generate: scene.yaml}\n"
                          "methods:\n  - {mapper: voxel}\nmetrics: [geometry, speed]\n");
  ExpectInputError([&] { LoadExperimentConfig(file, kMappers); },
                   {"exp.yaml:6", "unknown metric 'speed'"});
  file = WriteConfig(dir, "experiment: x\ndatasets: [\n");
  ExpectInputError([&] { LoadExperimentConfig(file, kMappers); }, {"exp.yaml:", "malformed YAML"});
  file = WriteConfig(dir, "experiment: x\ndatasets:\n  - {name: a, generate: scene.yaml}\n"
                          "methods:\n  - {mapper: voxel}\n  - {mapper: voxel}\n");
  ExpectInputError([&] { LoadExperimentConfig(file, kMappers); }, {"both named 'voxel'"});
}

TEST(ExperimentConfig, EvaluationBlockScoresRunsAndEntersTheirHash) {
  TempDir dir;
  const std::string base =
      "experiment: x\ndatasets:\n  - {name: a, generate: scene.yaml}\nmethods:\n  - {mapper: voxel}\n";
  const ExperimentConfig plain = LoadExperimentConfig(WriteConfig(dir, base), kMappers);
  // The defaults are spelled out in every run: a change of eval's defaults re-runs.
  EXPECT_EQ(plain.Runs()[0].Resolved()["evaluation"]["geometry"]["completeness_elements"].as<std::string>(),
            "extent");
  EXPECT_EQ(plain.Runs()[0].Resolved()["evaluation"]["geometry"]["precision_elements"].as<std::string>(),
            "extent");
  EXPECT_EQ(plain.Runs()[0].Resolved()["evaluation"]["geometry"]["extent_samples"].as<int>(), 32);
  const ExperimentConfig centres = LoadExperimentConfig(
      WriteConfig(dir, base + "evaluation: {geometry: {precision_elements: centres}}\n"), kMappers);
  EXPECT_NE(centres.Runs()[0].Hash(), plain.Runs()[0].Hash());
  EXPECT_EQ(ReadEvaluationOptions(centres.Runs()[0].evaluation, "x").geometry.precision_elements,
            PrecisionElements::kCentres);
  ExpectInputError(
      [&] {
        LoadExperimentConfig(WriteConfig(dir, base + "evaluation: {geometry: {precision_elements: discs}}\n"),
                             kMappers);
      },
      {"exp.yaml:6", "precision_elements", "'discs'", "extent, centres"});
  ExpectInputError(
      [&] {
        LoadExperimentConfig(WriteConfig(dir, base + "evaluation: {geometry: {extent_samples: 0}}\n"), kMappers);
      },
      {"exp.yaml:6", "evaluation.geometry.extent_samples"});
  const ExperimentConfig custom = LoadExperimentConfig(
      WriteConfig(dir, base + "evaluation:\n  geometry: {thresholds_m: [0.03, 0.1], completeness_elements: centres}\n"
                              "  class_area: {method: element_sum}\n"),
      kMappers);
  const RunSpec run = custom.Runs()[0];
  EXPECT_NE(run.Hash(), plain.Runs()[0].Hash());
  const EvaluationOptions o = ReadEvaluationOptions(run.evaluation, "x");
  EXPECT_EQ(o.geometry.thresholds_m, (std::vector<double>{0.03, 0.1}));
  EXPECT_EQ(o.geometry.completeness_elements, CompletenessElements::kCentres);
  EXPECT_EQ(o.class_area.method, ClassAreaMethod::kElementSum);
  EXPECT_TRUE(o.semantics.add_element_radius);  // untouched defaults
  ExpectInputError(
      [&] {
        LoadExperimentConfig(WriteConfig(dir, base + "evaluation:\n  geometry: {thresholds_m: [0.05, 0.01]}\n"),
                             kMappers);
      },
      {"exp.yaml:7", "evaluation.geometry.thresholds_m must be strictly increasing"});
  ExpectInputError(
      [&] { LoadExperimentConfig(WriteConfig(dir, base + "evaluation: {semantics: {match: 1}}\n"), kMappers); },
      {"exp.yaml:6", "unknown key", "match"});
  ExpectInputError(
      [&] {
        LoadExperimentConfig(WriteConfig(dir, base + "evaluation: {class_area: {method: pixels}}\n"), kMappers);
      },
      {"exp.yaml:6", "pixels"});
  const ExperimentConfig fusion = LoadExperimentConfig(
      WriteConfig(dir, base + "evaluation: {fusion: {max_frames: 5, match_distance_m: 0.1}}\n"), kMappers);
  const EvaluationOptions f = ReadEvaluationOptions(fusion.Runs()[0].evaluation, "x");
  EXPECT_EQ(f.fusion.max_frames, 5u);
  EXPECT_EQ(f.fusion.match_distance_m, 0.1);
  EXPECT_NE(fusion.Runs()[0].Hash(), plain.Runs()[0].Hash());
  ExpectInputError(
      [&] { LoadExperimentConfig(WriteConfig(dir, base + "evaluation: {fusion: {max_frames: 0}}\n"), kMappers); },
      {"exp.yaml:6", "evaluation.fusion.max_frames"});
  ExpectInputError(
      [&] {
        LoadExperimentConfig(WriteConfig(dir, base + "evaluation: {fusion: {match_distance_m: -1}}\n"), kMappers);
      },
      {"exp.yaml:6", "evaluation.fusion.match_distance_m"});
}

// camera: of a sequence dataset (a TUM or ICL-NUIM folder recorded with another sensor): a preset
// name or a preset file beside the config, checked when the config is read, and part of the hash
// only when given (runs of configs without it keep their hash).
TEST(ExperimentConfig, SequenceDatasetCameraIsAPresetOrAFileBesideTheConfig) {
  TempDir dir;
  std::filesystem::create_directories(dir / "seq");
  const auto config = [&](const std::string& camera) {
    return LoadExperimentConfig(
        WriteConfig(dir, "experiment: x\ndatasets:\n  - {name: a, sequence: seq, format: tum" +
                             camera + "}\nmethods:\n  - {mapper: voxel}\n"),
        kMappers);
  };
  const RunSpec plain = config("").Runs()[0];
  EXPECT_FALSE(plain.Resolved()["dataset"]["camera"].IsDefined());
  const RunSpec preset = config(", camera: tum_fr2").Runs()[0];
  EXPECT_EQ(preset.dataset.camera, "tum_fr2");
  EXPECT_EQ(preset.Resolved()["dataset"]["camera"].as<std::string>(), "tum_fr2");
  EXPECT_NE(preset.Hash(), plain.Hash());
  WriteTextFile(dir / "cams" / "d435.yaml",
                "camera: {fx: 380, fy: 380, cx: 319.5, cy: 239.5, width: 640, height: 480}\n"
                "depth_scale: 1000\n");
  const RunSpec file = config(", camera: cams/d435.yaml").Runs()[0];
  EXPECT_EQ(fs::path(file.dataset.camera), fs::absolute(dir / "cams" / "d435.yaml"));
  ExpectInputError([&] { config(", camera: cams/missing.yaml"); },
                   {"exp.yaml:3", "datasets[0].camera", "missing.yaml"});
  ExpectInputError(
      [&] {
        LoadExperimentConfig(WriteConfig(dir, "experiment: x\ndatasets:\n  - {name: a, generate: "
                                              "scene.yaml, camera: tum_fr1}\nmethods:\n"
                                              "  - {mapper: voxel}\n"),
                             kMappers);
      },
      {"exp.yaml:3", "camera applies to sequence datasets"});
}

TEST(ExperimentConfig, PoseSourceChoosesTheTrajectoryAndEntersTheRunHash) {
  TempDir dir;
  WriteTextFile(dir / "drifting.yaml",
                "scene: flat_seabed\npose_drift: {translation_sigma_m_per_sqrt_m: 0.01}\n");
  const auto config = [&](const std::string& dataset) {
    return WriteConfig(dir, "experiment: x\ndatasets:\n  - " + dataset +
                                "\nmethods:\n  - {mapper: voxel}\n  - {mapper: surfel}\n");
  };
  const ExperimentConfig plain = LoadExperimentConfig(config("{name: a, generate: drifting.yaml}"), kMappers);
  EXPECT_EQ(plain.datasets[0].pose_source, PoseSource::kGroundTruth) << "the default";
  const ExperimentConfig explicit_gt = LoadExperimentConfig(
      config("{name: a, generate: drifting.yaml, pose_source: groundtruth}"), kMappers);
  EXPECT_EQ(explicit_gt.Runs()[0].Hash(), plain.Runs()[0].Hash())
      << "spelling out the default must not re-run old runs";
  EXPECT_FALSE(plain.Runs()[0].Resolved()["dataset"]["pose_source"].IsDefined());

  const ExperimentConfig odometry = LoadExperimentConfig(
      config("{name: a, generate: drifting.yaml, pose_source: odometry}"), kMappers);
  ASSERT_EQ(odometry.Runs().size(), 2u);
  for (const RunSpec& run : odometry.Runs()) {
    SCOPED_TRACE(run.method.name);
    EXPECT_EQ(run.dataset.pose_source, PoseSource::kOdometry) << "every method of the dataset";
    EXPECT_EQ(run.Resolved()["dataset"]["pose_source"].as<std::string>(), "odometry");
  }
  EXPECT_NE(odometry.Runs()[0].Hash(), plain.Runs()[0].Hash());
  EXPECT_NE(odometry.Runs()[1].Hash(), plain.Runs()[1].Hash());

  // A bad value, and odometry where there is none, name the file and the line.
  ExpectInputError(
      [&] { LoadExperimentConfig(config("{name: a, generate: drifting.yaml, pose_source: vio}"), kMappers); },
      {"exp.yaml:3", "datasets[0].pose_source: unknown pose source 'vio' (valid: groundtruth, odometry)"});
  ExpectInputError(
      [&] { LoadExperimentConfig(config("{name: a, generate: drifting.yaml, pose_source: [odometry]}"), kMappers); },
      {"exp.yaml:3", "pose_source has the wrong type"});
  ExpectInputError(
      [&] { LoadExperimentConfig(config("{name: a, generate: scene.yaml, pose_source: odometry}"), kMappers); },
      {"exp.yaml:3", "pose_source: odometry", "scene.yaml", "pose_drift"});
  // An override that adds the drift is enough.
  const ExperimentConfig overridden = LoadExperimentConfig(
      config("{name: a, generate: scene.yaml, pose_source: odometry, "
             "overrides: {pose_drift.yaw_sigma_rad_per_sqrt_m: 0.001}}"),
      kMappers);
  EXPECT_EQ(overridden.datasets[0].pose_source, PoseSource::kOdometry);
  fs::create_directories(dir / "seq");
  ExpectInputError(
      [&] {
        LoadExperimentConfig(config("{name: a, sequence: " + (dir / "seq").string() + ", pose_source: odometry}"),
                             kMappers);
      },
      {"exp.yaml:3", "odometry.txt"});
}

RunSpec SmallRun(std::uint64_t seed, double resolution) {
  RunSpec r;
  r.experiment = "e";
  r.dataset.name = "d";
  r.method.name = "m";
  r.method.mapper = "voxel";
  r.method.options["resolution_m"] = resolution;
  r.seed = seed;
  return r;
}

TEST(RunStore, CommittedRunsAreCompleteAndHashChecked) {
  TempDir dir;
  const RunSpec run = SmallRun(1, 0.05);
  EXPECT_EQ(InspectRun(dir.path(), run), RunState::kMissing);
  {
    RunStaging staging(dir.path(), run);
    WriteTextFile(staging.folder() / "metrics.json", "{}");
    EXPECT_EQ(InspectRun(dir.path(), run), RunState::kMissing) << "staging is not a run";
    EXPECT_TRUE(FindCompleteRuns(dir.path()).empty());
  }  // not committed: a crash leaves nothing that looks complete
  EXPECT_FALSE(fs::exists(dir.path() / "e" / "d" / "m" / "1"));
  {
    RunStaging staging(dir.path(), run);
    staging.Commit();
  }
  EXPECT_EQ(InspectRun(dir.path(), run), RunState::kComplete);
  EXPECT_TRUE(fs::exists(dir.path() / "e" / "d" / "m" / "1" / "config.resolved.yaml"));
  EXPECT_EQ(InspectRun(dir.path(), SmallRun(1, 0.1)), RunState::kDifferentConfig);
  ExpectInputError([&] { RunStaging other(dir.path(), SmallRun(1, 0.1)); }, {"already exists"});
  {
    RunStaging replace(dir.path(), SmallRun(1, 0.1), /*replace_existing=*/true);
    replace.Commit();
  }
  EXPECT_EQ(InspectRun(dir.path(), SmallRun(1, 0.1)), RunState::kComplete);
  ASSERT_EQ(FindCompleteRuns(dir.path()).size(), 1u);
}

TEST(RunStore, ShardsPartitionTheMatrix) {
  std::vector<RunSpec> runs;
  for (std::uint64_t s = 1; s <= 11; ++s) runs.push_back(SmallRun(s, 0.05));
  std::multiset<std::string> seen;
  for (int i = 1; i <= 4; ++i) {
    for (const RunSpec& r : SelectShard(runs, ParseShard(std::to_string(i) + "/4"))) {
      seen.insert(r.Hash());
    }
  }
  std::multiset<std::string> all;
  for (const RunSpec& r : runs) all.insert(r.Hash());
  EXPECT_EQ(seen, all) << "union of shards = full matrix, each run once";
  ExpectInputError([] { ParseShard("5/4"); }, {"5/4"});
  ExpectInputError([] { ParseShard("0/4"); }, {"0/4"});
  ExpectInputError([] { ParseShard("two/4"); }, {"two/4"});
}

}  // namespace
}  // namespace reefmap
