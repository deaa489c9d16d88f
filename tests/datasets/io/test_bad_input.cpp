// Every bad input the Foundation issue lists: a clear message naming file and line or frame.

#include <fstream>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "reefmap/datasets/io/image_io.h"
#include "reefmap/datasets/sequence_reader.h"
#include "reefmap/datasets/sequence_writer.h"
#include "support/expect_error.h"
#include "support/sequence_fixtures.h"
#include "support/temp_dir.h"

namespace reefmap {
namespace {

namespace fs = std::filesystem;
using testing::ExpectContains;
using testing::ExpectInputError;
using testing::TempDir;
using testing::WriteTextFile;

const PinholeCamera kCamera{40.0, 40.0, 15.5, 11.5, 32, 24};

fs::path WriteSequence(const fs::path& folder, std::size_t n = 3) {
  SequenceMetadata meta;
  meta.camera = kCamera;
  meta.classes = testing::TwoClasses();
  SequenceWriter w(folder, meta);
  for (std::size_t i = 0; i < n; ++i) w.Write(testing::MakeSyntheticFrame(kCamera, i, 1.0 + i, {0, 1}));
  w.Commit();
  return folder;
}

// Reads every frame; returns the reasons of the bad ones.
std::vector<std::string> BadFrameReasons(const fs::path& folder) {
  auto reader = OpenSequence(folder);
  std::vector<std::string> reasons;
  for (ReadResult r = reader->Next(); r.kind != ReadResult::Kind::kEnd; r = reader->Next()) {
    if (r.kind == ReadResult::Kind::kBadFrame) reasons.push_back(r.reason);
  }
  return reasons;
}

TEST(BadInput, MissingOrUnrecognisedFolder) {
  TempDir dir;
  ExpectInputError([&] { OpenSequence(dir / "nope"); }, {"nope", "not found"});
  fs::create_directories(dir / "empty");
  ExpectInputError([&] { OpenSequence(dir / "empty"); }, {"empty", "not a sequence folder"});
}

TEST(BadInput, MissingIndexFile) {
  TempDir dir;
  const fs::path seq = WriteSequence(dir / "seq");
  fs::remove(seq / "depth.txt");
  ExpectInputError([&] { OpenSequence(seq); }, {"depth.txt", "not found"});
}

TEST(BadInput, MissingImageIsABadFrameNamingFrameAndFile) {
  TempDir dir;
  const fs::path seq = WriteSequence(dir / "seq");
  fs::remove(seq / "depth" / "000001.png");
  const auto reasons = BadFrameReasons(seq);
  ASSERT_EQ(reasons.size(), 1u);
  ExpectContains(reasons[0], "frame 1");
  ExpectContains(reasons[0], "depth/000001.png");
  ExpectContains(reasons[0], "not found");
}

TEST(BadInput, TruncatedPngIsABadFrame) {
  TempDir dir;
  const fs::path seq = WriteSequence(dir / "seq");
  const fs::path png = seq / "rgb" / "000002.png";
  const auto size = fs::file_size(png);
  fs::resize_file(png, size / 2);
  const auto reasons = BadFrameReasons(seq);
  ASSERT_EQ(reasons.size(), 1u);
  ExpectContains(reasons[0], "frame 2");
  ExpectContains(reasons[0], "rgb/000002.png");
  ExpectContains(reasons[0], "truncated");
}

TEST(BadInput, GarbageBytesInAPngAreABadFrame) {
  TempDir dir;
  const fs::path seq = WriteSequence(dir / "seq");
  WriteTextFile(seq / "labels" / "000000.png", "this is not an image");
  const auto reasons = BadFrameReasons(seq);
  ASSERT_EQ(reasons.size(), 1u);
  ExpectContains(reasons[0], "labels/000000.png");
  ExpectContains(reasons[0], "not a PNG file");
}

TEST(BadInput, WrongImageSizeAndTypeAreBadFrames) {
  TempDir dir;
  const fs::path seq = WriteSequence(dir / "seq");
  cv::imwrite((seq / "rgb" / "000000.png").string(), cv::Mat(10, 10, CV_8UC3, cv::Scalar(0)));
  cv::imwrite((seq / "depth" / "000001.png").string(), cv::Mat(24, 32, CV_8UC1, cv::Scalar(9)));
  const auto reasons = BadFrameReasons(seq);
  ASSERT_EQ(reasons.size(), 2u);
  ExpectContains(reasons[0], "rgb/000000.png: image is 10x10, camera expects 32x24");
  ExpectContains(reasons[1], "depth/000001.png");
  ExpectContains(reasons[1], "16-bit");
}

TEST(BadInput, LabelIdOutsideTheClassListIsABadFrame) {
  TempDir dir;
  const fs::path seq = WriteSequence(dir / "seq");
  cv::Mat labels(24, 32, CV_16UC1, cv::Scalar(0));
  labels.at<std::uint16_t>(5, 7) = 42;
  WriteLabelPng(seq / "labels" / "000001.png", labels);
  const auto reasons = BadFrameReasons(seq);
  ASSERT_EQ(reasons.size(), 1u);
  ExpectContains(reasons[0], "frame 1");
  ExpectContains(reasons[0], "pixel (7, 5) has class id 42");
}

TEST(BadInput, NonMonotonicAndDuplicateStampsNameTheLine) {
  TempDir dir;
  const fs::path seq = WriteSequence(dir / "seq");
  WriteTextFile(seq / "rgb.txt", "# c\n1.0 rgb/000000.png\n3.0 rgb/000001.png\n2.0 rgb/000002.png\n");
  ExpectInputError([&] { OpenSequence(seq); }, {"rgb.txt:4", "earlier"});
  WriteTextFile(seq / "rgb.txt", "1.0 rgb/000000.png\n1.0 rgb/000001.png\n");
  ExpectInputError([&] { OpenSequence(seq); }, {"rgb.txt:2", "duplicates"});
}

TEST(BadInput, NanOrNonUnitQuaternionNamesTheLine) {
  TempDir dir;
  const fs::path seq = WriteSequence(dir / "seq");
  WriteTextFile(seq / "groundtruth.txt", "1.0 0 0 0 0 0 0 1\n2.0 0 0 0 nan 0 0 1\n");
  ExpectInputError([&] { OpenSequence(seq); }, {"groundtruth.txt:2", "qx"});
  WriteTextFile(seq / "groundtruth.txt", "1.0 0 0 0 0 0 0 1\n2.0 0 0 0 0.3 0.3 0.3 0.3\n");
  ExpectInputError([&] { OpenSequence(seq); }, {"groundtruth.txt:2", "unit quaternion"});
}

TEST(BadInput, MalformedSequenceYamlNamesTheLine) {
  TempDir dir;
  const fs::path seq = WriteSequence(dir / "seq");
  WriteTextFile(seq / "sequence.yaml", "format: reefmap_sequence\nversion: 1\ncamera: {fx: 1, fy\n");
  ExpectInputError([&] { OpenSequence(seq); }, {"sequence.yaml:", "malformed YAML"});
  WriteTextFile(seq / "sequence.yaml",
                "format: reefmap_sequence\nversion: 1\n"
                "camera: {fx: 40, fy: 40, cx: 15.5, cy: 11.5, width: 32, height: 24}\n"
                "depht_scale: 5000\n");
  ExpectInputError([&] { OpenSequence(seq); }, {"sequence.yaml:4", "unknown key 'depht_scale'"});
  WriteTextFile(seq / "sequence.yaml",
                "format: reefmap_sequence\nversion: 1\n"
                "camera: {fx: 40, fy: 0, cx: 15.5, cy: 11.5, width: 32, height: 24}\n");
  ExpectInputError([&] { OpenSequence(seq); }, {"sequence.yaml:3", "camera.fy"});
  WriteTextFile(seq / "sequence.yaml",
                "format: reefmap_sequence\nversion: 1\n"
                "camera: {fx: 40, fy: 40, cx: 15.5, cy: 11.5, width: 32, height: many}\n");
  ExpectInputError([&] { OpenSequence(seq); }, {"sequence.yaml:3", "camera.height", "wrong type"});
  WriteTextFile(seq / "sequence.yaml",
                "format: reefmap_sequence\nversion: 1\n"
                "camera: {fx: 40, fy: 40, cx: 15.5, cy: 11.5, width: 32, height: 24}\n"
                "classes:\n  - {id: 1, name: a}\n  - {id: 1, name: b}\n");
  ExpectInputError([&] { OpenSequence(seq); }, {"sequence.yaml", "duplicate class id 1"});
}

TEST(BadInput, LabelIndexMissingAnEntryIsRefused) {
  TempDir dir;
  const fs::path seq = WriteSequence(dir / "seq");
  WriteTextFile(seq / "labels.txt", "1.0 labels/000000.png\n3.0 labels/000002.png\n");
  ExpectInputError([&] { OpenSequence(seq); }, {"labels.txt", "frame 1"});
}

TEST(BadInput, OdometryRequestedButAbsent) {
  TempDir dir;
  const fs::path seq = WriteSequence(dir / "seq");
  SequenceReadOptions o;
  o.pose_source = PoseSource::kOdometry;
  ExpectInputError([&] { OpenSequence(seq, o); }, {"odometry.txt", "needs this file"});
  // TUM and ICL-NUIM recordings carry only their ground truth: odometry is refused, not replaced.
  testing::WriteTumFixture(dir / "tum");
  ExpectInputError([&] { OpenSequence(dir / "tum", o); }, {"tum", "pose source 'odometry'", "reefmap sequence"});
}

TEST(BadInput, IclRawDepthWithTooFewValuesAndPoseWithoutDirection) {
  TempDir dir;
  testing::WriteIclRawFixture(dir / "raw", 2, 8, 6, 1.0);
  WriteTextFile(dir / "cam.yaml",
                "camera: {fx: 6, fy: -6, cx: 3.5, cy: 2.5, width: 8, height: 6}\n");
  WriteTextFile(dir / "raw" / "scene_00_0000.depth", "1 2 3\n");
  WriteTextFile(dir / "raw" / "scene_00_0001.txt", "cam_pos = [0, 0, 0]';\ncam_up = [0, 1, 0]';\n");
  SequenceReadOptions o;
  o.camera_preset = (dir / "cam.yaml").string();
  auto reader = OpenSequence(dir / "raw", o);
  ReadResult r0 = reader->Next();
  ASSERT_EQ(r0.kind, ReadResult::Kind::kBadFrame);
  ExpectContains(r0.reason, "scene_00_0000.depth: holds 3 values, expected 48");
  ReadResult r1 = reader->Next();
  ASSERT_EQ(r1.kind, ReadResult::Kind::kBadFrame);
  ExpectContains(r1.reason, "scene_00_0001.txt: missing cam_dir");
}

TEST(BadInput, UnknownFormatAndPresetNames) {
  SequenceFormat format = SequenceFormat::kAuto;
  ExpectInputError([&] { ParseEnum("kitti", &format).ThrowIfError(); },
                   {"unknown sequence format 'kitti'", "valid: auto, reefmap, tum, icl"});
  PoseSource source = PoseSource::kGroundTruth;
  ExpectInputError([&] { ParseEnum("vio", &source).ThrowIfError(); }, {"vio", "groundtruth, odometry"});
  TempDir dir;
  testing::WriteTumFixture(dir / "tum");
  SequenceReadOptions o;
  o.camera_preset = "no_such_camera";
  ExpectInputError([&] { OpenSequence(dir / "tum", o); }, {"no_such_camera", "cameras"});
}

}  // namespace
}  // namespace reefmap
