// The experiment runner end to end on a tiny generated room: resume, shards, stale folders.

#include <set>

#include <gtest/gtest.h>

#include "reefmap/experiments/mapper_registry.h"
#include "reefmap/experiments/runner.h"
#include "support/expect_error.h"
#include "support/temp_dir.h"

namespace reefmap {
namespace {

namespace fs = std::filesystem;
using testing::ExpectInputError;
using testing::TempDir;
using testing::WriteTextFile;

// 6 frames of the indoor room at 80x60, and a config of two methods × two seeds.
fs::path WriteTinyExperiment(const TempDir& dir, double voxel_size_m = 0.1) {
  WriteTextFile(dir / "room.yaml", R"(
scene: indoor_room
scene_options: {blue_objects: 2, other_objects: 2}
seed: 1
camera: {fx: 66, fy: 66, cx: 39.5, cy: 29.5, width: 80, height: 60}
trajectory: {type: orbit, frames: 6, rate_hz: 10, centre_m: [0, 0, 0.3], radius_m: 1.5, height_above_m: 1.0, revolutions: 0.25}
)");
  WriteTextFile(dir / "exp.yaml", R"(
experiment: tiny
datasets:
  - {name: room, generate: room.yaml}
methods:
  - {name: surfel, mapper: surfel, options: {superpixels: {grid_size_px: 4, min_valid_depth_pixels: 8}}}
  - {name: voxel, mapper: voxel, options: {voxel_size_m: )" + std::to_string(voxel_size_m) +
                                  R"(, truncation_distance_m: 0.3}}
seeds: [1, 2]
metrics: [runtime, semantics, trajectory]   # geometry is covered by the quickstart smoke run
)");
  return dir / "exp.yaml";
}

RunnerOptions Quiet(const fs::path& root) {
  RunnerOptions o;
  o.runs_root = root;
  o.show_progress = false;
  return o;
}

std::set<std::string> RunFolders(const fs::path& root) {
  std::set<std::string> out;
  for (const fs::path& p : FindCompleteRuns(root)) out.insert(fs::relative(p, root).string());
  return out;
}

TEST(Runner, WritesTheFixedLayoutAndResumes) {
  TempDir dir;
  const ExperimentConfig config = LoadExperimentConfig(WriteTinyExperiment(dir), MapperNames());
  const RunnerSummary first = RunExperiment(config, Quiet(dir / "runs"));
  EXPECT_TRUE(first.failures.empty()) << first.failures.front();
  EXPECT_EQ(first.completed, 4u);
  const fs::path run = dir / "runs" / "tiny" / "room" / "surfel" / "1";
  for (const char* f : {"config.resolved.yaml", "metrics.json", "timings.csv", "map.ply", "log.txt", "run.json"}) {
    EXPECT_TRUE(fs::exists(run / f)) << f;
  }
  // The resolved config lists every mapper option, defaults included.
  const YAML::Node resolved = YAML::LoadFile((run / "config.resolved.yaml").string());
  EXPECT_EQ(resolved["method"]["options"]["superpixels"]["grid_size_px"].as<int>(), 4);
  EXPECT_TRUE(resolved["method"]["options"]["fusion"]["max_normal_angle_deg"].IsDefined());

  const RunnerSummary second = RunExperiment(config, Quiet(dir / "runs"));
  EXPECT_EQ(second.completed, 0u);
  EXPECT_EQ(second.skipped, 4u) << "complete runs with the same config are skipped";

  const ResultsTable table = CollectResultsTable({dir / "runs"});
  ASSERT_EQ(table.rows.size(), 2u);  // (room, surfel), (room, voxel), two seeds each
  EXPECT_EQ(table.columns.size(), DefaultTableColumns().size());

  // A table block picks columns (standard names or any metrics.json pointer) and rows.
  WriteTextFile(dir / "layout.yaml", testing::ReadTextFile(dir / "exp.yaml") + R"(table:
  rows: method
  metrics:
    - frame time
    - {name: frames, pointer: /runtime/num_frames, better: higher, decimals: 0}
)");
  const ExperimentConfig layout = LoadExperimentConfig(dir / "layout.yaml", MapperNames());
  const ResultsTable picked = CollectResultsTable({dir / "runs"}, layout.table);
  ASSERT_EQ(picked.columns.size(), 2u);
  EXPECT_EQ(picked.columns[0].name, "frame time");
  EXPECT_EQ(picked.key_headers, std::vector<std::string>{"method"});
  ASSERT_EQ(picked.rows.size(), 2u);
  EXPECT_EQ(picked.rows[0].values[1], (std::vector<double>{6.0, 6.0}));  // 6 frames, both seeds
  const std::string markdown = RenderTable(picked, TableFormat::kMarkdown);
  EXPECT_NE(markdown.find("| method | frame time [ms] ↓ | frames ↑ |"), std::string::npos) << markdown;
  // Unknown column names and malformed column maps name the file and line.
  WriteTextFile(dir / "bad.yaml", testing::ReadTextFile(dir / "exp.yaml") + "table: {metrics: [acuracy]}\n");
  ExpectInputError([&] { LoadExperimentConfig(dir / "bad.yaml", MapperNames()); },
                   {"bad.yaml:10", "unknown column 'acuracy'", "accuracy"});
  WriteTextFile(dir / "bad2.yaml", testing::ReadTextFile(dir / "exp.yaml") +
                                       "table: {metrics: [{name: x, pointer: runtime}]}\n");
  ExpectInputError([&] { LoadExperimentConfig(dir / "bad2.yaml", MapperNames()); },
                   {"bad2.yaml", "JSON pointer"});
}

TEST(Runner, UnionOfShardsEqualsTheFullRun) {
  TempDir dir;
  const ExperimentConfig config = LoadExperimentConfig(WriteTinyExperiment(dir), MapperNames());
  std::set<std::string> sharded;
  for (int i = 1; i <= 3; ++i) {
    RunnerOptions o = Quiet(dir / ("shard" + std::to_string(i)));
    o.shard = ParseShard(std::to_string(i) + "/3");
    RunExperiment(config, o);
    for (const std::string& f : RunFolders(o.runs_root)) EXPECT_TRUE(sharded.insert(f).second) << f;
  }
  RunExperiment(config, Quiet(dir / "full"));
  EXPECT_EQ(sharded, RunFolders(dir / "full"));
  // `reefmap table` over the shard folders sees every run once.
  const ResultsTable merged =
      CollectResultsTable({dir / "shard1", dir / "shard2", dir / "shard3"});
  EXPECT_EQ(merged.rows.size(), 2u);
}

TEST(Runner, RefusesARunFolderFromADifferentConfig) {
  TempDir dir;
  RunExperiment(LoadExperimentConfig(WriteTinyExperiment(dir, 0.1), MapperNames()), Quiet(dir / "runs"));
  const ExperimentConfig changed = LoadExperimentConfig(WriteTinyExperiment(dir, 0.2), MapperNames());
  ExpectInputError([&] { RunExperiment(changed, Quiet(dir / "runs")); },
                   {"tiny/room/voxel/1", "different config", "--replace-changed"});
  RunnerOptions replace = Quiet(dir / "runs");
  replace.replace_changed = true;
  const RunnerSummary s = RunExperiment(changed, replace);
  EXPECT_EQ(s.completed, 2u) << "only the changed voxel runs are redone";
  EXPECT_EQ(s.skipped, 2u);
}

}  // namespace
}  // namespace reefmap
