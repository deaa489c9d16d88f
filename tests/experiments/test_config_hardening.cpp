// A hostile experiment config fails when it loads, naming the file, the line and the limit:
// folder names that leave runs/, matrices of millions of runs, alias bombs, duplicate keys;
// and, before the first run (preflight.h), unknown method options, overrides a scene spec
// rejects, absurd resolutions and frame counts.

#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "reefmap/core/resource_limits.h"
#include "reefmap/experiments/experiment_config.h"
#include "reefmap/experiments/mapper_registry.h"
#include "reefmap/experiments/preflight.h"
#include "reefmap/experiments/runner.h"
#include "support/expect_error.h"
#include "support/temp_dir.h"

namespace reefmap {
namespace {

namespace fs = std::filesystem;
using testing::ExpectInputError;
using testing::TempDir;
using testing::WriteTextFile;

constexpr const char* kRoom = R"(scene: indoor_room
seed: 1
camera: {fx: 66, fy: 66, cx: 39.5, cy: 29.5, width: 80, height: 60}
trajectory: {type: orbit, frames: 4, rate_hz: 10, centre_m: [0, 0, 0.3], radius_m: 1.5, height_above_m: 1.0, revolutions: 0.2}
)";

fs::path WriteConfig(const TempDir& dir, const std::string& body) {
  WriteTextFile(dir / "room.yaml", kRoom);
  WriteTextFile(dir / "exp.yaml", body);
  return dir / "exp.yaml";
}

ExperimentConfig Load(const fs::path& file) { return LoadExperimentConfig(file, MapperNames()); }

TEST(ConfigHardening, NamesThatLeaveTheRunsFolderAreRefusedAtTheirLine) {
  TempDir dir;
  const std::string methods = "methods: [{mapper: voxel}]\n";
  for (const auto& [body, line] : std::vector<std::pair<std::string, std::string>>{
           {"experiment: ..\ndatasets: [{name: r, generate: room.yaml}]\n" + methods, "exp.yaml:1"},
           {"experiment: e\ndatasets:\n  - {name: ., generate: room.yaml}\n" + methods, "exp.yaml:3"},
           {"experiment: e\ndatasets: [{name: r, generate: room.yaml}]\nmethods:\n  - {name: .cache, mapper: voxel}\n",
            "exp.yaml:4"},
           {"experiment: e\ndatasets: [{name: '../../x', generate: room.yaml}]\n" + methods, "exp.yaml:2"}}) {
    SCOPED_TRACE(body);
    const fs::path file = WriteConfig(dir, body);
    ExpectInputError([&] { Load(file); }, {line, "cannot name a folder"});
  }
  // Other characters become '_' and the name stays inside runs/.
  const ExperimentConfig c = Load(WriteConfig(
      dir, "experiment: e\ndatasets: [{name: 'a/../b', generate: room.yaml}]\n" + methods));
  EXPECT_EQ(c.datasets[0].name, "a_.._b");
}

TEST(ConfigHardening, TheMatrixIsBoundedBeforeItIsBuilt) {
  TempDir dir;
  // 10^12 variants of keys nobody knows: refused at the sweep's line, nothing expanded.
  std::string values = "[";
  for (int i = 0; i < 1000000; i += 1000) values += std::to_string(i) + (i + 1000 < 1000000 ? ", " : "]");
  std::string sweep = "{";
  for (int k = 0; k < 4; ++k) sweep += std::string(k ? ", " : "") + "bogus" + std::to_string(k) + ": " + values;
  sweep += "}";
  ExpectInputError([&] {
    Load(WriteConfig(dir, "experiment: e\ndatasets:\n  - name: r\n    generate: room.yaml\n    sweep: " +
                              sweep + "\nmethods: [{mapper: voxel}]\n"));
  }, {"exp.yaml:5", "max_runs", "limits: {max_runs"});
  ExpectInputError([&] {
    Load(WriteConfig(dir, "experiment: e\ndatasets: [{name: r, generate: room.yaml}]\n"
                          "methods: [{mapper: voxel}]\nrepeats: 2147483647\n"));
  }, {"exp.yaml:4", "repeats", "max_runs"});
  // datasets × methods × seeds: each list is small, the product is not.
  ExpectInputError([&] {
    Load(WriteConfig(dir, "experiment: e\nlimits: {max_runs: 20}\n"
                          "datasets: [{name: r, generate: room.yaml, sweep: {seed: [1, 2, 3]}}]\n"
                          "methods: [{mapper: voxel, sweep: {options.voxel_size_m: [0.1, 0.2]}}]\n"
                          "seeds: [1, 2, 3, 4]\n"));
  }, {"6 dataset × method pairs (3 datasets, 2 methods) × 4 seeds = 24 runs", "max_runs = 20"});
  // The config's limits block raises the limit.
  const ExperimentConfig c = Load(WriteConfig(
      dir, "experiment: e\nlimits: {max_runs: 24}\n"
           "datasets: [{name: r, generate: room.yaml, sweep: {seed: [1, 2, 3]}}]\n"
           "methods: [{mapper: voxel, sweep: {options.voxel_size_m: [0.1, 0.2]}}]\nseeds: [1, 2, 3, 4]\n"));
  EXPECT_EQ(c.Runs().size(), 24u);
  ExpectInputError([&] {
    Load(WriteConfig(dir, "experiment: e\nlimits: {max_runs: 10, bogus: 1}\n"
                          "datasets: [{name: r, generate: room.yaml}]\nmethods: [{mapper: voxel}]\n"));
  }, {"exp.yaml:2", "limits.bogus"});
}

TEST(ConfigHardening, AliasBombsDuplicateKeysAndSecondDocumentsAreRefused) {
  TempDir dir;
  std::string bomb = "definitions:\n  a0: &a0 [x, x, x, x, x, x, x, x, x, x]\n";
  for (int i = 1; i < 10; ++i) {
    bomb += "  a" + std::to_string(i) + ": &a" + std::to_string(i) + " [";
    for (int k = 0; k < 10; ++k) bomb += std::string(k ? ", " : "") + "*a" + std::to_string(i - 1);
    bomb += "]\n";
  }
  ExpectInputError([&] {
    Load(WriteConfig(dir, bomb + "experiment: e\ndatasets: [{name: r, generate: room.yaml}]\n"
                                 "methods: [{mapper: voxel, options: {x: *a9}}]\n"));
  }, {"exp.yaml:", "max_yaml_nodes"});
  ExpectInputError([&] {
    Load(WriteConfig(dir, "experiment: e\ndatasets: [{name: r, generate: room.yaml}]\n"
                          "methods: [{mapper: voxel}]\nexperiment: f\n"));
  }, {"exp.yaml:4", "duplicate key 'experiment'"});
  ExpectInputError([&] {
    Load(WriteConfig(dir, "experiment: e\ndatasets: [{name: r, generate: room.yaml}]\n"
                          "methods: [{mapper: voxel}]\n---\nexperiment: f\n"));
  }, {"second YAML document"});
}

TEST(ConfigHardening, PreflightNamesTheConfigLineOfABadOptionBeforeAnythingRuns) {
  TempDir dir;
  const fs::path file = WriteConfig(dir, R"(experiment: e
datasets:
  - {name: r, generate: room.yaml}
methods:
  - {name: fine, mapper: voxel, options: {voxel_size_m: 0.1}}
  - name: s
    mapper: voxel
    options:
      voxel_size_m: 0.1
      bogus: 3
seeds: [1]
)");
  RunnerOptions options;
  options.runs_root = dir / "runs";
  options.show_progress = false;
  ExpectInputError([&] { RunExperiment(Load(file), options); },
                   {"exp.yaml:10", "unknown key 'methods[s].options.bogus'"});
  EXPECT_FALSE(fs::exists(dir / "runs" / ".cache")) << "no dataset was generated";
  EXPECT_FALSE(fs::exists(dir / "runs" / "e")) << "no run started";
  // An invalid value, at its own line.
  const fs::path invalid = WriteConfig(dir, "experiment: e\ndatasets: [{name: r, generate: room.yaml}]\n"
                                            "methods:\n  - name: v\n    mapper: voxel\n"
                                            "    options:\n      voxel_size_m: -1\n");
  ExpectInputError([&] { PreflightExperiment(Load(invalid)); }, {"exp.yaml:7", "voxel_size_m"});
}

TEST(ConfigHardening, PreflightBlamesAnOverrideOnTheConfigNotTheSpec) {
  TempDir dir;
  const fs::path file = WriteConfig(dir, R"(experiment: e
datasets:
  - name: r
    generate: room.yaml
    overrides:
      trajectory.frames: 3
      trajectory.bogus: 1
methods: [{mapper: voxel}]
)");
  ExpectInputError([&] { PreflightExperiment(Load(file)); },
                   {"exp.yaml:7", "datasets[r].overrides.trajectory.bogus", "room.yaml rejects it"});
  const fs::path frames = WriteConfig(dir, R"(experiment: e
datasets:
  - name: r
    generate: room.yaml
    overrides: {trajectory.frames: 1000000}
methods: [{mapper: voxel}]
)");
  ExpectInputError([&] { PreflightExperiment(Load(frames)); },
                   {"exp.yaml:5", "max_generated_frames"});
}

TEST(ConfigHardening, PreflightRefusesMapsThatCannotFitInMemory) {
  TempDir dir;
  // The quickstart's room: 40 frames at 320x240.
  WriteTextFile(dir / "big.yaml", R"(scene: indoor_room
camera: {fx: 262.5, fy: 262.5, cx: 159.5, cy: 119.5, width: 320, height: 240}
trajectory: {type: orbit, frames: 40, rate_hz: 10, centre_m: [0, 0, 0.3], radius_m: 1.5, height_above_m: 1.0, revolutions: 0.5}
)");
  for (const std::string& method :
       {std::string("{name: fine, mapper: voxel, options: {voxel_size_m: 0.0001}}"),
        std::string("{name: band, mapper: voxel, options: {truncation_distance_m: 1000, max_depth_m: 1000}}"),
        std::string("{name: octo, mapper: octomap, options: {resolution_m: 0.0001}}")}) {
    SCOPED_TRACE(method);
    const fs::path file = WriteConfig(dir, "experiment: e\ndatasets: [{name: r, generate: big.yaml}]\n"
                                           "methods:\n  - " + method + "\n");
    ExpectInputError([&] { PreflightExperiment(Load(file)); },
                     {"exp.yaml:4", "GB", "max_map_memory_gb", "--limit max_map_memory_gb"});
  }
  // The quickstart's own methods pass.
  const fs::path ok = WriteConfig(dir, "experiment: e\ndatasets: [{name: r, generate: room.yaml}]\n"
                                       "methods:\n  - {mapper: voxel}\n  - {mapper: octomap}\n  - {mapper: surfel}\n");
  PreflightExperiment(Load(ok));
}

}  // namespace
}  // namespace reefmap

