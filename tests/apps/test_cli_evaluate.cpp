// `reefmap evaluate` and external methods from the command line: a map of "another system"
// (another mapper's output, rewritten in another tool's PLY dialect with its own class ids)
// scored against a sequence, a run's map re-scored with its resolved config, the errors, and an
// experiment whose external method is tabled beside reefmap's mappers.

#include <cstdio>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "reefmap/datasets/map_io/ply_io.h"
#include "reefmap/eval/report/metrics_report.h"
#include "support/expect_error.h"
#include "support/temp_dir.h"

namespace reefmap {
namespace {

namespace fs = std::filesystem;
using testing::CountOccurrences;
using testing::ExpectContains;
using testing::ReadTextFile;
using testing::RunCli;
using testing::TempDir;
using testing::WriteTextFile;

constexpr const char* kRoom = R"(scene: indoor_room
seed: 1
camera: {fx: 66, fy: 66, cx: 39.5, cy: 29.5, width: 80, height: 60}
trajectory: {type: orbit, frames: 6, rate_hz: 10, centre_m: [0, 0, 0.3], radius_m: 1.5, height_above_m: 1.0, revolutions: 0.25}
)";

constexpr const char* kVoxel = " --method voxel --set options.voxel_size_m=0.05 --quiet";

// `cloud` in another tool's ascii PLY dialect: double positions, normal_x…, a "semantic" label
// holding their ids (100 + class id), colours as diffuse_*, and a field reefmap does not know.
void WriteForeignPly(const fs::path& path, const MapCloud& cloud) {
  std::string text = "ply\nformat ascii 1.0\ncomment exported by another mapper\nelement vertex " +
                     std::to_string(cloud.elements.size()) +
                     "\nproperty double x\nproperty double y\nproperty double z\n"
                     "property float normal_x\nproperty float normal_y\nproperty float normal_z\n"
                     "property float radius\nproperty uchar diffuse_red\nproperty uchar diffuse_green\n"
                     "property uchar diffuse_blue\nproperty int semantic\nproperty float quality\nend_header\n";
  char line[256];
  for (const MapElement& e : cloud.elements) {
    std::snprintf(line, sizeof(line), "%.9g %.9g %.9g %.9g %.9g %.9g %.9g %d %d %d %d 1\n", e.p_W.x(),
                  e.p_W.y(), e.p_W.z(), e.n_W.x(), e.n_W.y(), e.n_W.z(), e.radius_m, e.r, e.g, e.b,
                  e.label == kUnknownClassId ? 0 : 100 + e.label);
    text += line;
  }
  WriteTextFile(path, text);
}

// Their class map: 100 + id → the sequence's class names, 0 → ignore.
void WriteClassMap(const fs::path& path, const fs::path& sequence) {
  const YAML::Node seq = YAML::LoadFile((sequence / "sequence.yaml").string());
  std::string text = "0: ignore\n";
  for (const auto& c : seq["classes"]) {
    text += std::to_string(100 + c["id"].as<int>()) + ": " + c["name"].as<std::string>() + "\n";
  }
  WriteTextFile(path, text);
}

std::string Cli(const std::string& args, int expected_exit = 0) {
  std::string out;
  EXPECT_EQ(RunCli(args, &out), expected_exit) << args << "\n" << out;
  return out;
}

TEST(CliEvaluate, ScoresAForeignMapAndReproducesARun) {
  TempDir dir;
  WriteTextFile(dir / "room.yaml", kRoom);
  Cli("generate " + (dir / "room.yaml").string() + " --out " + (dir / "seq").string());
  Cli("map " + (dir / "seq").string() + kVoxel + " --out " + (dir / "vox").string());
  WriteForeignPly(dir / "theirs.ply", ReadCloudPly(dir / "vox" / "map.ply"));
  WriteClassMap(dir / "their_classes.yaml", dir / "seq");

  const std::string out = Cli("evaluate " + (dir / "seq").string() + " --map " +
                              (dir / "theirs.ply").string() + " --class-map " +
                              (dir / "their_classes.yaml").string() + " --out " + (dir / "ev").string());
  ExpectContains(out, "PLY ascii");
  ExpectContains(out, "ignored: quality");
  ExpectContains(out, "labels     'semantic' on elements through");
  ExpectContains(out, "geometry   accuracy");
  ExpectContains(out, "semantics  mIoU");
  const std::string json = ReadTextFile(dir / "ev" / "metrics.json");
  ExpectContains(json, "\"fields_found\"");
  ExpectContains(json, "\"diffuse_red\"");
  ExpectContains(json, "\"map_semantics\"");
  EXPECT_TRUE(fs::exists(dir / "ev" / "config.resolved.yaml"));

  // Without the class map their ids are not the sequence's: an error naming the file.
  const std::string bad = Cli("evaluate " + (dir / "seq").string() + " --map " +
                                  (dir / "theirs.ply").string() + " --out " + (dir / "ev_bad").string(),
                              1);
  ExpectContains(bad, "theirs.ply");
  ExpectContains(bad, "not a class id of the sequence");
  EXPECT_FALSE(fs::exists(dir / "ev_bad")) << "no half-written result";

  // The same map in millimetres: refused, saying why.
  MapCloud mm = ReadCloudPly(dir / "vox" / "map.ply");
  for (MapElement& e : mm.elements) e.p_W *= 1000.0f;
  WriteCloudPly(dir / "mm.ply", mm);
  const std::string far = Cli("evaluate " + (dir / "seq").string() + " --map " + (dir / "mm.ply").string() +
                                  " --out " + (dir / "ev_mm").string(),
                              1);
  ExpectContains(far, "mm.ply: median distance");
  ExpectContains(far, "wrong frame or units?");
  ExpectContains(far, "millimetres");

  // A trajectory whose stamps do not overlap the ground truth's.
  WriteTextFile(dir / "late.tum", "1000 0 0 0 0 0 0 1\n1001 1 0 0 0 0 0 1\n1002 2 0 0 0 0 0 1\n");
  const std::string late = Cli("evaluate " + (dir / "seq").string() + " --map " +
                                   (dir / "vox" / "map.ply").string() + " --trajectory " +
                                   (dir / "late.tum").string() + " --out " + (dir / "ev_t").string(),
                               1);
  ExpectContains(late, "late.tum");
  ExpectContains(late, "no overlapping stamps");
}

TEST(CliEvaluate, BadConfigNamesTheFileAndLine) {
  TempDir dir;
  WriteTextFile(dir / "room.yaml", kRoom);
  Cli("generate " + (dir / "room.yaml").string() + " --out " + (dir / "seq").string());
  Cli("map " + (dir / "seq").string() + kVoxel + " --out " + (dir / "vox").string());
  const std::string evaluate = "evaluate " + (dir / "seq").string() + " --map " +
                               (dir / "vox" / "map.ply").string() + " --out " +
                               (dir / "ev").string() + " --config ";
  struct Case {
    const char* name;
    const char* text;
    const char* expected;
  };
  const Case cases[] = {
      {"malformed.yaml", "evaluation: {geometry: [\n", "malformed.yaml:"},
      {"duplicate.yaml", "geometry: {}\ngeometry: {}\n", "duplicate.yaml:2"},
      {"seed.yaml", "experiment: e\nmethod: {name: m}\nseed: [1]\n", "seed.yaml:3: expected seed"},
      {"metrics.yaml", "experiment: e\nmethod: {name: m}\nmetrics: [geometry, {a: 1}]\n",
       "metrics.yaml:3: expected metrics"},
  };
  for (const Case& c : cases) {
    WriteTextFile(dir / c.name, c.text);
    ExpectContains(Cli(evaluate + (dir / c.name).string(), 1), c.expected);
    EXPECT_FALSE(fs::exists(dir / "ev")) << c.name << ": no half-written result";
  }
  ExpectContains(Cli(evaluate + (dir / "missing.yaml").string(), 1), "missing.yaml");
}

TEST(CliEvaluate, OverwriteNeverReplacesWhatItReads) {
  TempDir dir;
  WriteTextFile(dir / "room.yaml", kRoom);
  Cli("generate " + (dir / "room.yaml").string() + " --out " + (dir / "seq").string());
  Cli("map " + (dir / "seq").string() + kVoxel + " --out " + (dir / "vox").string());
  const std::string evaluate =
      "evaluate " + (dir / "seq").string() + " --map " + (dir / "vox" / "map.ply").string();
  // --out at the sequence, at the folder holding the map, or at their parent: refused, intact.
  for (const fs::path& out : {dir / "seq", dir / "vox", dir.path()}) {
    const std::string refused = Cli(evaluate + " --out " + out.string() + " --overwrite", 1);
    ExpectContains(refused, "refusing to replace it");
    EXPECT_TRUE(fs::exists(dir / "seq" / "sequence.yaml")) << out;
    EXPECT_TRUE(fs::exists(dir / "vox" / "map.ply")) << out;
  }
}

TEST(CliEvaluate, RunsMapRescoredWithItsResolvedConfigGivesItsMetrics) {
  TempDir dir;
  WriteTextFile(dir / "room.yaml", kRoom);
  WriteTextFile(dir / "exp.yaml", R"(experiment: rt
datasets: [{name: room, generate: room.yaml}]
methods:
  - {name: surfel, mapper: surfel, options: {superpixels: {grid_size_px: 4}}}
seeds: [2]
metrics: [geometry, semantics, class_area, trajectory]
evaluation: {geometry: {thresholds_m: [0.02, 0.05], sampling: {density_per_m2: 10000}}}
)");
  Cli("run " + (dir / "exp.yaml").string() + " --runs " + (dir / "runs").string() + " --quiet");
  const fs::path run = dir / "runs" / "rt" / "room" / "surfel" / "2";
  const YAML::Node resolved = YAML::LoadFile((run / "config.resolved.yaml").string());
  Cli("evaluate " + resolved["dataset"]["sequence_folder"].as<std::string>() + " --map " +
      (run / "map.ply").string() + " --trajectory " + (run / "trajectory.tum").string() +
      " --config " + (run / "config.resolved.yaml").string() + " --out " + (dir / "ev").string());
  const auto values = [](const fs::path& file, const char* drop) {
    std::vector<std::pair<std::string, double>> out;
    for (const auto& kv : FlattenMetricsJson(ReadTextFile(file), file.string())) {
      bool keep = kv.first.rfind(drop, 0) != 0;
      // Scored while mapping (the frames, the poses the mapper was given), not from the files.
      for (const char* mapping : {"/frame_segmentation", "/fusion", "/ate_input"}) {
        keep = keep && kv.first.rfind(mapping, 0) != 0;
      }
      if (keep) out.push_back(kv);
    }
    return out;
  };
  const auto expected = values(run / "metrics.json", "/runtime");
  const auto actual = values(dir / "ev" / "metrics.json", "/input");
  ASSERT_EQ(expected.size(), actual.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ(expected[i].first, actual[i].first);
    if (!std::isnan(expected[i].second)) {
      EXPECT_EQ(expected[i].second, actual[i].second) << expected[i].first;
    }
  }
  ExpectContains(ReadTextFile(dir / "ev" / "metrics.json"), "\"0.05\"");  // the run's thresholds
}

TEST(CliRunExternal, ExternalMethodIsTabledBesideTheMappersAndMissingFilesAreListedFirst) {
  TempDir dir;
  WriteTextFile(dir / "room.yaml", kRoom);
  // "Their" maps: another mapper's output per seed, rewritten in their dialect and class ids.
  for (int seed : {1, 2}) {
    const std::string s = std::to_string(seed);
    Cli("generate " + (dir / "room.yaml").string() + " --seed " + s + " --out " + (dir / ("seq" + s)).string());
    Cli("map " + (dir / ("seq" + s)).string() + " --method octomap --set options.resolution_m=0.05 --quiet --out " +
        (dir / ("oct" + s)).string());
    fs::create_directories(dir / "theirs" / "room");
    WriteForeignPly(dir / "theirs" / "room" / (s + ".ply"), ReadCloudPly(dir / ("oct" + s) / "map.ply"));
  }
  WriteClassMap(dir / "their_classes.yaml", dir / "seq1");
  const std::string config = R"(experiment: ext
datasets: [{name: room, generate: room.yaml}]
methods:
  - {name: voxel, mapper: voxel, options: {voxel_size_m: 0.05}}
  - name: their_octomap
    external: {map: "theirs/{dataset}/{seed}.ply", class_map: their_classes.yaml}
seeds: [1, 2]
metrics: [geometry, semantics, runtime]
table: {metrics: [accuracy, F@2cm, mIoU, frame time]}
)";
  WriteTextFile(dir / "ext.yaml", config);
  const std::string out = Cli("run " + (dir / "ext.yaml").string() + " --runs " + (dir / "runs").string() + " --quiet");
  ExpectContains(out, "| room | their_octomap |");
  ExpectContains(out, "| room | voxel |");
  ExpectContains(out, "not measured: runtime");
  // Two seeds: mean ± std in every scored cell of the external row; its frame time is empty.
  const std::string row = out.substr(out.find("| room | their_octomap |"));
  EXPECT_NE(row.substr(0, row.find('\n')).find("±"), std::string::npos) << row;
  EXPECT_NE(row.substr(0, row.find('\n')).find("| – |"), std::string::npos) << row;
  const fs::path ext_run = dir / "runs" / "ext" / "room" / "their_octomap" / "1";
  for (const char* f : {"metrics.json", "map.ply", "config.resolved.yaml", "log.txt", "run.json"}) {
    EXPECT_TRUE(fs::exists(ext_run / f)) << f;
  }
  ExpectContains(ReadTextFile(ext_run / "metrics.json"), "\"input\"");
  // Unchanged files: skipped; a changed file makes the run stale like a changed config.
  ExpectContains(Cli("run " + (dir / "ext.yaml").string() + " --runs " + (dir / "runs").string() + " --quiet"),
                 "0 run, 4 skipped");
  WriteForeignPly(dir / "theirs" / "room" / "2.ply", ReadCloudPly(dir / "oct1" / "map.ply"));
  ExpectContains(Cli("run " + (dir / "ext.yaml").string() + " --runs " + (dir / "runs").string() + " --quiet", 1),
                 "different config");

  // Missing files: listed once each, with their runs, before anything runs.
  WriteTextFile(dir / "missing.yaml",
                "experiment: missing\ndatasets: [{name: room, generate: room.yaml}]\nmethods:\n"
                "  - {name: voxel, mapper: voxel}\n  - name: theirs\n"
                "    external: {map: 'theirs/{dataset}/{seed}.ply', trajectory: 'traj/{dataset}.tum'}\n"
                "seeds: [1, 2, 3]\n");
  const std::string missing = Cli("run " + (dir / "missing.yaml").string() + " --runs " + (dir / "runs2").string() + " --quiet", 1);
  ExpectContains(missing, "2 file(s) of external methods not found");
  ExpectContains(missing, "room/3.ply (run missing/room/theirs/3)");
  ExpectContains(missing, "traj/room.tum (runs missing/room/theirs/1, missing/room/theirs/2, missing/room/theirs/3)");
  EXPECT_EQ(CountOccurrences(missing, "traj/room.tum"), 1u);
  EXPECT_FALSE(fs::exists(dir / "runs2" / "missing")) << "nothing ran";
}

}  // namespace
}  // namespace reefmap
