// `reefmap simulate`: a short terrain-following flight with a recorded sequence, and exit codes.

#include <csignal>
#include <string>

#include <gtest/gtest.h>

#include "reefmap/datasets/io/staged_folder.h"
#include "support/expect_error.h"
#include "support/process.h"
#include "support/temp_dir.h"

namespace reefmap {
namespace {

namespace fs = std::filesystem;
using testing::ExpectContains;
using testing::CliOptions;
using testing::CliProcess;
using testing::RunCli;
using testing::TempDir;
using testing::WriteTextFile;

// 12 s of flight towards a small scarp; the downward camera recorded at 2 Hz at 64×48.
const char* kMission = R"(mission: terrain_following
seed: 2
scene: fault_scarp
scene_options: {size_x_m: 60.0, size_y_m: 20.0, cell_m: 0.5, climb_m: 6.0}
rig:
  downward_camera: {fx: 80.0, fy: 80.0, cx: 39.5, cy: 29.5, width: 80, height: 60}
options:
  duration_s: 12.0
  metrics_start_s: 4.0
  start_W: [-20.0, 0.0, 5.0]
sequence:
  rate_hz: 2
  camera: {fx: 40, fy: 40, cx: 31.5, cy: 23.5, width: 64, height: 48}
)";

TEST(CliSimulate, FliesRecordsASequenceThatInfoReadsAndReportsMetrics) {
  TempDir dir;
  WriteTextFile(dir / "scarp.yaml", kMission);
  const std::string out_dir = (dir / "out").string();
  std::string out;
  ASSERT_EQ(RunCli("simulate " + (dir / "scarp.yaml").string() + " --out " + out_dir + " --quiet",
                   &out),
            0)
      << out;
  ExpectContains(out, "terrain_following, scene fault_scarp, seed 2");
  ExpectContains(out, "120 control steps");
  ExpectContains(out, "clearance_rmse_m");
  ExpectContains(out, "sequence     24 frames");
  for (const char* f : {"robot.tum", "samples.csv", "metrics.json", "fig_altitude.png",
                        "fig_clearance_error.svg", "fig_solve_time.png", "sequence/sequence.yaml"}) {
    EXPECT_TRUE(fs::is_regular_file(dir / "out" / f)) << f;
  }
  ASSERT_EQ(RunCli("info " + out_dir + "/sequence", &out), 0) << out;
  ExpectContains(out, "24 associated (24 good, 0 bad)");
  // Existing output: exit 1 and the folder is untouched; --no-sequence skips the recording.
  EXPECT_EQ(RunCli("simulate " + (dir / "scarp.yaml").string() + " --out " + out_dir, &out), 1);
  ExpectContains(out, "exists");
  ASSERT_EQ(RunCli("simulate " + (dir / "scarp.yaml").string() + " --out " + out_dir +
                       " --overwrite --no-sequence --seed 5",
                   &out),
            0)
      << out;
  EXPECT_FALSE(fs::exists(dir / "out" / "sequence"));
  ExpectContains(testing::ReadTextFile(dir / "out" / "config.resolved.yaml"), "seed: 5");
}

// Whether `dir` holds a staging folder (an output under way, or one left behind).
bool HasStagingFolder(const fs::path& dir) {
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.is_directory() && IsStagingFolderName(entry.path().filename().string())) return true;
  }
  return false;
}

// Ctrl-C and SIGTERM stop a mission between control steps: exit 130 with the step named, no
// output folder and no staging folder left (the mission would fly for half an hour).
TEST(CliSimulate, StopSignalEndsTheMissionAndLeavesNoOutput) {
  for (const int signal_number : {SIGINT, SIGTERM}) {
    SCOPED_TRACE(signal_number == SIGINT ? "SIGINT" : "SIGTERM");
    TempDir dir;
    std::string mission = kMission;
    mission.replace(mission.find("duration_s: 12.0"), 16, "duration_s: 1900.0");
    WriteTextFile(dir / "long.yaml", mission);
    CliOptions options;
    options.env = {"REEFMAP_STOP_GRACE_S=600"};  // the stop must come from the step check
    CliProcess process({"simulate", (dir / "long.yaml").string(), "--out", (dir / "out").string(),
                        "--quiet", "--no-sequence"},
                       dir / "log.txt", options);
    // The staging folder exists from the start of the mission (the scene is built first).
    ASSERT_TRUE(testing::WaitFor([&] { return HasStagingFolder(dir.path()) || !process.Running(); },
                                 600.0));
    ASSERT_TRUE(process.Running()) << testing::ReadTextFile(dir / "log.txt");
    process.Signal(signal_number);
    EXPECT_EQ(process.Wait(), 130) << testing::ReadTextFile(dir / "log.txt");
    ExpectContains(testing::ReadTextFile(dir / "log.txt"), "stopped: interrupted at control step");
    EXPECT_FALSE(fs::exists(dir / "out"));
    EXPECT_FALSE(HasStagingFolder(dir.path()));
  }
}

TEST(CliSimulate, BadMissionsExitOneAndUsageErrorsTwo) {
  TempDir dir;
  std::string out;
  std::string bad = kMission;
  bad.replace(bad.find("duration_s: 12.0"), 16, "duration_s: 12.0\n  nmpc: {horizon_steps: 0}");
  WriteTextFile(dir / "bad.yaml", bad);
  EXPECT_EQ(RunCli("simulate " + (dir / "bad.yaml").string() + " --out " + (dir / "o").string(), &out), 1);
  ExpectContains(out, "options.nmpc.horizon_steps");
  EXPECT_FALSE(fs::exists(dir / "o"));
  EXPECT_EQ(RunCli("simulate " + (dir / "none.yaml").string() + " --out " + (dir / "o").string(), &out), 1);
  ExpectContains(out, "mission file not found");
  EXPECT_EQ(RunCli("simulate", &out), 2);
}

}  // namespace
}  // namespace reefmap
