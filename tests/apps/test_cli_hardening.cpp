// The CLI against a hostile user: --overwrite never deletes what reefmap did not write (the
// input, its parents, the current or home folder, a file, someone else's folder); unreadable
// frames, empty maps, absurd resolutions and far or non-finite poses end with a message and
// exit 1 instead of exit 0, a signal or a flood of warnings; a damaged sequence is noticed when
// it is opened.

#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include "reefmap/datasets/io/image_io.h"
#include "reefmap/datasets/sequence_writer.h"
#include "support/expect_error.h"
#include "support/sequence_fixtures.h"
#include "support/process.h"
#include "support/temp_dir.h"

namespace reefmap {
namespace {

namespace fs = std::filesystem;
using testing::CliOptions;
using testing::ExpectContains;
using testing::ReadTextFile;
using testing::RunCli;
using testing::RunCliWith;
using testing::TempDir;
using testing::WriteTextFile;

// A reefmap sequence of `frames` frames (32x24 unless `width` says otherwise), written by reefmap
// (so it carries the marker).
// Poses are moved by `offset_y_m` along y.
fs::path WriteSequence(const fs::path& folder, int frames = 5, int width = 32, double offset_y_m = 0.0) {
  SequenceMetadata meta;
  const int height = width * 3 / 4;
  meta.camera = PinholeCamera{1.25 * width, 1.25 * width, 0.5 * width - 0.5, 0.5 * height - 0.5, width, height};
  meta.classes = testing::TwoClasses();
  SequenceWriter w(folder, meta);
  for (int i = 0; i < frames; ++i) {
    Frame f = testing::MakeSyntheticFrame(meta.camera, i, 2.0 + 0.5 * i, {0, 1});
    f.T_W_C.translation().y() += offset_y_m;
    w.Write(f);
  }
  w.Commit();
  return folder;
}

std::size_t FileCount(const fs::path& folder) {
  std::size_t n = 0;
  for (const auto& e : fs::recursive_directory_iterator(folder)) n += e.is_regular_file();
  return n;
}

TEST(CliOutputPaths, OverwriteRefusesTheInputItsParentsTheWorkingAndHomeFolders) {
  TempDir dir;
  const fs::path seq = WriteSequence(dir / "data" / "seq");
  fs::create_directories(dir / "data" / "sub");
  const std::size_t files = FileCount(dir.path());
  const std::string map = "map " + seq.string() + " --method voxel --quiet --overwrite --out ";
  std::string out;
  for (const std::string& target :
       {seq.string(), (dir / "data").string(), (dir / "data").string() + "/",
        (dir / "data").string() + "/.", (dir / "data" / "sub").string() + "/..",
        (seq / "..").string()}) {
    SCOPED_TRACE(target);
    EXPECT_EQ(RunCli(map + target, &out), 1) << out;
    ExpectContains(out, "an input of this command");
  }
  // The working folder (the input inside it), and the home folder.
  CliOptions in_data;
  in_data.cwd = dir / "data";
  EXPECT_EQ(RunCliWith({"map", "seq", "--method", "voxel", "--quiet", "--overwrite", "--out", "."},
                       in_data, &out), 1) << out;
  ExpectContains(out, "refusing to replace");
  CliOptions with_home;
  with_home.env = {"HOME=" + (dir / "home").string()};
  WriteSequence(dir / "home");  // even a folder reefmap wrote
  EXPECT_EQ(RunCliWith({"map", seq.string(), "--method", "voxel", "--quiet", "--overwrite", "--out",
                        (dir / "home").string()}, with_home, &out), 1) << out;
  ExpectContains(out, "is the home folder");
  EXPECT_EQ(FileCount(dir.path()), files + FileCount(dir / "home")) << "nothing was deleted";
  // `generate` into the folder of its spec.
  WriteTextFile(dir / "specs" / "room.yaml",
                "scene: indoor_room\ncamera: {fx: 40, fy: 40, cx: 15.5, cy: 11.5, width: 32, height: 24}\n"
                "trajectory: {type: orbit, frames: 2, rate_hz: 10, centre_m: [0, 0, 0.3], radius_m: 1.5, "
                "height_above_m: 1.0, revolutions: 0.1}\n");
  EXPECT_EQ(RunCli("generate " + (dir / "specs" / "room.yaml").string() + " --quiet --overwrite --out " +
                       (dir / "specs").string(), &out), 1) << out;
  ExpectContains(out, "an input of this command");
  EXPECT_TRUE(fs::is_regular_file(dir / "specs" / "room.yaml"));
}

TEST(CliOutputPaths, OverwriteRefusesAFileAndAFolderOfOtherFiles) {
  TempDir dir;
  const fs::path seq = WriteSequence(dir / "seq");
  WriteTextFile(dir / "notes.txt", "keep");
  WriteTextFile(dir / "thesis" / "main.tex", "keep");
  std::string out;
  const std::string map = "map " + seq.string() + " --method voxel --quiet --overwrite --out ";
  EXPECT_EQ(RunCli(map + (dir / "notes.txt").string(), &out), 1) << out;
  ExpectContains(out, "is a file");
  EXPECT_EQ(RunCli(map + (dir / "thesis").string(), &out), 1) << out;
  ExpectContains(out, "did not write");
  EXPECT_EQ(ReadTextFile(dir / "notes.txt"), "keep");
  EXPECT_EQ(ReadTextFile(dir / "thesis" / "main.tex"), "keep");
  // Its own output is replaced.
  ASSERT_EQ(RunCli(map + (dir / "out").string(), &out), 0) << out;
  ASSERT_EQ(RunCli(map + (dir / "out").string(), &out), 0) << out;
  EXPECT_TRUE(fs::is_regular_file(dir / "out" / "map.ply"));
  // preview: an existing file only with --overwrite, never a file of the input.
  const std::string preview = "preview " + seq.string() + " --frame 1 --out ";
  EXPECT_EQ(RunCli(preview + (dir / "notes.txt").string(), &out), 1) << out;
  ExpectContains(out, "already exists");
  EXPECT_EQ(ReadTextFile(dir / "notes.txt"), "keep");
  EXPECT_EQ(RunCli(preview + (seq / "rgb" / "000000.png").string() + " --overwrite", &out), 1) << out;
  ExpectContains(out, "inside an input");
  ASSERT_EQ(RunCli(preview + (dir / "sheet.png").string(), &out), 0) << out;
  ASSERT_EQ(RunCli(preview + (dir / "sheet.png").string() + " --overwrite", &out), 0) << out;
  // A runs folder of other files.
  WriteTextFile(dir / "exp.yaml", "experiment: e\ndatasets: [{name: s, sequence: seq}]\n"
                                  "methods: [{mapper: voxel}]\n");
  EXPECT_EQ(RunCli("run " + (dir / "exp.yaml").string() + " --quiet --runs " + (dir / "thesis").string(), &out), 1)
      << out;
  ExpectContains(out, "holds other files");
}

TEST(CliBadFrames, AnUnreadableFrameFailsTheMapUnlessAllowed) {
  TempDir dir;
  const fs::path seq = WriteSequence(dir / "seq", 8);
  {
    const std::string png = ReadTextFile(seq / "depth" / "000003.png");
    WriteTextFile(seq / "depth" / "000003.png", png.substr(0, png.size() / 2));
  }
  std::string out;
  const std::string map = "map " + seq.string() + " --method voxel --quiet --out ";
  EXPECT_EQ(RunCli(map + (dir / "a").string(), &out), 1) << out;
  ExpectContains(out, "1 of 8 frames could not be mapped");
  ExpectContains(out, "000003.png");
  ExpectContains(out, "--allow-bad-frames");
  EXPECT_FALSE(fs::exists(dir / "a"));
  ASSERT_EQ(RunCli(map + (dir / "b").string() + " --allow-bad-frames", &out), 0) << out;
  ExpectContains(out, "mapped     7 frames");
  ExpectContains(ReadTextFile(dir / "b" / "log.txt"), "000003.png");
  // No frame at all is never a map, allowed or not.
  for (int i = 0; i < 8; ++i) {
    char name[32];
    std::snprintf(name, sizeof(name), "%06d.png", i);
    WriteTextFile(seq / "depth" / name, "");
  }
  EXPECT_EQ(RunCli(map + (dir / "c").string() + " --allow-bad-frames", &out), 1) << out;
  ExpectContains(out, "no frame was mapped");
  EXPECT_FALSE(fs::exists(dir / "c"));
}

TEST(CliBadFrames, AMapOfNothingIsAnError) {
  TempDir dir;
  SequenceMetadata meta;
  meta.camera = PinholeCamera{40.0, 40.0, 15.5, 11.5, 32, 24};
  meta.classes = testing::TwoClasses();
  {
    SequenceWriter w(dir / "seq", meta);
    for (int i = 0; i < 3; ++i) {
      Frame f = testing::MakeSyntheticFrame(meta.camera, i, 1.0 + i, {0, 1});
      f.depth_m.setTo(0.0f);  // no depth anywhere: readable frames, nothing to map
      w.Write(f);
    }
    w.Commit();
  }
  std::string out;
  EXPECT_EQ(RunCli("map " + (dir / "seq").string() + " --method voxel --quiet --out " + (dir / "m").string(), &out), 1)
      << out;
  ExpectContains(out, "the map is empty");
  EXPECT_EQ(out.find("Input point cloud has no data"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(dir / "m"));
}

TEST(CliResources, AnAbsurdResolutionFailsUpFrontWithoutASignal) {
  TempDir dir;
  const fs::path seq = WriteSequence(dir / "seq", 8, 320);
  std::string out;
  for (const char* set : {"--method octomap --set options.resolution_m=0.0001",
                                 "--method voxel --set options.voxel_size_m=0.0001",
                                 "--method voxel --set options.truncation_distance_m=1000 --set options.max_depth_m=1000"}) {
    SCOPED_TRACE(set);
    EXPECT_EQ(RunCli("map " + seq.string() + " " + set + " --quiet --out " + (dir / "m").string(), &out), 1) << out;
    ExpectContains(out, "max_map_memory_gb");
    EXPECT_FALSE(fs::exists(dir / "m"));
  }
  // The same map with the limit raised far enough is accepted by the estimate; a lowered limit
  // refuses an ordinary map.
  EXPECT_EQ(RunCli("map " + seq.string() + " --method voxel --quiet --limit max_map_memory_gb=0.000001 --out " +
                       (dir / "m").string(), &out), 1) << out;
  ExpectContains(out, "max_map_memory_gb = 1e-06");
  EXPECT_EQ(RunCli("map " + seq.string() + " --method voxel --quiet --limit bogus=1 --out " + (dir / "m").string(), &out),
            1) << out;
  ExpectContains(out, "unknown limit 'bogus'");
}

// A TUM folder whose ground truth is moved by `offset_m` along y.
fs::path TumWithOffset(const fs::path& folder, double offset_m) {
  testing::TumFixtureOptions o;
  o.frames = 4;
  testing::WriteTumFixture(folder, o);
  std::istringstream in(ReadTextFile(folder / "groundtruth.txt"));
  std::ostringstream shifted;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') {
      shifted << line << "\n";
      continue;
    }
    std::istringstream cols(line);
    std::string stamp;
    double tx, ty, tz;
    std::string rest;
    cols >> stamp >> tx >> ty >> tz;
    std::getline(cols, rest);
    shifted.precision(17);
    shifted << stamp << " " << tx << " " << ty + offset_m << " " << tz << rest << "\n";
  }
  WriteTextFile(folder / "groundtruth.txt", shifted.str());
  return folder;
}

TEST(CliPoses, NonFiniteAndFarPosesAreNamed) {
  TempDir dir;
  const fs::path far = WriteSequence(dir / "far", 5, 32, 1e6);
  std::string out;
  // 1e6 m: float32 coordinates there are 6.25 cm apart; the map is made, with a warning.
  ASSERT_EQ(RunCli("map " + far.string() + " --method voxel --quiet --out " + (dir / "m").string(), &out), 0) << out;
  ExpectContains(out, "warning: frame 0");
  ExpectContains(out, "62.5");
  // OctoMap's keys reach ±1638 m at 5 cm: one message per frame, not one per point.
  EXPECT_EQ(RunCli("map " + far.string() + " --method octomap --quiet --out " + (dir / "o").string(), &out), 1) << out;
  ExpectContains(out, "outside OctoMap's key range");
  EXPECT_LT(std::count(out.begin(), out.end(), '\n'), 30) << out;
  // -1e308 is a number, but no camera position.
  const fs::path huge = TumWithOffset(dir / "huge", -1e308);
  EXPECT_EQ(RunCli("info " + huge.string(), &out), 1) << out;
  ExpectContains(out, "groundtruth.txt:");
  ExpectContains(out, "ty is");
  EXPECT_EQ(out.find("inf m"), std::string::npos) << out;
}

TEST(CliSequenceChecks, ADamagedOrForeignSceneMeshAndWrongImageTypesAreNamed) {
  TempDir dir;
  const fs::path seq = WriteSequence(dir / "seq");
  std::string out;
  const std::string yaml = ReadTextFile(seq / "sequence.yaml");
  WriteTextFile(seq / "sequence.yaml", yaml + "scene_mesh: /etc/passwd\n");
  EXPECT_EQ(RunCli("info " + seq.string(), &out), 1) << out;
  ExpectContains(out, "must be a file inside the sequence folder");
  WriteTextFile(seq / "sequence.yaml", yaml + "scene_mesh: ../elsewhere.ply\n");
  EXPECT_EQ(RunCli("info " + seq.string(), &out), 1) << out;
  ExpectContains(out, "without '..'");
  WriteTextFile(seq / "sequence.yaml", yaml + "scene_mesh: scene.ply\n");
  EXPECT_EQ(RunCli("info " + seq.string(), &out), 1) << out;
  ExpectContains(out, "scene.ply not found");
  WriteTextFile(seq / "scene.ply", "ply\nformat binary_little_endian 1.0\nelement vertex 1000\n"
                                   "property float x\nproperty float y\nproperty float z\nend_header\nabc");
  EXPECT_EQ(RunCli("info " + seq.string(), &out), 1) << out;
  ExpectContains(out, "scene.ply");
  ExpectContains(out, "truncated or damaged");
  WriteTextFile(seq / "sequence.yaml", yaml);
  // A grey image listed as a colour frame.
  cv::Mat grey(24, 32, CV_8UC1, cv::Scalar(90));
  cv::imwrite((seq / "rgb" / "000002.png").string(), grey);
  EXPECT_EQ(RunCli("info " + seq.string(), &out), 1) << out;
  ExpectContains(out, "000002.png: an rgb frame must be an 8-bit RGB PNG, this one is 8-bit grey");
}

TEST(CliRun, AFailedSweepSaysWhatFailedNotThatTheRunsFolderIsMissing) {
  TempDir dir;
  const fs::path seq = WriteSequence(dir / "seq");
  WriteTextFile(seq / "depth" / "000001.png", "");
  WriteTextFile(dir / "exp.yaml", "experiment: e\ndatasets: [{name: s, sequence: seq}]\n"
                                  "methods: [{mapper: voxel}]\n");
  std::string out;
  EXPECT_EQ(RunCli("run " + (dir / "exp.yaml").string() + " --quiet --runs " + (dir / "runs").string(), &out), 1) << out;
  ExpectContains(out, "1 failed");
  ExpectContains(out, "1 of 5 frames could not be mapped");
  ExpectContains(out, "no complete run of e to tabulate");
  EXPECT_EQ(out.find("runs folder not found"), std::string::npos) << out;
  // The failed run is not complete: the next run tries again; allowed, it completes.
  EXPECT_EQ(RunCli("run " + (dir / "exp.yaml").string() + " --quiet --runs " + (dir / "runs").string(), &out), 1) << out;
  ExpectContains(out, "0 skipped");
  WriteTextFile(dir / "exp.yaml", "experiment: e\ndatasets: [{name: s, sequence: seq, allow_bad_frames: true}]\n"
                                  "methods: [{mapper: voxel}]\n");
  ASSERT_EQ(RunCli("run " + (dir / "exp.yaml").string() + " --quiet --runs " + (dir / "runs").string(), &out), 0) << out;
  ExpectContains(ReadTextFile(dir / "runs" / "e" / "s" / "voxel" / "1" / "log.txt"), "000001.png");
}

// Every YAML file the CLI reads (a --config, a run's config.resolved.yaml) goes through the strict
// loader: missing, malformed or duplicate-keyed, it is one message naming the file and line, and
// exit 1 with nothing written.
TEST(CliYamlFiles, ABadFileIsOneMessageNamingFileAndLineAndExitsOne) {
  TempDir dir;
  const fs::path seq = WriteSequence(dir / "seq");
  struct Case {
    std::string name, text, fragment;
  };
  const Case cases[] = {
      {"dup.yaml", "options: {}\nsemantics: {}\noptions: {}\n", "dup.yaml:3: duplicate key 'options'"},
      {"bad.yaml", "options: {voxel_size_m: 0.05\nsemantics: [\n", "bad.yaml:"},
      {"two.yaml", "options: {}\n---\noptions: {}\n", "two.yaml:2: a second YAML document"},
      {"missing.yaml", "", "missing.yaml: file not found"},
  };
  for (const Case& c : cases) {
    if (!c.text.empty()) WriteTextFile(dir / c.name, c.text);
    const fs::path out = dir / ("out_" + c.name);
    std::string text;
    EXPECT_EQ(RunCli("map " + seq.string() + " --method voxel --quiet --config " + (dir / c.name).string() +
                         " --out " + out.string(), &text), 1) << text;
    ExpectContains(text, c.fragment);
    EXPECT_EQ(testing::CountOccurrences(text, "error: "), 1u) << text;
    EXPECT_FALSE(fs::exists(out)) << c.name;
  }
  // The tables and figures read every run's config.resolved.yaml the same way.
  const fs::path run = dir / "runs" / "e" / "s" / "voxel" / "1";
  WriteTextFile(run / "run.json", "{}\n");
  WriteTextFile(run / "config.resolved.yaml", "experiment: e\nseed: 1\nexperiment: f\n");
  for (const std::string& verb :
       {std::string("table "), "figures --no-renders --out " + (dir / "fig").string() + " "}) {
    std::string text;
    EXPECT_EQ(RunCli(verb + (dir / "runs").string(), &text), 1) << text;
    ExpectContains(text, (run / "config.resolved.yaml").string() + ":3: duplicate key 'experiment'");
  }
}

}  // namespace
}  // namespace reefmap
