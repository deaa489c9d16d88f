#include <gtest/gtest.h>

#include "reefmap/core/frame.h"

namespace reefmap {
namespace {

PinholeCamera SmallCamera() { return PinholeCamera{50, 50, 15.5, 11.5, 32, 24}; }

Frame SmallFrame() {
  Frame f;
  f.index = 4;
  f.rgb = cv::Mat(24, 32, CV_8UC3, cv::Scalar(1, 2, 3));
  f.depth_m = cv::Mat(24, 32, CV_32FC1, cv::Scalar(1.0));
  f.has_pose = true;
  return f;
}

TEST(Frame, ValidFrameValidates) { EXPECT_TRUE(SmallFrame().Validate(SmallCamera()).ok()); }

TEST(Frame, WrongSizeNamesFrameImageAndSizes) {
  Frame f = SmallFrame();
  f.depth_m = cv::Mat(10, 32, CV_32FC1);
  const std::string m = f.Validate(SmallCamera()).message();
  EXPECT_NE(m.find("frame 4"), std::string::npos) << m;
  EXPECT_NE(m.find("depth"), std::string::npos) << m;
  EXPECT_NE(m.find("32x10"), std::string::npos) << m;
}

TEST(Frame, WrongTypeAndNanPoseAreRejected) {
  Frame f = SmallFrame();
  f.labels = cv::Mat(24, 32, CV_8UC1);
  EXPECT_NE(f.Validate(SmallCamera()).message().find("labels"), std::string::npos);
  f = SmallFrame();
  f.T_W_C.translation().y() = std::nan("");
  EXPECT_NE(f.Validate(SmallCamera()).message().find("not finite"), std::string::npos);
}

TEST(Frame, ProbabilityImagesMayHaveAnyChannelCount) {
  Frame f = SmallFrame();
  f.probabilities = cv::Mat(24, 32, CV_32FC(7));
  EXPECT_TRUE(f.Validate(SmallCamera()).ok());
  f.probabilities = cv::Mat(24, 32, CV_8UC(7));
  EXPECT_FALSE(f.Validate(SmallCamera()).ok());
}

TEST(Frame, InvalidDepthValues) {
  EXPECT_TRUE(IsValidDepth(0.5f));
  EXPECT_FALSE(IsValidDepth(0.0f));
  EXPECT_FALSE(IsValidDepth(-1.0f));
  EXPECT_FALSE(IsValidDepth(std::numeric_limits<float>::quiet_NaN()));
  EXPECT_FALSE(IsValidDepth(std::numeric_limits<float>::infinity()));
}

}  // namespace
}  // namespace reefmap
