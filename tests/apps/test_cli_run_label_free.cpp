// `reefmap run` over label-free datasets: a TUM RGB-D recording (no classes, no scene mesh) and a
// reefmap sequence without labels (scene mesh kept) beside the labelled original. Three mappers
// run on all three; what cannot be scored is left out of metrics.json, shows as an empty cell
// in the table (not 0) and is noted once per dataset.

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "support/expect_error.h"
#include "support/label_free.h"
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

TEST(CliRunLabelFree, GeometryIsScoredSemanticCellsStayEmptyAndEachDatasetIsNotedOnce) {
  TempDir dir;
  const testing::LabelFreeSequences room = testing::WriteLabelFreeSequences(dir / "room", 5);
  std::string config = R"(experiment: label_free
datasets:
  - {name: tum_room, sequence: TUM, format: tum, camera: CAMERA}
  - {name: stripped_room, sequence: STRIPPED}
  - {name: room, sequence: LABELLED}
methods:
  - {name: surfel, mapper: surfel, options: {superpixels: {grid_size_px: 4}}}
  - {name: voxel, mapper: voxel, options: {voxel_size_m: 0.1, truncation_distance_m: 0.3}}
  - {name: octomap, mapper: octomap, options: {resolution_m: 0.1},
     semantics: {model: multiclass_logodds}}
seeds: [1]
metrics: [geometry, semantics, runtime]
evaluation: {geometry: {sampling: {density_per_m2: 2000}}}
table: {metrics: [accuracy, mIoU, frame time]}
)";
  for (const auto& [key, path] : {std::pair<std::string, fs::path>{"TUM", room.tum},
                                  {"CAMERA", room.tum_camera},
                                  {"STRIPPED", room.reefmap},
                                  {"LABELLED", room.labelled}}) {
    config.replace(config.find(key), key.size(), path.string());
  }
  WriteTextFile(dir / "exp.yaml", config);
  std::string out;
  ASSERT_EQ(RunCli("run " + (dir / "exp.yaml").string() + " --runs " + (dir / "runs").string() +
                       " --quiet",
                   &out),
            0)
      << out;
  ExpectContains(out, "9 run, 0 skipped (complete), 0 failed");
  // One note per dataset and reason, however many methods ran on it.
  EXPECT_EQ(
      CountOccurrences(out, "note: dataset tum_room: the sequence has no classes: geometry only"),
      1u)
      << out;
  EXPECT_EQ(CountOccurrences(out, "note: dataset tum_room: the sequence has no scene mesh; not "
                                  "scored: geometry and semantics\n"),
            1u)
      << out;
  EXPECT_EQ(CountOccurrences(out, "65535 = unknown); not scored: semantics\n"), 2u) << out;
  EXPECT_EQ(CountOccurrences(out, "note: dataset stripped_room: the sequence has no classes"), 1u)
      << out;
  EXPECT_EQ(CountOccurrences(out, "note: dataset stripped_room: the sequence has no scene mesh"),
            0u)
      << out;
  EXPECT_EQ(CountOccurrences(out, "note: dataset room:"), 0u) << out;

  // Markdown: empty cells are "–"; the label-free rows have no mIoU, the TUM rows no accuracy.
  for (const char* method : {"surfel", "voxel", "octomap"}) {
    const std::string m = method;
    ExpectContains(out, "| tum_room | " + m + " | – | – | ");
    ExpectContains(out, "| stripped_room | " + m + " | ");
    EXPECT_EQ(CountOccurrences(out, "| stripped_room | " + m + " | – |"), 0u)
        << m << ": no accuracy\n"
        << out;
    EXPECT_EQ(CountOccurrences(out, "| room | " + m + " | – |"), 0u) << out;
  }
  ASSERT_EQ(RunCli("table " + (dir / "runs" / "label_free").string() + " --config " +
                       (dir / "exp.yaml").string() + " --format csv",
                   &out),
            0)
      << out;
  // CSV: mean, std and n per column; no value is an empty mean with n = 0, never a 0.
  for (const char* method : {"surfel", "voxel", "octomap"}) {
    const std::string m = method;
    ExpectContains(out, "tum_room," + m + ",,,0,,,0,");
    const auto row = out.find("stripped_room," + m + ",");
    ASSERT_NE(row, std::string::npos) << out;
    const std::string line = out.substr(row, out.find('\n', row) - row);
    ExpectContains(line, ",1,,,0,");  // accuracy has its one seed, mIoU none
  }

  // Each run's log says it once; metrics.json has no semantic groups for label-free data.
  const fs::path run = dir / "runs" / "label_free" / "stripped_room" / "voxel" / "1";
  const std::string log = ReadTextFile(run / "log.txt");
  EXPECT_EQ(CountOccurrences(log, "note: the sequence has no classes"), 1u) << log;
  const std::string metrics = ReadTextFile(run / "metrics.json");
  ExpectContains(metrics, "\"geometry\"");
  EXPECT_EQ(metrics.find("\"map_semantics\""), std::string::npos);
  EXPECT_EQ(metrics.find("\"class_area\""), std::string::npos);
  EXPECT_EQ(metrics.find("\"frame_segmentation\""), std::string::npos);
  const std::string labelled =
      ReadTextFile(dir / "runs" / "label_free" / "room" / "voxel" / "1" / "metrics.json");
  ExpectContains(labelled, "\"map_semantics\"");
}

TEST(CliRunLabelFree, DatasetCameraIsCheckedWhereTheConfigSaysIt) {
  TempDir dir;
  fs::create_directories(dir / "seq");
  WriteTextFile(dir / "exp.yaml",
                "experiment: x\n"
                "datasets:\n"
                "  - {name: a, sequence: seq, format: tum,\n"
                "     camera: no_such_camera}\n"
                "methods: [{mapper: voxel}]\n");
  std::string out;
  EXPECT_EQ(RunCli("run " + (dir / "exp.yaml").string() + " --runs " + (dir / "runs").string() +
                       " --quiet",
                   &out),
            1)
      << out;
  ExpectContains(out, "exp.yaml:4");
  ExpectContains(out, "datasets[0].camera");
  ExpectContains(out, "no_such_camera");
}

}  // namespace
}  // namespace reefmap
