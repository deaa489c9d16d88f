// The experiment runner end to end on a tiny generated room: resume, shards, stale folders.

#include <cmath>
#include <fstream>
#include <iterator>
#include <map>
#include <regex>
#include <set>

#include <gtest/gtest.h>

#include "reefmap/eval/report/metrics_report.h"
#include "reefmap/eval/runtime/runtime_metrics.h"
#include "reefmap/experiments/build_info.h"
#include "reefmap/experiments/generate/generator_spec.h"
#include "reefmap/experiments/mapper_registry.h"
#include "reefmap/experiments/run_store.h"
#include "reefmap/experiments/runner.h"
#include "support/expect_error.h"
#include "support/temp_dir.h"

namespace reefmap {
namespace {

namespace fs = std::filesystem;
using testing::ExpectContains;
using testing::ExpectInputError;
using testing::TempDir;
using testing::WriteTextFile;

// The indoor room at 80x60 seen from an orbit of `frames` frames and `revolutions` turns, with
// `extra` appended to the spec.
void WriteTinyRoom(const fs::path& file, int frames, double revolutions, const std::string& extra = "") {
  WriteTextFile(file, R"(
scene: indoor_room
scene_options: {blue_objects: 2, other_objects: 2}
seed: 1
camera: {fx: 66, fy: 66, cx: 39.5, cy: 29.5, width: 80, height: 60}
trajectory: {type: orbit, frames: )" + std::to_string(frames) +
                        ", rate_hz: 10, centre_m: [0, 0, 0.3], radius_m: 1.5, height_above_m: 1.0, revolutions: " +
                        std::to_string(revolutions) + "}\n" + extra);
}

// 6 frames of the indoor room, and a config of two methods × two seeds.
fs::path WriteTinyExperiment(const TempDir& dir, double voxel_size_m = 0.1) {
  WriteTinyRoom(dir / "room.yaml", 6, 0.25);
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

  // Each run records its wall time and threads for later estimates.
  for (const fs::path& folder : FindCompleteRuns(dir / "runs")) {
    RunTiming timing;
    ASSERT_TRUE(ReadRunTiming(folder, &timing)) << folder;
    EXPECT_GT(timing.wall_s, 0.0) << folder;
    EXPECT_GE(timing.threads, 1) << folder;
  }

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

// A run.json written by hand (not by RunStaging), with or without a timing.
void WriteRunJson(const fs::path& folder, const std::string& hash, double wall_s, int threads) {
  fs::create_directories(folder);
  std::string text = "{\"config_hash\": \"" + hash + "\", \"status\": \"complete\"";
  if (wall_s >= 0.0) {
    text += ", \"wall_s\": " + std::to_string(wall_s) + ", \"threads\": " + std::to_string(threads);
  }
  WriteTextFile(folder / "run.json", text + "}\n");
}

// A table of a config tabulates only runs of that config as it is now: after an option of one
// method changed, its old runs are left out (and named) rather than averaged with new ones,
// while the unchanged method's runs stay; without the config every complete run is tabled.
TEST(Runner, TableOfAConfigLeavesOutRunsOfAnotherConfig) {
  TempDir dir;
  const ExperimentConfig before = LoadExperimentConfig(WriteTinyExperiment(dir), MapperNames());
  ASSERT_TRUE(RunExperiment(before, Quiet(dir / "runs")).failures.empty());
  const ExperimentConfig after =
      LoadExperimentConfig(WriteTinyExperiment(dir, 0.2), MapperNames());  // voxel size changed
  const auto hashes = ExpectedRuns(after);
  ASSERT_EQ(hashes.size(), 4u);
  std::vector<std::string> left_out;
  const ResultsTable table = CollectResultsTable({dir / "runs"}, after.table, &hashes, &left_out);
  ASSERT_EQ(table.rows.size(), 1u);
  EXPECT_EQ(table.rows[0].keys, (std::vector<std::string>{"room", "surfel"}));
  EXPECT_EQ(left_out, (std::vector<std::string>{"tiny/room/voxel/1", "tiny/room/voxel/2"}));
  ExpectContains(DescribeLeftOutRuns(left_out), "left out 2 complete run(s) of another config");
  ExpectContains(DescribeLeftOutRuns(left_out), "--replace-changed");
  EXPECT_EQ(DescribeLeftOutRuns({}), "");
  // The config they ran with tables all four.
  const auto hashes_before = ExpectedRuns(before);
  left_out.clear();
  EXPECT_EQ(CollectResultsTable({dir / "runs"}, before.table, &hashes_before, &left_out).rows.size(),
            2u);
  EXPECT_TRUE(left_out.empty());
  EXPECT_EQ(CollectResultsTable({dir / "runs"}).rows.size(), 2u);
}

// A run's run.json says which build made it, and a table says when its runs come from several
// builds (or from a build with uncommitted changes), how many each.
TEST(Runner, RunsRecordTheirBuildAndTablesNameMixedBuilds) {
  TempDir dir;
  const ExperimentConfig config = LoadExperimentConfig(WriteTinyExperiment(dir), MapperNames());
  ASSERT_TRUE(RunExperiment(config, Quiet(dir / "runs")).failures.empty());
  const std::string commit = BuildCommit();
  ASSERT_FALSE(commit.empty());
  for (const fs::path& folder : FindCompleteRuns(dir / "runs")) {
    EXPECT_EQ(ReadRunCommit(folder), commit) << folder;
  }
  std::map<std::string, std::size_t> builds;
  CollectResultsTable({dir / "runs"}, TableSpec{}, nullptr, nullptr, &builds);
  EXPECT_EQ(builds, (std::map<std::string, std::size_t>{{commit, 4}}));

  // One run from another commit, one from before run.json recorded the build.
  const fs::path older = dir / "runs" / "tiny" / "room" / "voxel" / "2";
  const fs::path oldest = dir / "runs" / "tiny" / "room" / "surfel" / "2";
  for (const fs::path& f : {older, oldest}) {
    std::ifstream in(f / "run.json");
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::string field = "\"reefmap_commit\": \"" + commit + "\"";
    const std::size_t at = text.find(field);
    ASSERT_NE(at, std::string::npos) << text;
    text.replace(at, field.size(),
                 f == older ? "\"reefmap_commit\": \"0123456789ab\"" : "\"was_commit\": \"\"");
    WriteTextFile(f / "run.json", text);
  }
  EXPECT_EQ(ReadRunCommit(older), "0123456789ab");
  EXPECT_EQ(ReadRunCommit(oldest), "");
  EXPECT_EQ(RunExperiment(config, Quiet(dir / "runs")).skipped, 4u)
      << "the build is provenance, not part of the config: the runs stay complete";
  builds.clear();
  const ResultsTable table = CollectResultsTable({dir / "runs"}, TableSpec{}, nullptr, nullptr, &builds);
  EXPECT_EQ(table.rows.size(), 2u);
  EXPECT_EQ(builds, (std::map<std::string, std::size_t>{{commit, 2}, {"0123456789ab", 1}, {"", 1}}));
  const std::string note = DescribeBuilds(builds);
  ExpectContains(note, "3 builds");
  ExpectContains(note, "0123456789ab (1)");
  ExpectContains(note, commit + " (2)");
  ExpectContains(note, "not recorded (1)");

  EXPECT_EQ(DescribeBuilds({{"0123456789ab", 7}}), "") << "one clean build needs no note";
  EXPECT_EQ(DescribeBuilds({}), "");
  ExpectContains(DescribeBuilds({{"0123456789ab+modified", 3}}), "uncommitted changes");
}

// The hash covers the config as written; a mapper default that moved since a run is found in
// its config.resolved.yaml. Simulated here by editing what an older binary would have written.
TEST(Runner, RunsMadeWithOtherMapperDefaultsCountAsAnotherConfig) {
  TempDir dir;
  const ExperimentConfig config = LoadExperimentConfig(WriteTinyExperiment(dir), MapperNames());
  ASSERT_TRUE(RunExperiment(config, Quiet(dir / "runs")).failures.empty());
  const std::vector<RunSpec> runs = config.Runs();
  const RunSpec* surfel_1 = nullptr;
  for (const RunSpec& r : runs) {
    if (r.method.name == "surfel" && r.seed == 1) surfel_1 = &r;
  }
  ASSERT_NE(surfel_1, nullptr);
  const fs::path folder = dir / "runs" / surfel_1->RelativeFolder();
  const fs::path file = folder / "config.resolved.yaml";
  YAML::Node stored = YAML::LoadFile(file.string());
  const float gate = stored["method"]["options"]["fusion"]["max_normal_angle_deg"].as<float>();
  ASSERT_EQ(InspectRun(dir / "runs", *surfel_1), RunState::kComplete);

  // An option the older binary did not have is no difference (it keeps the old behaviour).
  stored["method"]["options"].remove("local_map_radius_m");
  WriteTextFile(file, YAML::Dump(stored) + "\n");
  EXPECT_EQ(InspectRun(dir / "runs", *surfel_1), RunState::kComplete);

  // A default that moved is: the sweep would refuse or redo it, the table leaves it out.
  stored["method"]["options"]["fusion"]["max_normal_angle_deg"] = gate + 7.0f;
  WriteTextFile(file, YAML::Dump(stored) + "\n");
  std::string hash, changed;
  EXPECT_EQ(InspectRun(dir / "runs", *surfel_1, &hash, &changed), RunState::kDifferentConfig);
  EXPECT_EQ(hash, surfel_1->Hash()) << "the config as written is the same";
  ExpectContains(changed, "fusion.max_normal_angle_deg");
  ExpectContains(changed, "→");
  auto expected = ExpectedRuns(config);
  std::vector<std::string> left_out;
  const ResultsTable table = CollectResultsTable({dir / "runs"}, config.table, &expected, &left_out);
  EXPECT_EQ(left_out, (std::vector<std::string>{"tiny/room/surfel/1"}));
  ASSERT_EQ(table.rows.size(), 2u);  // surfel keeps seed 2, voxel both
  // Without the options to compare the table goes by the hash alone.
  for (auto& entry : expected) entry.second.defaults.mapper_options = YAML::Node();
  left_out.clear();
  CollectResultsTable({dir / "runs"}, config.table, &expected, &left_out);
  EXPECT_TRUE(left_out.empty());
  // The sweep refuses it, naming the option, unless told to replace it.
  ExpectInputError([&] { RunExperiment(config, Quiet(dir / "runs")); },
                   {"made with other defaults", "fusion.max_normal_angle_deg",
                    "--replace-changed"});
  RunnerOptions replace = Quiet(dir / "runs");
  replace.replace_changed = true;
  EXPECT_EQ(RunExperiment(config, replace).completed, 1u);
  EXPECT_EQ(InspectRun(dir / "runs", *surfel_1), RunState::kComplete);
}

// The same for the semantics block, resolved for the classes the run had: a binary model's
// class_of_interest (a name, resolved against the sequence's classes) is no difference, a
// semantics default that moved is.
TEST(Runner, RunsMadeWithOtherSemanticsDefaultsCountAsAnotherConfig) {
  TempDir dir;
  WriteTinyRoom(dir / "room.yaml", 4, 0.2);
  WriteTextFile(dir / "exp.yaml", R"(
experiment: tiny_semantics
datasets:
  - {name: room, generate: room.yaml}
methods:
  - name: binary
    mapper: voxel
    options: {voxel_size_m: 0.1, truncation_distance_m: 0.3}
    semantics: {model: binary_logodds, class_of_interest: blue_object}
seeds: [1]
metrics: [runtime]
)");
  const ExperimentConfig config = LoadExperimentConfig(dir / "exp.yaml", MapperNames());
  ASSERT_TRUE(RunExperiment(config, Quiet(dir / "runs")).failures.empty());
  const RunSpec run = config.Runs().front();
  const fs::path file = dir / "runs" / run.RelativeFolder() / "config.resolved.yaml";
  YAML::Node stored = YAML::LoadFile(file.string());
  ASSERT_EQ(stored["method"]["semantics"]["model"].as<std::string>(), "binary_logodds");
  const int index = stored["method"]["semantics"]["binary_class_index"].as<int>();
  // Neither index is the default (1 and 0), so ignoring what the run resolved would show.
  ASSERT_NE(index, 1) << "blue_object is class 1 of the room";
  ASSERT_NE(index, 0);
  EXPECT_EQ(InspectRun(dir / "runs", run), RunState::kComplete);
  EXPECT_TRUE(ChangedDefaults(stored["method"], CurrentDefaultsOf(run)).empty());

  const double p_hit = stored["method"]["semantics"]["p_hit"].as<double>();
  stored["method"]["semantics"]["p_hit"] = p_hit - 0.1;
  WriteTextFile(file, YAML::Dump(stored) + "\n");
  std::string changed;
  EXPECT_EQ(InspectRun(dir / "runs", run, nullptr, &changed), RunState::kDifferentConfig);
  ExpectContains(changed, "semantics.p_hit");
  ExpectInputError([&] { RunExperiment(config, Quiet(dir / "runs")); },
                   {"made with other defaults", "semantics.p_hit", "--replace-changed"});
  auto expected = ExpectedRuns(config);
  std::vector<std::string> left_out;
  CollectResultsTable({dir / "runs"}, config.table, &expected, &left_out);
  EXPECT_EQ(left_out.size(), 1u);

  // A run without classes resolved no semantics: nothing to compare.
  stored["method"]["semantics"] = YAML::Node(YAML::NodeType::Map);
  WriteTextFile(file, YAML::Dump(stored) + "\n");
  EXPECT_EQ(InspectRun(dir / "runs", run), RunState::kComplete);

  // A hand-edited file without the blocks: nothing to compare, and no error from the table.
  stored["method"].remove("options");
  stored["method"].remove("semantics");
  WriteTextFile(file, YAML::Dump(stored) + "\n");
  EXPECT_EQ(InspectRun(dir / "runs", run), RunState::kComplete);
  left_out.clear();
  EXPECT_EQ(CollectResultsTable({dir / "runs"}, config.table, &expected, &left_out).rows.size(), 1u);
  EXPECT_TRUE(left_out.empty());
}

TEST(Runner, ChangedMapperOptionsComparesTheLeavesBothSidesHave) {
  const YAML::Node stored = YAML::Load("{a: 1, b: {c: 2, d: x, gone: 5}, e: [1, 2]}");
  const YAML::Node current = YAML::Load("{a: 1, b: {c: 3, d: x, new: 4}, e: [1, 3], f: 9}");
  EXPECT_EQ(ChangedMapperOptions(stored, current),
            (std::vector<std::string>{"b.c 2 → 3", "e [1, 2] → [1, 3]"}));
  EXPECT_TRUE(ChangedMapperOptions(stored, stored).empty());
}

TEST(Runner, PlanEstimatesCpuTimeFromEarlierTimings) {
  TempDir dir;
  fs::path file = WriteTinyExperiment(dir);
  WriteTextFile(file, std::regex_replace(testing::ReadTextFile(file), std::regex("seeds: \\[1, 2\\]"),
                                         "seeds: [1, 2, 3]"));
  const ExperimentConfig config = LoadExperimentConfig(file, MapperNames());
  const fs::path runs = dir / "runs";
  SweepPlan empty = PlanSweep(config, Quiet(runs));
  EXPECT_EQ(empty.matrix_runs, 6u);
  EXPECT_EQ(empty.to_run, 6u);
  EXPECT_EQ(empty.timed, 0u);
  ExpectContains(DescribeSweepPlan("tiny", Shard{}, empty), "no earlier timings");

  // Matrix order, seed by seed: surfel 1, voxel 1, surfel 2, voxel 2, surfel 3, voxel 3.
  const std::vector<RunSpec> matrix = config.Runs();
  ASSERT_EQ(matrix[1].method.name, "voxel");
  ASSERT_EQ(matrix[1].seed, 1u);
  const fs::path tiny = runs / "tiny";
  WriteRunJson(tiny / "room/voxel/1", matrix[1].Hash(), 4.0, 2);  // complete: 8 CPU s, skipped
  WriteRunJson(tiny / "room/voxel/2", "0123", 2.0, 1);  // changed config: its own 2 s
  // voxel 3: the mean of voxel on room, (8 + 2) / 2.
  WriteRunJson(tiny / "room/surfel/1", "0123", -1.0, 0);  // no timing recorded
  WriteRunJson(tiny / "old_reef/surfel/7", "0123", 5.0, 2);  // surfel elsewhere: (10 + 6) / 2
  WriteRunJson(tiny / "old_reef/surfel/8", "0123", 3.0, 2);
  RunnerOptions options = Quiet(runs);
  options.replace_changed = true;
  const SweepPlan plan = PlanSweep(config, options);
  EXPECT_EQ(plan.matrix_runs, 6u);
  EXPECT_EQ(plan.shard_runs, 6u);
  EXPECT_EQ(plan.complete, 1u);
  EXPECT_EQ(plan.to_run, 5u);
  EXPECT_EQ(plan.timed, 5u);
  EXPECT_EQ(plan.earlier_timings, 4u);
  EXPECT_DOUBLE_EQ(plan.estimated_cpu_s, 3 * 8.0 + 2.0 + 5.0);

  // Shard 2/2 holds voxel 1 (complete), voxel 2 and voxel 3.
  options.shard = ParseShard("2/2");
  const SweepPlan shard = PlanSweep(config, options);
  EXPECT_EQ(shard.shard_runs, 3u);
  EXPECT_EQ(shard.complete, 1u);
  EXPECT_EQ(shard.to_run, 2u);
  EXPECT_DOUBLE_EQ(shard.estimated_cpu_s, 2.0 + 5.0);
  const std::string text = DescribeSweepPlan("tiny", options.shard, shard);
  ExpectContains(text, "tiny: 6 runs; shard 2/2: 3 runs (50.0 %), 1 complete, 2 to run");
  ExpectContains(text, "estimated CPU time 7 s");
  ExpectContains(text, "from 4 earlier runs' timings");

  // Without any surfel timing, surfel runs are untimed and the line says how many.
  fs::remove_all(tiny / "old_reef");
  const SweepPlan partial = PlanSweep(config, Quiet(runs));
  EXPECT_EQ(partial.timed, 2u);
  ExpectContains(DescribeSweepPlan("tiny", Shard{}, partial), "for 2 of them (3 without an earlier timing)");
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

// A small room circled twice from drifting odometry: the same poses for every mapper, and the
// pose graph's loop closures pull the keyframes back towards the truth.
fs::path WriteDriftExperiment(const TempDir& dir) {
  WriteTinyRoom(dir / "room.yaml", 40, 2.0,
                "pose_drift: {translation_sigma_m_per_sqrt_m: 0.003, yaw_sigma_rad_per_sqrt_m: 0.01}\n");
  WriteTextFile(dir / "exp.yaml", R"(
experiment: drift
definitions:
  surfel: &surfel
    superpixels: {grid_size_px: 4, min_valid_depth_pixels: 8}
    odometry_translation_sigma_m: 0.001            # the drift model's σ per edge
    odometry_translation_sigma_m_per_sqrt_m: 0.003
    odometry_rotation_sigma_deg: 0.01
    odometry_rotation_sigma_deg_per_sqrt_m: 0.57
datasets:
  - {name: odometry, generate: room.yaml, pose_source: odometry}
  - {name: exact, generate: room.yaml}
methods:
  - {name: loops, mapper: surfel, options: {<<: *surfel, loop_closure: {enabled: true}}}
  - {name: no_loops, mapper: surfel, options: {<<: *surfel, loop_closure: {enabled: false}}}
  - {name: voxel, mapper: voxel, options: {voxel_size_m: 0.1, truncation_distance_m: 0.3}}
seeds: [1]
metrics: [trajectory]
)");
  return dir / "exp.yaml";
}

std::map<std::string, double> ReadMetrics(const fs::path& run) {
  const std::string file = (run / "metrics.json").string();
  const auto flat = FlattenMetricsJson(testing::ReadTextFile(file), file);
  return {flat.begin(), flat.end()};
}

TEST(Runner, OdometryPoseSourceFeedsEveryMapperAndScoresInputAndKeyframeAte) {
  TempDir dir;
  const ExperimentConfig config = LoadExperimentConfig(WriteDriftExperiment(dir), MapperNames());
  const RunnerSummary summary = RunExperiment(config, Quiet(dir / "runs"));
  ASSERT_TRUE(summary.failures.empty()) << summary.failures.front();
  const fs::path root = dir / "runs" / "drift";
  const std::string input = "/ate_input/translation_error_m/rmse";
  const std::string keyframes = "/ate/translation_error_m/rmse";
  const auto loops = ReadMetrics(root / "odometry" / "loops" / "1");
  const auto no_loops = ReadMetrics(root / "odometry" / "no_loops" / "1");
  const auto voxel = ReadMetrics(root / "odometry" / "voxel" / "1");
  ASSERT_TRUE(loops.count(input) && no_loops.count(input) && voxel.count(input));
  EXPECT_GT(loops.at(input), 0.01) << "the odometry must drift for the test to mean anything";
  EXPECT_EQ(loops.at(input), no_loops.at(input)) << "every mapper gets the same poses";
  EXPECT_EQ(loops.at(input), voxel.at(input));
  EXPECT_EQ(voxel.count(keyframes), 0u) << "no keyframes, no keyframe ATE (not 0)";
  ASSERT_TRUE(loops.count(keyframes) && no_loops.count(keyframes));
  EXPECT_GT(loops.at("/ate/num_pairs"), 10.0);
  // Without loops the keyframes keep the odometry's error; with them the graph removes most of it.
  EXPECT_GT(no_loops.at(keyframes), 0.5 * no_loops.at(input));
  EXPECT_LT(loops.at(keyframes), 0.5 * loops.at(input))
      << "input ATE " << loops.at(input) << " m, optimised keyframes " << loops.at(keyframes);
  EXPECT_LT(loops.at(keyframes), 0.5 * no_loops.at(keyframes));
  const YAML::Node resolved =
      YAML::LoadFile((root / "odometry" / "voxel" / "1" / "config.resolved.yaml").string());
  EXPECT_EQ(resolved["dataset"]["pose_source"].as<std::string>(), "odometry");

  // From ground truth the input error is zero by construction, and stays absent for the voxels'
  // keyframes.
  const auto exact = ReadMetrics(root / "exact" / "voxel" / "1");
  EXPECT_LT(exact.at(input), 1e-9);
  EXPECT_EQ(exact.count(keyframes), 0u);
  EXPECT_EQ(YAML::LoadFile((root / "exact" / "voxel" / "1" / "config.resolved.yaml").string())["dataset"]
                ["pose_source"].as<std::string>(),
            "groundtruth");

  // The default table carries both trajectory columns.
  const ResultsTable table = CollectResultsTable({dir / "runs"});
  std::vector<std::string> names;
  for (const TableColumn& c : table.columns) names.push_back(c.name);
  EXPECT_NE(std::find(names.begin(), names.end(), "input ATE"), names.end());
  EXPECT_NE(std::find(names.begin(), names.end(), "keyframe ATE"), names.end());
}

// A cached generated folder of the layout before scene_visible.bin sits where the cache key
// used to point: it is not reused, and a sequence folder without the file fails its runs with
// the folder named.
TEST(Runner, OlderLayoutsAreRegeneratedOrNamed) {
  TempDir dir;
  const ExperimentConfig config = LoadExperimentConfig(WriteTinyExperiment(dir), MapperNames());
  const DatasetSpec& dataset = config.datasets.front();
  const GeneratorSpec spec = LoadGeneratorSpec(dataset.generate, dataset.overrides, 1);
  const fs::path old_key = dir / "runs" / ".cache" / ("room-seed1-" + StableHash(spec.resolved));
  WriteTextFile(old_key / "sequence.yaml", "format: reefmap_sequence\n");
  WriteTextFile(old_key / "scene_observed.ply", "ply\n");
  const fs::path folder = PrepareDataset(dataset, 1, dir / "runs", false);
  EXPECT_NE(folder, old_key);
  EXPECT_TRUE(fs::is_regular_file(folder / "scene_visible.bin"));
  EXPECT_EQ(PrepareDataset(dataset, 1, dir / "runs", false), folder);  // cached from now on

  fs::copy(folder, dir / "user_sequence", fs::copy_options::recursive);
  fs::remove(dir / "user_sequence" / "scene_visible.bin");
  WriteTextFile(dir / "user.yaml", "experiment: user\n"
                                   "datasets: [{name: mine, sequence: user_sequence}]\n"
                                   "methods: [{name: voxel, mapper: voxel, options: {voxel_size_m: 0.1}}]\n"
                                   "seeds: [1]\nmetrics: [geometry]\n");
  const RunnerSummary s =
      RunExperiment(LoadExperimentConfig(dir / "user.yaml", MapperNames()), Quiet(dir / "runs"));
  ASSERT_EQ(s.failures.size(), 1u);
  for (const char* part : {"user_sequence", "scene_visible.bin", "regenerate"}) {
    EXPECT_NE(s.failures[0].find(part), std::string::npos) << s.failures[0];
  }
}


// A run's peak RSS is its own: with one run at a time it does not carry an earlier peak of the
// process (here a 512 MiB block the test freed), and with runs sharing the process (--jobs 2)
// it is not measured, with a note, rather than being whichever run peaked first.
TEST(Runner, PeakRssIsTheRunsOwnOrNotMeasuredWhenRunsShareTheProcess) {
  TempDir dir;
  const ExperimentConfig config = LoadExperimentConfig(WriteTinyExperiment(dir), MapperNames());
  {
    std::vector<char> block(std::size_t{512} << 20, 1);
    ASSERT_GE(ReadPeakRssBytes(), static_cast<std::int64_t>(block.size()));
  }
  const std::int64_t process_peak = ReadPeakRssBytes();
  const std::string key = "/runtime/peak_rss_bytes";

  const RunnerSummary alone = RunExperiment(config, Quiet(dir / "alone"));
  ASSERT_TRUE(alone.failures.empty()) << alone.failures.front();
  const std::vector<fs::path> alone_runs = FindCompleteRuns(dir / "alone");
  ASSERT_EQ(alone_runs.size(), 4u);
  if (!ResetPeakRss()) GTEST_SKIP() << "this kernel cannot reset the peak resident set";
  for (const fs::path& run : alone_runs) {
    const auto m = ReadMetrics(run);
    ASSERT_EQ(m.count(key), 1u) << run;
    EXPECT_GT(m.at(key), 0.0) << run;
    EXPECT_LT(m.at(key), static_cast<double>(process_peak - (std::int64_t{256} << 20))) << run;
  }

  RunnerOptions shared = Quiet(dir / "shared");
  shared.jobs = 2;
  const RunnerSummary together = RunExperiment(config, shared);
  ASSERT_TRUE(together.failures.empty()) << together.failures.front();
  for (const fs::path& run : FindCompleteRuns(dir / "shared")) {
    const auto m = ReadMetrics(run);
    EXPECT_TRUE(m.count(key) == 0 || std::isnan(m.at(key))) << run << ": " << m.at(key);
    ExpectContains(testing::ReadTextFile(run / "log.txt"), "peak RSS not measured");
  }
  bool noted = false;
  for (const std::string& n : together.notes) noted |= n.find("peak RSS not measured") != std::string::npos;
  EXPECT_TRUE(noted);
}

}  // namespace
}  // namespace reefmap
