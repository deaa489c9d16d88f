// TUM RGB-D and ICL-NUIM loaders on small folders the tests write in those layouts.

#include <gtest/gtest.h>

#include "reefmap/datasets/io/image_io.h"
#include "reefmap/datasets/sequence_reader.h"
#include "support/expect_error.h"
#include "support/sequence_fixtures.h"
#include "support/temp_dir.h"

namespace reefmap {
namespace {

namespace fs = std::filesystem;
using testing::TempDir;
using testing::WriteTextFile;

// A camera preset for the small fixture images (the real presets are 640x480).
fs::path WriteSmallPreset(const fs::path& dir, double fx, double fy, int w, int h) {
  const fs::path file = dir / "small_camera.yaml";
  WriteTextFile(file, "camera: {fx: " + std::to_string(fx) + ", fy: " + std::to_string(fy) +
                          ", cx: " + std::to_string((w - 1) / 2.0) + ", cy: " +
                          std::to_string((h - 1) / 2.0) + ", width: " + std::to_string(w) +
                          ", height: " + std::to_string(h) + "}\ndepth_scale: 5000\n");
  return file;
}

TEST(TumLoader, AssociatesJitteredStampsAndInterpolatesGroundTruth) {
  TempDir dir;
  const fs::path folder = dir / "rgbd_dataset_freiburg1_xyz";
  testing::TumFixtureOptions o;
  const auto stamps = testing::WriteTumFixture(folder, o);
  SequenceReadOptions ro;
  ro.camera_preset = WriteSmallPreset(dir.path(), 50, 50, o.width, o.height).string();
  auto reader = OpenSequence(folder, ro);
  EXPECT_EQ(reader->info().format, SequenceFormat::kTum);
  EXPECT_EQ(reader->info().num_frames, o.frames);
  EXPECT_EQ(reader->info().unmatched_depth, o.extra_depth);
  PinholeCamera cam;
  cam.width = o.width;
  cam.height = o.height;
  for (std::size_t i = 0; i < o.frames; ++i) {
    ReadResult r = reader->Next();
    ASSERT_EQ(r.kind, ReadResult::Kind::kFrame) << r.reason;
    EXPECT_DOUBLE_EQ(r.frame.stamp, stamps[i]);
    // Depth i was written from synthetic frame i: association picked the right partner.
    const Frame expected = testing::MakeSyntheticFrame(cam, i, stamps[i]);
    EXPECT_EQ(cv::norm(r.frame.depth_m, expected.depth_m, cv::NORM_INF), 0.0);
    // Ground truth is at 100 Hz with its own stamps: interpolated to the rgb stamp.
    ASSERT_TRUE(r.frame.has_pose);
    const SE3d truth = testing::SyntheticPose(stamps[i] - stamps[0]);
    EXPECT_LT((r.frame.T_W_C.translation() - truth.translation()).norm(), 2e-5);
  }
}

TEST(TumLoader, PicksTheIntrinsicsOfTheSensorFromTheFolderName) {
  TempDir dir;
  for (const auto& [name, fx] : std::vector<std::pair<std::string, double>>{
           {"rgbd_dataset_freiburg1_desk", 517.3},
           {"rgbd_dataset_freiburg2_xyz", 520.9},
           {"rgbd_dataset_freiburg3_office", 535.4},
           {"my_recording", 525.0}}) {
    testing::TumFixtureOptions o;
    o.width = 640;
    o.height = 480;
    o.frames = 1;
    testing::WriteTumFixture(dir / name, o);
    EXPECT_DOUBLE_EQ(OpenSequence(dir / name)->info().camera.fx, fx) << name;
  }
}

TEST(IclLoader, TumLayoutUsesNegativeFyAndFreiburgGroundTruth) {
  TempDir dir;
  testing::WriteIclTumFixture(dir / "living_room_traj0_frei_png", 3, 640, 480);
  auto reader = OpenSequence(dir / "living_room_traj0_frei_png");
  EXPECT_EQ(reader->info().format, SequenceFormat::kIcl);
  EXPECT_DOUBLE_EQ(reader->info().camera.fy, -480.0);
  EXPECT_DOUBLE_EQ(reader->info().camera.fx, 481.2);
  EXPECT_EQ(reader->info().num_frames, 3u);
  PinholeCamera cam;
  for (std::size_t i = 0; i < 3; ++i) {
    ReadResult r = reader->Next();
    ASSERT_EQ(r.kind, ReadResult::Kind::kFrame) << r.reason;
    ASSERT_TRUE(r.frame.has_pose);
    const SE3d truth = testing::MakeSyntheticFrame(cam, i, double(i)).T_W_C;
    EXPECT_LT((r.frame.T_W_C.matrix() - truth.matrix()).norm(), 1e-7);
  }
}

TEST(IclLoader, RawLayoutConvertsRayLengthToZDepthAndReadsPoses) {
  TempDir dir;
  const int w = 40, h = 30;
  const double fx = 481.2 * w / 640.0, fy = -480.0 * h / 480.0;
  testing::WriteIclRawFixture(dir / "raw", 2, w, h, 2.5);
  SequenceReadOptions ro;
  ro.format = SequenceFormat::kIcl;
  ro.camera_preset = WriteSmallPreset(dir.path(), fx, fy, w, h).string();
  auto reader = OpenSequence(dir / "raw", ro);
  EXPECT_EQ(reader->info().num_frames, 2u);
  ReadResult r0 = reader->Next();
  ASSERT_EQ(r0.kind, ReadResult::Kind::kFrame) << r0.reason;
  double max_error = 0.0;
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      max_error = std::max(max_error, std::abs(r0.frame.depth_m.at<float>(v, u) - 2.5));
    }
  }
  EXPECT_LT(max_error, 1e-5) << "a fronto-parallel plane has constant z-depth";
  // cam_dir = +z, cam_up = +y: identity rotation in the ICL-NUIM convention (hence fy < 0).
  EXPECT_NEAR((r0.frame.T_W_C.linear() - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-12);
  ReadResult r1 = reader->Next();
  EXPECT_NEAR(r1.frame.T_W_C.translation().x(), 0.1, 1e-12);
  EXPECT_NEAR(r1.frame.stamp, 1.0 / 30.0, 1e-12);
}

TEST(IclLoader, RawPoseFromAnOrbitingCameraIsARotation) {
  TempDir dir;
  testing::WriteTextFile(dir / "p.txt",
                         "cam_pos = [1, 2, 3]';\ncam_dir = [-0.3, 0.1, -0.9]';\n"
                         "cam_up = [0, 1, 0]';\n");
  // Same parsing path as the reader, through a one-frame folder.
  const int w = 8, h = 6;
  testing::WriteIclRawFixture(dir / "one", 1, w, h, 1.0);
  fs::copy_file(dir / "p.txt", dir / "one" / "scene_00_0000.txt", fs::copy_options::overwrite_existing);
  SequenceReadOptions ro;
  ro.camera_preset = WriteSmallPreset(dir.path(), 6, -6, w, h).string();
  ReadResult r = OpenSequence(dir / "one", ro)->Next();
  ASSERT_EQ(r.kind, ReadResult::Kind::kFrame) << r.reason;
  const Eigen::Matrix3d R = r.frame.T_W_C.linear();
  EXPECT_NEAR((R.transpose() * R - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-12);
  EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
  EXPECT_NEAR((R.col(2) - Eigen::Vector3d(-0.3, 0.1, -0.9).normalized()).norm(), 0.0, 1e-12);
  EXPECT_GT(R.col(1).y(), 0.0) << "camera y follows cam_up";
}

}  // namespace
}  // namespace reefmap