namespace reefmap {
namespace {

// The limits' defaults must not refuse what reefmap ships.
TEST(ConfigHardening, EveryShippedExperimentPassesPreflight) {
  std::size_t checked = 0;
  for (const auto& e : std::filesystem::directory_iterator(std::filesystem::path(REEFMAP_SOURCE_DIR) /
                                                           "experiments" / "configs")) {
    if (e.path().extension() != ".yaml") continue;
    SCOPED_TRACE(e.path().string());
    PreflightExperiment(Load(e.path()));
    ++checked;
  }
  EXPECT_GE(checked, 3u);
}

}  // namespace
}  // namespace reefmap

#include "reefmap/datasets/sequence_reader.h"
#include "reefmap/experiments/generate/generate_sequence.h"
#include "reefmap/experiments/generate/generator_spec.h"
#include "reefmap/experiments/map_sequence.h"

namespace reefmap {
namespace {

// The estimate is an upper bound of what a real map takes, and does not shrink with the grid.
TEST(MapMemoryEstimate, BoundsTheMapsOfRealRunsAndScalesWithTheGrid) {
  TempDir dir;
  WriteTextFile(dir / "room.yaml", kRoom);
  const GeneratorSpec spec = LoadGeneratorSpec(dir / "room.yaml", YAML::Node(), std::nullopt);
  GenerateOptions quiet;
  quiet.show_progress = false;
  GenerateSequence(spec, dir / "seq", quiet);
  auto reader = OpenSequence(dir / "seq");
  ObservedRegion region;
  region.camera = spec.camera;
  const Trajectory path = MakeTrajectory(spec.trajectory);
  region.frames = path.size();
  region.path_min_m = region.path_max_m = path.front().T.translation();
  for (const StampedPose& p : path) {
    region.path_min_m = region.path_min_m.cwiseMin(p.T.translation());
    region.path_max_m = region.path_max_m.cwiseMax(p.T.translation());
  }
  for (const auto& [mapper, key] : std::vector<std::pair<std::string, std::string>>{
           {"voxel", "voxel_size_m"}, {"octomap", "resolution_m"}}) {
    double previous = 0.0;
    for (const double cell : {0.2, 0.1, 0.05}) {
      SCOPED_TRACE(mapper + " " + std::to_string(cell));
      YAML::Node options;
      options[key] = cell;
      if (mapper == "voxel") options["truncation_distance_m"] = 2.0 * cell;
      CreatedMapper created = CreateMapper(mapper, options, YAML::Node(), {dir / "exp.yaml", ""},
                                           MapperContext{reader->info().camera, reader->info().classes, 1});
      MapSequenceOptions map_options;
      map_options.show_progress = false;
      MapSequence(*reader, *created.mapper, map_options);
      const double actual = static_cast<double>(created.mapper->Stats().map_bytes);
      const double estimate = EstimateMapMemory(mapper, created.resolved["options"], region).bytes;
      EXPECT_GT(actual, 0.0);
      EXPECT_GE(estimate, actual);
      // A finer grid never needs less (the estimate is the smaller of two bounds: the region's
      // surface band and what the frames can touch, so it grows until the frames bound it).
      if (previous > 0.0) {
        EXPECT_GE(estimate, previous);
      }
      previous = estimate;
    }
  }
  // Surfel maps have no grid: no estimate (they are bounded by the measured memory).
  EXPECT_EQ(EstimateMapMemory("surfel", YAML::Node(), region).bytes, 0.0);
}

}  // namespace
}  // namespace reefmap
