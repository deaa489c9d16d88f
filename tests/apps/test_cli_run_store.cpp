// The run store under the worst a user does to it: SIGKILL at several points of a sweep, then a
// resume; Ctrl-C and SIGTERM; two `reefmap run` on one runs folder (the same command twice, and two shards
// at once); a full disk. Real processes, real signals, real file systems.

#include <csignal>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sys/mount.h>

#include <gtest/gtest.h>

#include "reefmap/datasets/io/output_path.h"
#include "reefmap/datasets/io/staged_folder.h"
#include "support/expect_error.h"
#include "support/process.h"
#include "support/temp_dir.h"

namespace reefmap {
namespace {

namespace fs = std::filesystem;
using testing::CliOptions;
using testing::CliProcess;
using testing::ExpectContains;
using testing::ReadTextFile;
using testing::RunCli;
using testing::RunCliWith;
using testing::TempDir;
using testing::WaitFor;
using testing::WriteTextFile;

constexpr int kRuns = 4;  // 1 dataset × 2 methods × 2 seeds

// A sweep of a small room, two methods and `seeds`: long enough to be killed in the middle of
// each stage.
fs::path WriteSweep(const fs::path& dir, const std::string& seeds = "[1, 2]") {
  WriteTextFile(dir / "room.yaml", R"(scene: indoor_room
seed: 1
camera: {fx: 66, fy: 66, cx: 39.5, cy: 29.5, width: 80, height: 60}
trajectory: {type: orbit, frames: 16, rate_hz: 10, centre_m: [0, 0, 0.3], radius_m: 1.5, height_above_m: 1.0, revolutions: 0.5}
)");
  WriteTextFile(dir / "exp.yaml", R"(experiment: store
datasets: [{name: room, generate: room.yaml}]
methods:
  - {name: voxel, mapper: voxel, options: {voxel_size_m: 0.05}}
  - {name: octomap, mapper: octomap, options: {resolution_m: 0.05}}
seeds: )" + seeds + R"(
metrics: [geometry, semantics, class_area]
)");
  return dir / "exp.yaml";
}

std::vector<std::string> RunArgs(const fs::path& config, const fs::path& runs,
                                 std::vector<std::string> extra = {}) {
  std::vector<std::string> args = {"run", config.string(), "--runs", runs.string(), "--quiet"};
  args.insert(args.end(), extra.begin(), extra.end());
  return args;
}

// Every staging folder below `root`.
std::vector<fs::path> StagingFolders(const fs::path& root) {
  std::vector<fs::path> out;
  if (!fs::exists(root)) return out;
  for (auto it = fs::recursive_directory_iterator(root); it != fs::recursive_directory_iterator(); ++it) {
    if (it->is_directory() && IsStagingFolderName(it->path().filename().string())) {
      out.push_back(it->path());
      it.disable_recursion_pending();
    }
  }
  return out;
}

bool AnyStagingUnder(const fs::path& root) { return !StagingFolders(root).empty(); }
// A staging folder that holds its (locked) marker: work under way. Between creating a staging
// folder and its marker there are a few microseconds in which a SIGKILL leaves an empty folder
// that only ten minutes' age marks as stale (staged_folder.h); the kill points wait past them.
bool AnyStagingWithMarkerUnder(const fs::path& root) {
  for (const fs::path& folder : StagingFolders(root)) {
    if (fs::exists(folder / kOutputMarkerFile)) return true;
  }
  return false;
}

std::vector<fs::path> CompleteRuns(const fs::path& root) {
  std::vector<fs::path> out;
  if (!fs::exists(root / "store")) return out;
  for (const auto& e : fs::recursive_directory_iterator(root / "store")) {
    if (e.path().filename() == "run.json") out.push_back(e.path().parent_path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

// Whatever a kill left: a folder at a run's final path is a complete run; the cache holds only
// complete sequences.
// Sub-folders of `folder` that are not hidden (staging folders, .cache, lock files).
std::vector<fs::path> VisibleFolders(const fs::path& folder) {
  std::vector<fs::path> out;
  if (!fs::is_directory(folder)) return out;
  for (const auto& e : fs::directory_iterator(folder)) {
    if (e.is_directory() && e.path().filename().string()[0] != '.') out.push_back(e.path());
  }
  return out;
}

void ExpectNothingLooksCompleteThatIsNot(const fs::path& runs) {
  for (const fs::path& dataset : VisibleFolders(runs / "store")) {
    for (const fs::path& method : VisibleFolders(dataset)) {
      for (const fs::path& seed : VisibleFolders(method)) {
        for (const char* f : {"run.json", "config.resolved.yaml", "metrics.json", "timings.csv", "map.ply", "log.txt"}) {
          EXPECT_TRUE(fs::is_regular_file(seed / f)) << seed << " lacks " << f;
        }
      }
    }
  }
  if (fs::exists(runs / ".cache")) {
    for (const auto& e : fs::directory_iterator(runs / ".cache")) {
      if (!e.is_directory() || IsStagingFolderName(e.path().filename().string())) continue;
      EXPECT_TRUE(fs::is_regular_file(e.path() / "sequence.yaml")) << e.path();
      EXPECT_TRUE(fs::is_regular_file(e.path() / "scene_visible.bin")) << e.path();
    }
  }
}

int Count(const std::string& text, const std::string& pattern) {
  const std::regex re(pattern);
  int total = 0;
  for (auto it = std::sregex_iterator(text.begin(), text.end(), re); it != std::sregex_iterator(); ++it) {
    total += std::stoi((*it)[1].str());
  }
  return total;
}

TEST(RunStore, KillNineAtSeveralPointsThenResumeReproducesEveryResult) {
  TempDir dir;
  const fs::path config = WriteSweep(dir.path(), "[1]");
  std::string out;
  ASSERT_EQ(RunCliWith(RunArgs(config, dir / "reference"), {}, &out), 0) << out;
  const std::vector<fs::path> reference = CompleteRuns(dir / "reference");
  ASSERT_EQ(reference.size(), 2u);

  const fs::path runs = dir / "runs";
  struct KillPoint {
    const char* what;
    std::function<bool()> reached;
  };
  const std::vector<KillPoint> points = {
      {"while the dataset renders", [&] { return AnyStagingWithMarkerUnder(runs / ".cache"); }},
      {"while a run maps", [&] { return AnyStagingWithMarkerUnder(runs / "store"); }},
      {"after a run completed", [&] { return CompleteRuns(runs).size() >= 1; }},
      {"while the next run maps",
       [&] { return CompleteRuns(runs).size() >= 1 && AnyStagingWithMarkerUnder(runs / "store"); }},
  };
  int killed = 0;
  for (const KillPoint& point : points) {
    SCOPED_TRACE(point.what);
    CliProcess process(RunArgs(config, runs), dir / "log.txt");
    // Generous: the machine may be busy; this waits for a state, it measures nothing.
    const bool reached = WaitFor([&] { return point.reached() || !process.Running(); }, 900.0);
    ASSERT_TRUE(reached);
    if (!process.Running()) break;  // finished before the point: nothing left to kill
    process.Signal(SIGKILL);
    EXPECT_EQ(process.Wait(), 128 + SIGKILL);
    ++killed;
    ExpectNothingLooksCompleteThatIsNot(runs);
  }
  EXPECT_GE(killed, 3) << "the sweep should have been killed at most of the points";
  ASSERT_EQ(RunCliWith(RunArgs(config, runs), {}, &out), 0) << out;
  ExpectContains(out, "unfinished folder(s) left by processes that died");
  // Every staging folder with content (a marker) is gone. A kill that lands between creating a
  // staging folder and its marker (the kill after a run completed can) leaves it empty, and an
  // empty one is stale only at ten minutes' age (staged_folder.cpp): it may stay, empty.
  for (const fs::path& folder : StagingFolders(runs)) {
    EXPECT_TRUE(fs::is_empty(folder)) << folder << " was left with content";
  }
  const std::vector<fs::path> resumed = CompleteRuns(runs);
  ASSERT_EQ(resumed.size(), reference.size());
  for (std::size_t i = 0; i < reference.size(); ++i) {
    SCOPED_TRACE(resumed[i].string());
    EXPECT_EQ(fs::relative(resumed[i], runs), fs::relative(reference[i], dir / "reference"));
    EXPECT_EQ(ReadTextFile(resumed[i] / "metrics.json"), ReadTextFile(reference[i] / "metrics.json"));
    EXPECT_EQ(ReadTextFile(resumed[i] / "map.ply"), ReadTextFile(reference[i] / "map.ply"));
  }
}

// Ctrl-C and SIGTERM (a scheduler's or `kill`'s stop) mid-sweep, after one run completed and
// while the next maps: the run in progress is removed, the complete one kept, exit 130, and the
// same command resumes by computing only the removed run (the SIGKILL test above checks that a
// resume reproduces an uninterrupted sweep byte for byte).
class StopSignal : public ::testing::TestWithParam<int> {};

TEST_P(StopSignal, MidSweepRemovesTheRunInProgressKeepsCompleteRunsAndResumes) {
  const int signal_number = GetParam();
  TempDir dir;
  const fs::path config = WriteSweep(dir.path(), "[1]");
  const fs::path runs = dir / "runs";
  std::vector<fs::path> kept;
  {
    // A grace far beyond any stop: this test's process must stop by itself, not by the watchdog.
    CliOptions options;
    options.env = {"REEFMAP_STOP_GRACE_S=600"};
    CliProcess process(RunArgs(config, runs), dir / "log.txt", options);
    ASSERT_TRUE(WaitFor([&] {
      return (CompleteRuns(runs).size() == 1 && AnyStagingUnder(runs / "store")) || !process.Running();
    }, 900.0));
    ASSERT_TRUE(process.Running()) << ReadTextFile(dir / "log.txt");
    kept = CompleteRuns(runs);
    process.Signal(signal_number);
    EXPECT_EQ(process.Wait(), 130) << ReadTextFile(dir / "log.txt");
  }
  const std::string log = ReadTextFile(dir / "log.txt");
  ExpectContains(log, "stopped: interrupted");
  ExpectContains(log, "removed the unfinished run store/room/");
  ExpectContains(log, "nothing half-written is left, the 1 complete run(s) are kept");
  ExpectContains(log, "run the same command again to resume");
  EXPECT_EQ(log.find("did not stop within"), std::string::npos) << log;
  EXPECT_TRUE(StagingFolders(runs).empty()) << "the run in progress was removed";
  EXPECT_EQ(CompleteRuns(runs), kept) << "the complete run is kept";
  ExpectNothingLooksCompleteThatIsNot(runs);
  ASSERT_EQ(kept.size(), 1u);
  const std::string kept_metrics = ReadTextFile(kept[0] / "metrics.json");
  std::string out;
  ASSERT_EQ(RunCliWith(RunArgs(config, runs), {}, &out), 0) << out;
  ExpectContains(out, "1 run, 1 skipped (complete)");  // the resume redoes only the removed run
  EXPECT_EQ(CompleteRuns(runs).size(), 2u);
  EXPECT_EQ(ReadTextFile(kept[0] / "metrics.json"), kept_metrics);
}

INSTANTIATE_TEST_SUITE_P(RunStore, StopSignal, ::testing::Values(SIGINT, SIGTERM),
                         [](const ::testing::TestParamInfo<int>& info) {
                           return std::string(info.param == SIGINT ? "SIGINT" : "SIGTERM");
                         });

// `reefmap map` stopped by SIGTERM while it maps: exit 130, no output folder, no staging folder.
TEST(RunStore, SigtermStopsMapAndLeavesNoOutput) {
  TempDir dir;
  WriteSweep(dir.path());
  std::string out;
  ASSERT_EQ(RunCliWith({"generate", (dir / "room.yaml").string(), "--out", (dir / "seq").string()}, {}, &out), 0)
      << out;
  CliOptions options;
  options.env = {"REEFMAP_STOP_GRACE_S=600"};
  CliProcess process({"map", (dir / "seq").string(), "--method", "octomap", "--set",
                      "options.resolution_m=0.02", "--out", (dir / "map").string()},
                     dir / "log.txt", options);
  ASSERT_TRUE(WaitFor([&] { return AnyStagingUnder(dir.path()) || !process.Running(); }, 900.0));
  ASSERT_TRUE(process.Running()) << ReadTextFile(dir / "log.txt");
  process.Signal(SIGTERM);
  EXPECT_EQ(process.Wait(), 130) << ReadTextFile(dir / "log.txt");
  ExpectContains(ReadTextFile(dir / "log.txt"), "stopped: interrupted");
  EXPECT_FALSE(fs::exists(dir / "map"));
  EXPECT_TRUE(StagingFolders(dir.path()).empty());
}

TEST(RunStore, TwoProcessesOnOneRunsFolderComputeEachRunAndDatasetOnce) {
  for (const bool shards : {false, true}) {
    SCOPED_TRACE(shards ? "two shards at once" : "the same command twice at once");
    TempDir dir;
    const fs::path config = WriteSweep(dir.path());
    const fs::path runs = dir / "runs";
    int code_a, code_b;
    {
      CliProcess a(RunArgs(config, runs, shards ? std::vector<std::string>{"--shard", "1/2"}
                                                : std::vector<std::string>{}),
                   dir / "a.txt");
      CliProcess b(RunArgs(config, runs, shards ? std::vector<std::string>{"--shard", "2/2"}
                                                : std::vector<std::string>{}),
                   dir / "b.txt");
      code_a = a.Wait();
      code_b = b.Wait();
    }
    const std::string log = ReadTextFile(dir / "a.txt") + ReadTextFile(dir / "b.txt");
    EXPECT_EQ(code_a, 0) << log;
    EXPECT_EQ(code_b, 0) << log;
    // Each of the four runs was computed by exactly one of the two, each dataset (one per seed)
    // rendered by exactly one.
    EXPECT_EQ(Count(log, R"((\d+) run, )"), kRuns) << log;
    EXPECT_EQ(Count(log, R"(datasets: (\d+) generated)"), 2) << log;
    EXPECT_EQ(CompleteRuns(runs).size(), static_cast<std::size_t>(kRuns));
    EXPECT_TRUE(StagingFolders(runs).empty());
    ExpectNothingLooksCompleteThatIsNot(runs);
    std::string out;
    ASSERT_EQ(RunCli("table " + (runs / "store").string(), &out), 0) << out;
    ExpectContains(out, "| room | voxel |");
    ExpectContains(out, "| room | octomap |");
  }
}

TEST(RunStore, TwoGeneratesIntoOneFolderLeaveOneCompleteSequence) {
  TempDir dir;
  WriteSweep(dir.path());
  const std::vector<std::string> generate = {"generate", (dir / "room.yaml").string(), "--quiet",
                                             "--overwrite", "--out", (dir / "seq").string()};
  std::string out;
  ASSERT_EQ(RunCliWith(generate, {}, &out), 0) << out;
  for (int round = 0; round < 3; ++round) {
    CliProcess a(generate, dir / "a.txt");
    CliProcess b(generate, dir / "b.txt");
    // Both replace the folder in one exchange each: whichever commits last wins, neither fails.
    EXPECT_EQ(a.Wait(), 0) << ReadTextFile(dir / "a.txt");
    EXPECT_EQ(b.Wait(), 0) << ReadTextFile(dir / "b.txt");
    EXPECT_TRUE(StagingFolders(dir.path()).empty());
    ASSERT_EQ(RunCli("info " + (dir / "seq").string(), &out), 0) << out;
    ExpectContains(out, "16 associated (16 good, 0 bad)");
  }
}

// A small file system to fill: tmpfs where this process may mount one (root), else skipped.
class SmallDisk {
 public:
  SmallDisk(const fs::path& where, const char* size) : path_(where) {
    fs::create_directories(where);
    const std::string options = std::string("size=") + size;
    mounted_ = ::mount("tmpfs", where.c_str(), "tmpfs", 0, options.c_str()) == 0;
  }
  ~SmallDisk() {
    if (mounted_) ::umount2(path_.c_str(), MNT_DETACH);
  }
  bool mounted() const { return mounted_; }

 private:
  fs::path path_;
  bool mounted_ = false;
};

void ExpectCleanWriteFailure(int code, const std::string& out, const fs::path& target) {
  EXPECT_EQ(code, 1) << "a clear error, not a signal: " << out;
  ExpectContains(out, "error: ");
  ExpectContains(out, target.parent_path().string());
  EXPECT_FALSE(fs::exists(target)) << "nothing that looks complete";
  EXPECT_TRUE(StagingFolders(target.parent_path()).empty()) << "no staging folder left";
}

TEST(RunStore, AFullDiskIsAClearErrorAndLeavesNothingThatLooksComplete) {
  TempDir dir;
  WriteTextFile(dir / "room.yaml", R"(scene: indoor_room
camera: {fx: 262.5, fy: 262.5, cx: 159.5, cy: 119.5, width: 320, height: 240}
trajectory: {type: orbit, frames: 6, rate_hz: 10, centre_m: [0, 0, 0.3], radius_m: 1.5, height_above_m: 1.0, revolutions: 0.2}
)");
  std::string out;
  ASSERT_EQ(RunCli("generate " + (dir / "room.yaml").string() + " --quiet --out " + (dir / "seq").string(), &out), 0)
      << out;
  const std::vector<std::string> map = {"map", (dir / "seq").string(), "--method", "surfel", "--quiet", "--out"};

  // An injected write error: files may not grow past 64 KiB (RLIMIT_FSIZE; writes fail with
  // EFBIG), where map.pcd, map.ply and the mesh of this map are larger.
  CliOptions limited;
  limited.file_size_limit_bytes = 64 * 1024;
  std::vector<std::string> args = map;
  args.push_back((dir / "out" / "m").string());
  fs::create_directories(dir / "out");
  ExpectCleanWriteFailure(RunCliWith(args, limited, &out), out, dir / "out" / "m");
  ExpectContains(out, "write failed");

  // A real full disk where a tmpfs can be mounted.
  SmallDisk disk(dir / "disk", "160k");
  if (!disk.mounted()) GTEST_SKIP() << "cannot mount a tmpfs here (not root?); the injected error above ran";
  args = map;
  args.push_back((dir / "disk" / "m").string());
  ExpectCleanWriteFailure(RunCliWith(args, {}, &out), out, dir / "disk" / "m");
  // And a generate into it.
  ExpectCleanWriteFailure(RunCli("generate " + (dir / "room.yaml").string() + " --quiet --out " +
                                     (dir / "disk" / "seq").string(), &out),
                          out, dir / "disk" / "seq");
}

}  // namespace
}  // namespace reefmap
