// Colour-threshold segmentation (thesis §4.5) and binary masks in the thesis' convention.

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "reefmap/core/class_list.h"
#include "reefmap/core/segmentation/binary_mask.h"
#include "reefmap/core/segmentation/colour_threshold.h"

namespace reefmap {
namespace {

// A small scene: grey background, a blue box, a cyan box, a dark-blue (almost black) box, a
// pale-blue (desaturated) box and a red box.
cv::Mat SyntheticScene() {
  cv::Mat rgb(40, 60, CV_8UC3, cv::Scalar(128, 128, 128));
  rgb(cv::Rect(5, 5, 10, 10)).setTo(cv::Scalar(30, 60, 220));    // blue, hue ≈ 231°
  rgb(cv::Rect(20, 5, 10, 10)).setTo(cv::Scalar(20, 200, 200));  // cyan, hue 180°
  rgb(cv::Rect(35, 5, 10, 10)).setTo(cv::Scalar(5, 5, 25));      // blue hue but value ≈ 0.1
  rgb(cv::Rect(5, 25, 10, 10)).setTo(cv::Scalar(180, 190, 220)); // hue 225°, saturation ≈ 0.18
  rgb(cv::Rect(20, 25, 10, 10)).setTo(cv::Scalar(220, 30, 20));  // red, hue ≈ 357°
  return rgb;
}

// Reference: OpenCV's float HSV conversion (H in degrees, S and V in [0, 1]).
cv::Mat ReferenceLabels(const cv::Mat& rgb, const ColourThresholdOptions& o) {
  cv::Mat rgb_f, hsv;
  rgb.convertTo(rgb_f, CV_32FC3, 1.0 / 255.0);
  cv::cvtColor(rgb_f, hsv, cv::COLOR_RGB2HSV);
  cv::Mat labels(rgb.size(), CV_16UC1);
  for (int v = 0; v < rgb.rows; ++v) {
    for (int u = 0; u < rgb.cols; ++u) {
      const cv::Vec3f p = hsv.at<cv::Vec3f>(v, u);
      const bool hue = o.hue_min_deg <= o.hue_max_deg
                           ? p[0] >= o.hue_min_deg && p[0] <= o.hue_max_deg
                           : p[0] >= o.hue_min_deg || p[0] <= o.hue_max_deg;
      const bool in = hue && p[1] >= o.saturation_min && p[1] <= o.saturation_max &&
                      p[2] >= o.value_min && p[2] <= o.value_max;
      labels.at<std::uint16_t>(v, u) = in ? o.object_class_id : o.background_class_id;
    }
  }
  return labels;
}

TEST(ColourThreshold, DefaultsSegmentOnlyTheSaturatedBlueBox) {
  ColourThresholdOptions options;
  options.object_class_id = 7;
  options.background_class_id = 3;
  const cv::Mat rgb = SyntheticScene();
  cv::Mat labels;
  ASSERT_TRUE(SegmentByColourThreshold(rgb, options, 0, &labels).ok());
  ASSERT_EQ(labels.type(), CV_16UC1);
  ASSERT_EQ(labels.size(), rgb.size());
  EXPECT_EQ(cv::countNonZero(labels == 7), 100);
  EXPECT_EQ(cv::countNonZero(labels(cv::Rect(5, 5, 10, 10)) == 7), 100);
  EXPECT_EQ(cv::countNonZero(labels == 3), 60 * 40 - 100);
}

TEST(ColourThreshold, MatchesOpenCvHsvReferenceOnRandomColours) {
  cv::Mat rgb(64, 64, CV_8UC3);
  cv::RNG rng(4);
  rng.fill(rgb, cv::RNG::UNIFORM, 0, 256);
  ColourThresholdOptions wrapped;  // a red band through 0°
  wrapped.hue_min_deg = 330.0f;
  wrapped.hue_max_deg = 25.0f;
  for (const ColourThresholdOptions& options : {ColourThresholdOptions(), wrapped}) {
    cv::Mat labels;
    ASSERT_TRUE(SegmentByColourThreshold(rgb, options, 0, &labels).ok());
    const cv::Mat reference = ReferenceLabels(rgb, options);
    // Hue and saturation computed in a different order can land on opposite sides of a
    // threshold for a pixel sitting exactly on it; allow those rare pixels only.
    const int differing = cv::countNonZero(labels != reference);
    EXPECT_LE(differing, 4) << "of " << rgb.total() << " pixels";
    EXPECT_GT(cv::countNonZero(labels == options.object_class_id), 100);
  }
}

TEST(ColourThreshold, BadInputsAreClearErrors) {
  cv::Mat labels;
  Status s = SegmentByColourThreshold(cv::Mat(4, 4, CV_8UC1), ColourThresholdOptions(), 12, &labels);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("frame 12"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("CV_8UC3"), std::string::npos) << s.message();
  EXPECT_FALSE(SegmentByColourThreshold(cv::Mat(), ColourThresholdOptions(), 12, &labels).ok());

  ColourThresholdOptions o;
  o.hue_max_deg = 400.0f;
  EXPECT_NE(o.Validate().message().find("hue_max_deg"), std::string::npos);
  o = ColourThresholdOptions();
  o.saturation_min = 0.9f;
  o.saturation_max = 0.5f;
  EXPECT_NE(o.Validate().message().find("saturation_min/saturation_max"), std::string::npos);
  o = ColourThresholdOptions();
  o.value_min = -0.1f;
  EXPECT_NE(o.Validate().message().find("value_min"), std::string::npos);
  o = ColourThresholdOptions();
  o.background_class_id = o.object_class_id;
  EXPECT_NE(o.Validate().message().find("background_class_id"), std::string::npos);
  o = ColourThresholdOptions();
  o.object_class_id = kUnknownClassId;
  EXPECT_NE(o.Validate().message().find("reserved"), std::string::npos);
  s = SegmentByColourThreshold(SyntheticScene(), o, 12, &labels);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.message().rfind("colour_threshold.", 0), 0u) << s.message();
}

TEST(BinaryMask, BlackPixelsAreTheClassOfInterest) {
  cv::Mat grey(3, 4, CV_8UC1, cv::Scalar(255));
  grey.at<std::uint8_t>(0, 0) = 0;
  grey.at<std::uint8_t>(1, 2) = 127;  // still black at the default threshold
  grey.at<std::uint8_t>(2, 3) = 128;  // white
  BinaryMaskOptions options;
  options.object_class_id = 5;
  options.background_class_id = 9;
  cv::Mat labels;
  ASSERT_TRUE(LabelsFromBinaryMask(grey, options, 0, &labels).ok());
  ASSERT_EQ(labels.type(), CV_16UC1);
  EXPECT_EQ(labels.at<std::uint16_t>(0, 0), 5);
  EXPECT_EQ(labels.at<std::uint16_t>(1, 2), 5);
  EXPECT_EQ(labels.at<std::uint16_t>(2, 3), 9);
  EXPECT_EQ(cv::countNonZero(labels == 5), 2);

  cv::Mat colour(2, 2, CV_8UC3, cv::Scalar(255, 255, 255));
  colour.at<cv::Vec3b>(0, 1) = cv::Vec3b(0, 0, 0);
  colour.at<cv::Vec3b>(1, 0) = cv::Vec3b(0, 200, 0);  // one bright channel: not black
  ASSERT_TRUE(LabelsFromBinaryMask(colour, options, 0, &labels).ok());
  EXPECT_EQ(labels.at<std::uint16_t>(0, 1), 5);
  EXPECT_EQ(labels.at<std::uint16_t>(1, 0), 9);
  EXPECT_EQ(labels.at<std::uint16_t>(0, 0), 9);
}

TEST(BinaryMask, BadInputsAreClearErrors) {
  cv::Mat labels;
  Status s = LabelsFromBinaryMask(cv::Mat(2, 2, CV_16UC1), BinaryMaskOptions(), 3, &labels);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("frame 3"), std::string::npos) << s.message();
  BinaryMaskOptions o;
  o.black_max_value = 255;
  EXPECT_NE(o.Validate().message().find("black_max_value"), std::string::npos);
  o = BinaryMaskOptions();
  o.background_class_id = o.object_class_id;
  EXPECT_FALSE(o.Validate().ok());
}

}  // namespace
}  // namespace reefmap
