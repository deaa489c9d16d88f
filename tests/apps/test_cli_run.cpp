// `reefmap run` with a method table (rows: method) over two datasets: a shard cannot fill the
// macro average, so it notes that the table waits and still exits 0; the full matrix, or
// `reefmap table` over every shard, prints one row per method.

#include <cstdlib>
#include <filesystem>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "reefmap/experiments/run_store.h"
#include "support/expect_error.h"
#include "support/process.h"
#include "support/temp_dir.h"

namespace reefmap {
namespace {

using testing::ExpectContains;
using testing::RunCli;
using testing::TempDir;
using testing::WriteTextFile;

void WriteExperiment(const TempDir& dir) {
  WriteTextFile(dir / "room.yaml", R"(scene: indoor_room
seed: 1
camera: {fx: 66, fy: 66, cx: 39.5, cy: 29.5, width: 80, height: 60}
trajectory: {type: orbit, frames: 4, rate_hz: 10, centre_m: [0, 0, 0.3], radius_m: 1.5, height_above_m: 1.0, revolutions: 0.2}
)");
  WriteTextFile(dir / "exp.yaml", R"(experiment: two_rooms
datasets:
  - {name: room_a, generate: room.yaml}
  - {name: room_b, generate: room.yaml, overrides: {seed: 2}}
methods:
  - {name: voxel, mapper: voxel, options: {voxel_size_m: 0.1, truncation_distance_m: 0.3}}
  - {name: octomap, mapper: octomap, options: {resolution_m: 0.1}}
seeds: [1]
metrics: [runtime]
table: {rows: method, metrics: [frame time, {name: frames, pointer: /runtime/num_frames, better: higher, decimals: 0}]}
)");
}

TEST(CliRun, MethodTableWaitsForEveryShardAndThenAveragesOverDatasets) {
  TempDir dir;
  WriteExperiment(dir);
  const std::string config = (dir / "exp.yaml").string();
  std::string out;
  ASSERT_EQ(RunCli("run " + config + " --runs " + (dir / "a").string() + " --shard 1/2 --quiet",
                   &out),
            0)
      << out;
  ExpectContains(out, "no table yet");
  ExpectContains(out, "reefmap table");
  // Before running: the matrix, the shard's share, nothing to estimate from yet.
  ExpectContains(out, "two_rooms: 4 runs; shard 1/2: 2 runs (50.0 %), 0 complete, 2 to run; "
                      "no earlier timings");
  // A dry run counts what is complete and estimates from the timings run.json files record:
  // a stale run in octomap's folder on room_a (a copy of a voxel run) prices that run and, as
  // the same method's mean, octomap on room_b; the voxel runs have no timing anywhere.
  {
    const std::filesystem::path base = dir / "c" / "two_rooms" / "room_a";
    std::filesystem::create_directories(base);
    std::filesystem::copy(dir / "a" / "two_rooms" / "room_a" / "voxel", base / "octomap",
                          std::filesystem::copy_options::recursive);
  }
  ASSERT_EQ(RunCli("run " + config + " --runs " + (dir / "c").string() + " --dry-run", &out), 0) << out;
  ExpectContains(out, "two_rooms: 4 runs, 0 complete, 4 to run; estimated CPU time");
  ExpectContains(out, "for 2 of them (2 without an earlier timing), from 1 earlier runs' timings");
  EXPECT_EQ(out.find("| method |"), std::string::npos) << "a dry run prints no table";
  EXPECT_FALSE(std::filesystem::exists(dir / "c" / "two_rooms" / "room_b")) << "a dry run runs nothing";
  ASSERT_EQ(RunCli("run " + config + " --runs " + (dir / "b").string() + " --shard 2/2 --quiet",
                   &out),
            0)
      << out;
  ASSERT_EQ(RunCli("table " + (dir / "a" / "two_rooms").string() + " " +
                       (dir / "b" / "two_rooms").string() + " --config " + config,
                   &out),
            0)
      << out;
  ExpectContains(out, "| method | frame time [ms] ↓ | frames ↑ |");
  ExpectContains(out, "| voxel |");
  ExpectContains(out, "| octomap |");
  // One value per seed (the mean over both datasets), not one per run: n = 1, not 2.
  ASSERT_EQ(RunCli("table " + (dir / "a" / "two_rooms").string() + " " +
                       (dir / "b" / "two_rooms").string() + " --config " + config +
                       " --format csv",
                   &out),
            0)
      << out;
  ExpectContains(out, "frames n");
  ExpectContains(out, "voxel,");
  ExpectContains(out, ",4,0,1");  // frames: mean 4, std 0, n 1
  // The macros of the same table, named after the config's experiment.
  ASSERT_EQ(RunCli("table " + (dir / "a" / "two_rooms").string() + " " +
                       (dir / "b" / "two_rooms").string() + " --config " + config +
                       " --format macros",
                   &out),
            0)
      << out;
  ExpectContains(out, "\\csname reefmap@v@\\detokenize{two_rooms/voxel/frames}\\endcsname{4}");

  // Only a missing run makes the table wait: a broken metrics.json still fails the command.
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir / "a")) {
    if (e.path().filename() == "metrics.json") {
      WriteTextFile(e.path(), "{ not json");
      break;
    }
  }
  EXPECT_EQ(RunCli("run " + config + " --runs " + (dir / "a").string() + " --shard 1/2 --quiet",
                   &out),
            1)
      << out;
  ExpectContains(out, "metrics.json");
}

// The threads a run used are in its run.json: by default the cores (or OMP_NUM_THREADS, the
// process default) divided among the --jobs; --threads sets them, so that several shard
// processes on one machine can each take one core.
int RunThreads(const std::filesystem::path& runs) {
  const std::vector<std::filesystem::path> complete = FindCompleteRuns(runs);
  RunTiming timing;
  if (complete.size() != 1 || !ReadRunTiming(complete.front(), &timing)) return -1;
  return timing.threads;
}

TEST(CliRun, ThreadsPerRunComeFromTheFlagOrTheProcessDefaultDividedAmongJobs) {
  TempDir dir;
  WriteExperiment(dir);
  WriteTextFile(dir / "one.yaml", R"(experiment: one
datasets: [{name: room, generate: room.yaml}]
methods: [{name: voxel, mapper: voxel, options: {voxel_size_m: 0.1, truncation_distance_m: 0.3}}]
seeds: [1]
metrics: [runtime]
)");
  const std::string config = (dir / "one.yaml").string();
  const char* env = std::getenv("OMP_NUM_THREADS");
  const int cores = static_cast<int>(std::thread::hardware_concurrency());
  const int process_default = env && std::atoi(env) > 0 ? std::atoi(env) : std::max(1, cores);
  std::string output;
  ASSERT_EQ(RunCli("run " + config + " --runs " + (dir / "a").string() + " --quiet", &output), 0)
      << output;
  EXPECT_EQ(RunThreads(dir / "a"), process_default);
  ASSERT_EQ(RunCli("run " + config + " --runs " + (dir / "b").string() + " --quiet --threads 3",
                   &output),
            0)
      << output;
  EXPECT_EQ(RunThreads(dir / "b"), 3);
  testing::CliOptions one_thread;
  one_thread.env = {"OMP_NUM_THREADS=1"};
  ASSERT_EQ(testing::RunCliWith({"run", config, "--runs", (dir / "c").string(), "--quiet"},
                                one_thread, &output),
            0)
      << output;
  EXPECT_EQ(RunThreads(dir / "c"), 1) << "OMP_NUM_THREADS sets the process default";
}

}  // namespace
}  // namespace reefmap
