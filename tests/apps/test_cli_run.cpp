// `reefmap run` with a method table (rows: method) over two datasets: a shard cannot fill the
// macro average, so it notes that the table waits and still exits 0; the full matrix, or
// `reefmap table` over every shard, prints one row per method.

#include <filesystem>

#include <gtest/gtest.h>

#include "support/expect_error.h"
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

}  // namespace
}  // namespace reefmap
