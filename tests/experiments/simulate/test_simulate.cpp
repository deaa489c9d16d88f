// `reefmap simulate`: mission files, the closed loop on rendered scenes, and its outputs.

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "reefmap/datasets/io/tum_files.h"
#include "reefmap/experiments/generate/observed_surface.h"
#include "reefmap/experiments/simulate/simulate.h"
#include "support/expect_error.h"
#include "support/temp_dir.h"

namespace reefmap {
namespace {

namespace fs = std::filesystem;
using testing::ExpectContains;
using testing::ExpectInputError;

const fs::path kMissions = fs::path(REEFMAP_SOURCE_DIR) / "experiments" / "configs" / "missions";

// A 20 s diver mission over a small flat seabed: fast enough for the suite.
const char* kShortFlat = R"(mission: diver_following
seed: 3
scene: flat_seabed
scene_options: {size_x_m: 30.0, size_y_m: 20.0, cell_m: 1.0}
sensors: {downward_stride_px: 8, depth_noise: {model: stereo}}
options:
  duration_s: 20.0
  metrics_start_s: 12.0
  robot_start_W: [-10.0, 0.0, 3.0]
  diver: {amplitude_m: 1.0, start_xy_m: [-5.0, 0.0], max_duration_s: 20.0}
  detector: {box_noise_sigma_px: 1.0, surface_to_centre_m: 0.6}
)";

fs::path WriteMission(const testing::TempDir& dir, const std::string& name, const std::string& text) {
  const fs::path file = dir / name;
  testing::WriteTextFile(file, text);
  return file;
}

std::string Replace(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

TEST(MissionConfig, EveryShippedMissionLoads) {
  std::size_t n = 0;
  for (const auto& e : fs::directory_iterator(kMissions)) {
    if (e.path().extension() != ".yaml") continue;
    SCOPED_TRACE(e.path().string());
    EXPECT_NO_THROW(LoadMissionConfig(e.path()));
    ++n;
  }
  EXPECT_GE(n, 5u);
  const MissionConfig thesis = LoadMissionConfig(kMissions / "diver_flat_thesis_tracker.yaml");
  EXPECT_TRUE(thesis.diver_mission.tracker.zero_initial_covariance);
  EXPECT_EQ(thesis.diver_mission.tracker.process_noise, ProcessNoiseModel::kDiagonal);
  const MissionConfig scarp = LoadMissionConfig(kMissions / "terrain_fault_scarp.yaml");
  EXPECT_EQ(scarp.kind, MissionKind::kTerrainFollowing);
  EXPECT_TRUE(scarp.sequence.has_value());
  // Terrain following flies the downward camera only: a forward sequence is refused.
  testing::TempDir dir;
  const std::string text = testing::ReadTextFile(kMissions / "terrain_fault_scarp.yaml");
  ExpectInputError(
      [&] {
        LoadMissionConfig(WriteMission(dir, "scarp.yaml",
                                       Replace(text, "sequence:\n", "sequence:\n  view: forward\n")));
      },
      {"scarp.yaml", "sequence.view: forward needs a diver_following mission"});
}

TEST(MissionConfig, ImpossibleParametersAndTyposAreErrorsNamingFieldAndLine) {
  testing::TempDir dir;
  const std::string base = kShortFlat;
  ExpectInputError([&] { LoadMissionConfig(WriteMission(dir, "a.yaml", base + "bogus: 1\n")); },
                   {"a.yaml:12", "unknown key 'bogus'"});
  ExpectInputError(
      [&] { LoadMissionConfig(WriteMission(dir, "b.yaml", Replace(base, "duration_s: 20.0", "duration_s: 20.0\n  dt_s: 0"))); },
      {"b.yaml", "options.dt_s must be > 0"});
  ExpectInputError(
      [&] {
        LoadMissionConfig(WriteMission(
            dir, "c.yaml", Replace(base, "max_duration_s: 20.0", "max_duration_s: 20.0, height_above_terrain_m: -1")));
      },
      {"c.yaml", "options.diver.height_above_terrain_m"});
  ExpectInputError(
      [&] {
        LoadMissionConfig(WriteMission(dir, "d.yaml",
                                       base + "  trajectory: {terrain_distance_m: -1.75}\n"));
      },
      {"d.yaml", "options.trajectory.terrain_distance_m"});
  ExpectInputError(
      [&] { LoadMissionConfig(WriteMission(dir, "e.yaml", Replace(base, "diver_following", "swim"))); },
      {"e.yaml:1", "unknown mission 'swim'"});
  ExpectInputError(
      [&] { LoadMissionConfig(WriteMission(dir, "f.yaml", base + "tracker_preset: magic\n")); },
      {"f.yaml:12", "tracker_preset", "magic"});
  ExpectInputError([&] { LoadMissionConfig(WriteMission(dir, "g.yaml", "mission: [\n")); },
                   {"g.yaml", "malformed YAML"});
  ExpectInputError(
      [&] { LoadMissionConfig(WriteMission(dir, "h.yaml", Replace(base, "flat_seabed", "moon"))); },
      {"h.yaml:3", "moon"});
  ExpectInputError(
      [&] { LoadMissionConfig(WriteMission(dir, "i.yaml", base + "sequence: {rate_hz: 0}\n")); },
      {"i.yaml:12", "sequence.rate_hz must be > 0"});
  ExpectInputError(
      [&] { LoadMissionConfig(WriteMission(dir, "j.yaml", base + "sequence: {camra: {}}\n")); },
      {"j.yaml:12", "unknown key 'sequence.camra'"});
  ExpectInputError(
      [&] { LoadMissionConfig(WriteMission(dir, "k.yaml", base + "sequence: {rate_hz: 3}\n")); },
      {"k.yaml:12", "sequence.rate_hz", "divided by a whole number"});
  ExpectInputError([&] { LoadMissionConfig(dir / "missing.yaml"); }, {"missing.yaml", "not found"});
}

TEST(Simulate, FlatDiverMissionWritesEveryOutputAndKeepsItsAltitude) {
  testing::TempDir dir;
  const MissionConfig c = LoadMissionConfig(WriteMission(dir, "flat.yaml", kShortFlat));
  const SimulateSummary s = RunSimulation(c, dir / "out");
  EXPECT_EQ(s.steps, 400u);
  const fs::path out = dir / "out";
  for (const char* f : {"config.resolved.yaml", "metrics.json", "robot.tum", "diver.tum",
                        "track.tum", "samples.csv", "detections.csv", "downward_camera.tum",
                        "fig_diver_y.png", "fig_diver_y.svg", "fig_terrain_z.png",
                        "fig_top_view.svg", "fig_elevation_map.png", "fig_elevation_map.svg"}) {
    EXPECT_TRUE(fs::is_regular_file(out / f)) << f;
  }
  EXPECT_FALSE(fs::exists(out / "sequence"));  // no sequence block
  // Steady state over flat terrain: the issue's 0.1 m bound on the altitude error.
  auto metric = [&](const std::string& name) {
    for (const auto& [n, v] : s.metrics)
      if (n == name) return v;
    ADD_FAILURE() << name;
    return 0.0;
  };
  EXPECT_LT(metric("altitude_max_error_m"), 0.1);
  EXPECT_LT(metric("tracker_rmse_m"), 0.5);
  EXPECT_GT(metric("diver_in_view_fraction"), 0.9);
  // One TUM pose per control step, stamps on the 20 Hz grid.
  const std::vector<StampedPose> robot = ReadTumTrajectory(out / "robot.tum");
  ASSERT_EQ(robot.size(), 400u);
  EXPECT_NEAR(robot[399].stamp, 399 * 0.05, 1e-9);
  const std::string metrics = testing::ReadTextFile(out / "metrics.json");
  ExpectContains(metrics, "\"altitude_rmse_m\"");
  ExpectContains(metrics, "\"mission\": \"diver_following\"");
  const cv::Mat png = cv::imread((out / "fig_terrain_z.png").string());
  EXPECT_FALSE(png.empty());
  // Same seed: identical time series; the resolved config reloads to the same mission.
  RunSimulation(c, dir / "again");
  EXPECT_EQ(testing::ReadTextFile(out / "samples.csv"),
            testing::ReadTextFile(dir / "again" / "samples.csv"));
  const MissionConfig reloaded = LoadMissionConfig(out / "config.resolved.yaml");
  RunSimulation(reloaded, dir / "reloaded");
  EXPECT_EQ(testing::ReadTextFile(out / "samples.csv"),
            testing::ReadTextFile(dir / "reloaded" / "samples.csv"));
  // Another seed: other noise, other series.
  const MissionConfig other = LoadMissionConfig(dir / "flat.yaml", 4);
  RunSimulation(other, dir / "other");
  EXPECT_NE(testing::ReadTextFile(out / "samples.csv"),
            testing::ReadTextFile(dir / "other" / "samples.csv"));
  // The folder exists now: no silent overwrite.
  ExpectInputError([&] { RunSimulation(c, out); }, {"out"});
}

// A forward-camera sequence of a diver mission shows the diver where it swam: every frame's
// ground-truth diver pixels match the mission's own forward camera at that step (same rig
// camera, same poses; the diver follows the recorded diver.tum).
TEST(Simulate, ForwardSequenceShowsTheDiverWhereTheMissionSawIt) {
  testing::TempDir dir;
  const MissionConfig c = LoadMissionConfig(WriteMission(
      dir, "fwd.yaml", std::string(kShortFlat) + "sequence: {rate_hz: 5, view: forward}\n"));
  ASSERT_TRUE(c.sequence.has_value());
  EXPECT_EQ(c.sequence->view, SequenceView::kForward);
  const fs::path out = dir / "out";
  const SimulateSummary s = RunSimulation(c, out);
  ASSERT_EQ(s.sequence_frames, 100u);  // 20 s at 5 Hz

  std::vector<int> mission_pixels;  // per control step, from detections.csv
  std::istringstream detections(testing::ReadTextFile(out / "detections.csv"));
  std::string line;
  std::getline(detections, line);  // header
  while (std::getline(detections, line)) {
    std::istringstream fields(line);
    std::string field;
    for (int i = 0; i < 5; ++i) std::getline(fields, field, ',');
    mission_pixels.push_back(std::stoi(field));
  }
  ASSERT_EQ(mission_pixels.size(), 400u);
  int frames_with_diver = 0;
  for (int j = 0; j < 100; ++j) {
    char name[32];
    std::snprintf(name, sizeof(name), "%06d.png", j);
    const cv::Mat gt =
        cv::imread((out / "sequence" / "gt_labels" / name).string(), cv::IMREAD_UNCHANGED);
    ASSERT_EQ(gt.type(), CV_16UC1) << name;
    const int pixels = cv::countNonZero(gt == 5);  // scene_classes::kDiver
    const int expected = mission_pixels[std::size_t(4 * j)];
    EXPECT_NEAR(pixels, expected, 3 + 0.01 * expected) << "frame " << j;
    frames_with_diver += pixels > 100;
  }
  EXPECT_GT(frames_with_diver, 90) << "the followed diver is in (almost) every forward frame";
  // The sequence's spec names the diver path in the output folder, not the staging one.
  ExpectContains(testing::ReadTextFile(out / "sequence" / "spec.resolved.yaml"),
                 "path_file: " + (out / "diver.tum").string());
  // It carries the observed surface the scorer needs, as `reefmap generate`'s folders do.
  const GroundTruthSurface truth =
      LoadGroundTruthSurface(out / "sequence", out / "sequence" / kSceneMeshFile);
  EXPECT_GT(truth.observed_area_m2(), 1.0);
  EXPECT_LT(truth.num_observed_triangles(), truth.mesh().num_triangles());

  ExpectInputError(
      [&] {
        LoadMissionConfig(WriteMission(dir, "bad.yaml", std::string(kShortFlat) +
                                                            "sequence: {view: sideways}\n"));
      },
      {"bad.yaml:12", "sequence.view 'sideways' must be downward or forward"});
}

TEST(Simulate, StartBelowTheTerrainOrOffTheMapLeavesNothingBehind) {
  testing::TempDir dir;
  const MissionConfig below = LoadMissionConfig(
      WriteMission(dir, "below.yaml", Replace(kShortFlat, "[-10.0, 0.0, 3.0]", "[-10.0, 0.0, -1.0]")));
  ExpectInputError([&] { RunSimulation(below, dir / "out"); }, {"below the terrain"});
  const MissionConfig off = LoadMissionConfig(
      WriteMission(dir, "off.yaml", Replace(kShortFlat, "[-10.0, 0.0, 3.0]", "[-40.0, 0.0, 3.0]")));
  ExpectInputError([&] { RunSimulation(off, dir / "out"); }, {"no terrain under robot_start_W"});
  EXPECT_FALSE(fs::exists(dir / "out"));
  std::size_t entries = 0;
  for (const auto& e : fs::directory_iterator(dir.path())) entries += e.is_directory();
  EXPECT_EQ(entries, 0u);  // no staging folders left either
}

TEST(Simulate, ThesisThrustSignTurnsTheAuvAwayWhenItMustBackOffWhileDescending) {
  // Start 3 m behind the diver, 1.25 m above it: to descend and keep 2.5 m the AUV needs a
  // force backwards and down. Eq. 3.6's sign (thrust along the pitched-down nose stays > 0)
  // turns it round, the camera loses the diver; the horizontal-force sign keeps facing it.
  testing::TempDir dir;
  std::string near = Replace(kShortFlat, "[-10.0, 0.0, 3.0]", "[-8.0, 0.0, 3.0]");
  near = Replace(near, "amplitude_m: 1.0", "amplitude_m: 5.0");  // the thesis' flat-terrain path
  near = Replace(near, "metrics_start_s: 12.0", "metrics_start_s: 10.0");
  const MissionConfig fixed = LoadMissionConfig(WriteMission(dir, "fixed.yaml", near));
  const MissionConfig thesis = LoadMissionConfig(
      WriteMission(dir, "thesis.yaml", near + "  controller: {thrust_sign: equation_3_6}\n"));
  auto in_view = [](const SimulateSummary& s) {
    for (const auto& [n, v] : s.metrics)
      if (n == "diver_in_view_fraction") return v;
    return -1.0;
  };
  const SimulateSummary a = RunSimulation(fixed, dir / "fixed_out");
  const SimulateSummary b = RunSimulation(thesis, dir / "thesis_out");
  EXPECT_GT(in_view(a), 0.9);
  EXPECT_LT(in_view(b), 0.5);
}

}  // namespace
}  // namespace reefmap
