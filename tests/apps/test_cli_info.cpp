// `reefmap info` on the three layouts, and its exit codes on bad input.

#include <gtest/gtest.h>

#include "reefmap/core/version.h"
#include "reefmap/datasets/sequence_writer.h"
#include "reefmap/experiments/build_info.h"
#include "support/expect_error.h"
#include "support/sequence_fixtures.h"
#include "support/temp_dir.h"

namespace reefmap {
namespace {

namespace fs = std::filesystem;
using testing::ExpectContains;
using testing::RunCli;
using testing::TempDir;

// `reefmap --version` names the commit the binary was built from, as every run.json records it.
TEST(CliInfo, VersionNamesTheBuildCommit) {
  std::string out;
  ASSERT_EQ(RunCli("--version", &out), 0) << out;
  ExpectContains(out, kReefmapVersion);
  ExpectContains(out, std::string("(commit ") + BuildCommit() + ")");
}

TEST(CliInfo, ReefmapSequence) {
  TempDir dir;
  SequenceMetadata meta;
  meta.camera = PinholeCamera{40.0, 40.0, 15.5, 11.5, 32, 24};
  meta.classes = testing::TwoClasses();
  meta.provenance["spec"] = "unit test";
  SequenceWriter w(dir / "seq", meta);
  for (int i = 0; i < 5; ++i) w.Write(testing::MakeSyntheticFrame(meta.camera, i, 2.0 + 0.5 * i, {0, 1}));
  w.Commit();
  std::string out;
  ASSERT_EQ(RunCli("info " + (dir / "seq").string(), &out), 0) << out;
  ExpectContains(out, "format       reefmap");
  ExpectContains(out, "5 associated (5 good, 0 bad)");
  ExpectContains(out, "32x24");
  ExpectContains(out, "duration     2.000 s");
  ExpectContains(out, "blue_object");
  ExpectContains(out, "trajectory   ");
  ExpectContains(out, "provenance   spec: unit test");
  // 767 of 768 pixels have depth (MakeSyntheticFrame leaves pixel (0, 0) empty).
  ExpectContains(out, "99.9 % valid");
}

TEST(CliInfo, TumFolderIsAutoDetected) {
  TempDir dir;
  testing::TumFixtureOptions o;
  o.frames = 3;
  o.width = 640;
  o.height = 480;
  testing::WriteTumFixture(dir / "rgbd_dataset_freiburg2_desk", o);
  std::string out;
  ASSERT_EQ(RunCli("info " + (dir / "rgbd_dataset_freiburg2_desk").string(), &out), 0) << out;
  ExpectContains(out, "format       tum");
  ExpectContains(out, "tum_fr2");
  ExpectContains(out, "fx 520.900");
  ExpectContains(out, "3 associated");
}

TEST(CliInfo, IclFolderWithExplicitFormat) {
  TempDir dir;
  testing::WriteIclTumFixture(dir / "icl", 2, 640, 480);
  std::string out;
  ASSERT_EQ(RunCli("info --format icl " + (dir / "icl").string(), &out), 0) << out;
  ExpectContains(out, "format       icl");
  ExpectContains(out, "fy -480.000");
}

TEST(CliInfo, BadInputExitsNonZeroWithTheReason) {
  TempDir dir;
  std::string out;
  EXPECT_EQ(RunCli("info " + (dir / "missing").string(), &out), 1);
  ExpectContains(out, "error: ");
  ExpectContains(out, "not found");

  testing::TumFixtureOptions o;
  o.frames = 2;
  o.width = 640;
  o.height = 480;
  testing::WriteTumFixture(dir / "tum", o);
  for (const auto& e : fs::directory_iterator(dir / "tum" / "rgb")) {
    fs::resize_file(e.path(), 100);
    break;
  }
  EXPECT_EQ(RunCli("info " + (dir / "tum").string(), &out), 1) << out;
  ExpectContains(out, "bad frame: frame ");
  ExpectContains(out, "truncated");
  EXPECT_EQ(RunCli("info --allow-bad-frames " + (dir / "tum").string(), &out), 0) << out;
}

TEST(CliInfo, UsageErrorsAndHelp) {
  std::string out;
  EXPECT_EQ(RunCli("info", &out), 2) << out;  // missing folder
  EXPECT_EQ(RunCli("info --format kitti x", &out), 2) << out;
  EXPECT_EQ(RunCli("--help", &out), 0);
  ExpectContains(out, "info");
  EXPECT_EQ(RunCli("info --help", &out), 0);
  ExpectContains(out, "--pose-source");
}

}  // namespace
}  // namespace reefmap
