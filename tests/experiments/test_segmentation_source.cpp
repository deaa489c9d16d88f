#include <gtest/gtest.h>

#include "reefmap/experiments/segmentation_source.h"
#include "support/expect_error.h"

namespace reefmap {
namespace {

using testing::ExpectInputError;

const ClassList kClasses({{10, "floor"}, {13, "blue_object"}});

Frame BlueAndGreyFrame() {
  Frame f;
  f.index = 3;
  f.rgb = cv::Mat(4, 6, CV_8UC3, cv::Scalar(128, 128, 128));
  f.rgb(cv::Rect(0, 0, 3, 4)).setTo(cv::Scalar(20, 40, 220));  // RGB order: blue on the left
  f.labels = cv::Mat(4, 6, CV_16UC1, cv::Scalar(10));
  f.gt_labels = cv::Mat(4, 6, CV_16UC1, cv::Scalar(13));
  return f;
}

SegmentationSourceOptions Read(const std::string& yaml) {
  YAML::Node resolved;
  return ReadSegmentationSource(YAML::Load(yaml), {"m.yaml", "methods[0]."}, kClasses, &resolved);
}

TEST(SegmentationSource, ColourThresholdLabelsBluePixelsWithTheNamedClasses) {
  const auto o = Read("{source: colour_threshold, object_class: blue_object, background_class: floor}");
  Frame f = BlueAndGreyFrame();
  ASSERT_TRUE(ApplySegmentationSource(o, &f).ok());
  EXPECT_EQ(f.labels.at<std::uint16_t>(1, 1), 13);
  EXPECT_EQ(f.labels.at<std::uint16_t>(1, 4), 10);
}

TEST(SegmentationSource, SequenceGroundTruthAndNone) {
  Frame f = BlueAndGreyFrame();
  ASSERT_TRUE(ApplySegmentationSource(Read("{}"), &f).ok());
  EXPECT_EQ(f.labels.at<std::uint16_t>(0, 0), 10) << "sequence labels are kept";
  ASSERT_TRUE(ApplySegmentationSource(Read("{source: ground_truth}"), &f).ok());
  EXPECT_EQ(f.labels.at<std::uint16_t>(0, 0), 13);
  ASSERT_TRUE(ApplySegmentationSource(Read("{source: none}"), &f).ok());
  EXPECT_TRUE(f.labels.empty());
  Frame no_gt = BlueAndGreyFrame();
  no_gt.gt_labels.release();
  EXPECT_NE(ApplySegmentationSource(Read("{source: ground_truth}"), &no_gt).message().find("frame 3"),
            std::string::npos);
}

TEST(SegmentationSource, BadBlocksNameKeyAndClass) {
  ExpectInputError([] { Read("{source: cnn}"); }, {"methods[0].segmentation.source", "cnn"});
  ExpectInputError([] { Read("{source: colour_threshold, object_class: coral, background_class: floor}"); },
                   {"segmentation.object_class", "no class 'coral'", "blue_object"});
  ExpectInputError([] { Read("{source: colour_threshold}"); }, {"needs object_class"});
  ExpectInputError([] { Read("{sorce: none}"); }, {"unknown key 'methods[0].segmentation.sorce'"});
}

}  // namespace
}  // namespace reefmap
