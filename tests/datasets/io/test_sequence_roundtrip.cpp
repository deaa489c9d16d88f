#include <gtest/gtest.h>

#include "reefmap/datasets/sequence_reader.h"
#include "reefmap/datasets/sequence_writer.h"
#include "support/expect_error.h"
#include "support/fixtures.h"
#include "support/temp_dir.h"

namespace reefmap {
namespace {

namespace fs = std::filesystem;
using testing::ExpectInputError;
using testing::MakeSyntheticFrame;
using testing::TempDir;

SequenceMetadata SmallMetadata() {
  SequenceMetadata m;
  m.camera = PinholeCamera{40.0, -41.5, 15.5, 11.25, 32, 24};
  m.classes = testing::TwoClasses();
  m.provenance["generator"] = "test";
  return m;
}

bool SameBytes(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() &&
         std::equal(a.datastart, a.dataend, b.datastart);
}

fs::path WriteSmallSequence(const fs::path& folder, std::size_t n, bool drift,
                            std::vector<Frame>* written = nullptr) {
  const SequenceMetadata meta = SmallMetadata();
  SequenceWriter writer(folder, meta);
  for (std::size_t i = 0; i < n; ++i) {
    Frame f = MakeSyntheticFrame(meta.camera, i, 10.0 + 0.1 * i, {0, 1});
    f.gt_labels = f.labels.clone();
    f.gt_labels.at<std::uint16_t>(3, 3) = 1;
    if (drift) {
      f.T_W_C_gt = f.T_W_C;
      f.T_W_C.translation().x() += 0.01 * i;
    }
    writer.Write(f);
    if (written != nullptr) written->push_back(f);
  }
  writer.Commit();
  return folder;
}

TEST(SequenceRoundTrip, DepthLabelsAndPosesComeBackExactly) {
  TempDir dir;
  std::vector<Frame> written;
  const fs::path folder = WriteSmallSequence(dir / "seq", 4, false, &written);
  auto reader = OpenSequence(folder);
  const SequenceInfo& info = reader->info();
  EXPECT_EQ(info.format, SequenceFormat::kReefmap);
  EXPECT_EQ(info.num_frames, 4u);
  EXPECT_TRUE(info.camera == SmallMetadata().camera) << "negative fy must survive sequence.yaml";
  EXPECT_TRUE(info.classes == testing::TwoClasses());
  EXPECT_TRUE(info.has_labels && info.has_gt_labels && info.has_trajectory);
  EXPECT_EQ(info.provenance.at("generator"), "test");
  for (std::size_t i = 0; i < 4; ++i) {
    ReadResult r = reader->Next();
    ASSERT_EQ(r.kind, ReadResult::Kind::kFrame) << r.reason;
    EXPECT_TRUE(SameBytes(r.frame.depth_m, written[i].depth_m)) << "depth must be bit-exact";
    EXPECT_TRUE(SameBytes(r.frame.labels, written[i].labels));
    EXPECT_TRUE(SameBytes(r.frame.gt_labels, written[i].gt_labels));
    EXPECT_TRUE(SameBytes(r.frame.rgb, written[i].rgb));
    EXPECT_NEAR(r.frame.stamp, written[i].stamp, 1e-6);
    ASSERT_TRUE(r.frame.has_pose);
    EXPECT_NEAR((r.frame.T_W_C.matrix() - written[i].T_W_C.matrix()).norm(), 0.0, 1e-7);
  }
  EXPECT_EQ(reader->Next().kind, ReadResult::Kind::kEnd);
  reader->Rewind();
  EXPECT_EQ(reader->Next().index, 0u);
}

TEST(SequenceRoundTrip, OdometryPoseSourceKeepsTheExactPoseBeside) {
  TempDir dir;
  std::vector<Frame> written;
  WriteSmallSequence(dir / "seq", 3, true, &written);
  SequenceReadOptions o;
  o.pose_source = PoseSource::kOdometry;
  auto reader = OpenSequence(dir / "seq", o);
  for (std::size_t i = 0; i < 3; ++i) {
    ReadResult r = reader->Next();
    ASSERT_EQ(r.kind, ReadResult::Kind::kFrame) << r.reason;
    ASSERT_TRUE(r.frame.T_W_C_gt.has_value());
    EXPECT_NEAR((r.frame.T_W_C.matrix() - written[i].T_W_C.matrix()).norm(), 0.0, 1e-7);
    EXPECT_NEAR((r.frame.T_W_C_gt->matrix() - written[i].T_W_C_gt->matrix()).norm(), 0.0, 1e-7);
  }
  // Ground truth by default: the drift is gone.
  auto gt_reader = OpenSequence(dir / "seq");
  gt_reader->Next();
  ReadResult r = gt_reader->Next();
  EXPECT_NEAR((r.frame.T_W_C.matrix() - written[1].T_W_C_gt->matrix()).norm(), 0.0, 1e-7);
}

TEST(SequenceWriter, InterruptedWriteLeavesNothingThatLooksComplete) {
  TempDir dir;
  {
    SequenceWriter writer(dir / "seq", SmallMetadata());
    writer.Write(MakeSyntheticFrame(SmallMetadata().camera, 0, 1.0));
    EXPECT_TRUE(fs::exists(writer.staging_folder() / "rgb"));
  }  // destroyed without Commit()
  EXPECT_FALSE(fs::exists(dir / "seq"));
  EXPECT_TRUE(fs::is_empty(dir.path())) << "staging folder must be removed";
}

TEST(SequenceWriter, RefusesBadFramesAndExistingFolders) {
  TempDir dir;
  const SequenceMetadata meta = SmallMetadata();
  SequenceWriter writer(dir / "seq", meta);
  Frame wrong = MakeSyntheticFrame(PinholeCamera{40, 40, 10, 10, 20, 20}, 0, 1.0);
  ExpectInputError([&] { writer.Write(wrong); }, {"frame 0", "20x20", "32x24"});
  writer.Write(MakeSyntheticFrame(meta.camera, 0, 2.0));
  ExpectInputError([&] { writer.Write(MakeSyntheticFrame(meta.camera, 1, 2.0)); },
                   {"frame 1", "does not increase"});
  writer.Commit();
  ExpectInputError([&] { SequenceWriter again(dir / "seq", meta); }, {"already exists"});
  SequenceWriterOptions overwrite;
  overwrite.overwrite = true;
  SequenceWriter replace(dir / "seq", meta, overwrite);
  replace.Write(MakeSyntheticFrame(meta.camera, 0, 1.0));
  replace.Write(MakeSyntheticFrame(meta.camera, 1, 2.0));
  replace.Commit();
  EXPECT_EQ(OpenSequence(dir / "seq")->info().num_frames, 2u);
}

TEST(SequenceWriter, DepthBeyondThePngRangeIsCountedNotWrapped) {
  TempDir dir;
  SequenceMetadata meta = SmallMetadata();
  SequenceWriter writer(dir / "seq", meta);
  Frame f = MakeSyntheticFrame(meta.camera, 0, 1.0);
  f.depth_m.at<float>(2, 2) = 20.0f;  // 20 m · 5000 > 65535
  f.depth_m.at<float>(2, 3) = std::numeric_limits<float>::quiet_NaN();
  writer.Write(f);
  EXPECT_EQ(writer.Commit().depth_pixels_clipped, 1u);
  ReadResult r = OpenSequence(dir / "seq")->Next();
  EXPECT_EQ(r.frame.depth_m.at<float>(2, 2), 0.0f);
  EXPECT_EQ(r.frame.depth_m.at<float>(2, 3), 0.0f);
}

}  // namespace
}  // namespace reefmap
