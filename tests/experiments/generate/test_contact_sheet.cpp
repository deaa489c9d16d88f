// The preview contact sheet: layout, depth colour range, class colours and disagreement marks.

#include <gtest/gtest.h>

#include "reefmap/experiments/generate/contact_sheet.h"
#include "support/expect_error.h"

namespace reefmap {
namespace {

ClassList Classes() { return ClassList({{0, "sand", 200, 180, 120}, {7, "coral", 230, 60, 20}}); }

// 8×6 frame: depth ramps 1..2 m along u with one missing pixel; labels sand left, coral right.
Frame MakeFrame(bool with_gt) {
  Frame f;
  f.rgb = cv::Mat(6, 8, CV_8UC3, cv::Scalar(10, 20, 30));
  f.depth_m = cv::Mat(6, 8, CV_32FC1);
  f.labels = cv::Mat(6, 8, CV_16UC1);
  for (int v = 0; v < 6; ++v) {
    for (int u = 0; u < 8; ++u) {
      f.depth_m.at<float>(v, u) = 1.0f + u / 7.0f;
      f.labels.at<std::uint16_t>(v, u) = u < 4 ? 0 : 7;
    }
  }
  f.depth_m.at<float>(0, 0) = 0.0f;
  f.labels.at<std::uint16_t>(5, 0) = kUnknownClassId;
  if (with_gt) {
    f.gt_labels = f.labels.clone();
    f.labels.at<std::uint16_t>(2, 1) = 7;  // one wrong pixel
  }
  return f;
}

TEST(ContactSheet, FourPanelsWithGroundTruth) {
  ContactSheetOptions o;
  const cv::Mat sheet = MakeContactSheet(MakeFrame(true), Classes(), o);
  ASSERT_EQ(sheet.type(), CV_8UC3);
  EXPECT_EQ(sheet.cols, 4 * 8);
  EXPECT_GE(sheet.rows, o.caption_px + 6 + o.legend_row_px);
  auto at = [&](int panel, int v, int u) { return sheet.at<cv::Vec3b>(o.caption_px + v, panel * 8 + u); };
  EXPECT_EQ(at(0, 3, 3), cv::Vec3b(10, 20, 30));                  // rgb as is
  EXPECT_EQ(at(1, 0, 0), cv::Vec3b(0, 0, 0));                     // missing depth is black
  EXPECT_NE(at(1, 1, 0), at(1, 1, 7));                            // near and far differ
  EXPECT_EQ(at(1, 1, 3), at(1, 4, 3));                            // same depth, same colour
  EXPECT_EQ(at(2, 1, 1), cv::Vec3b(200, 180, 120));               // gt labels in class colours
  EXPECT_EQ(at(2, 1, 6), cv::Vec3b(230, 60, 20));
  EXPECT_EQ(at(2, 5, 0), cv::Vec3b(0, 0, 0));                     // unknown is black
  EXPECT_EQ(at(3, 2, 1), cv::Vec3b(255, 255, 255));               // differs from gt: white
  EXPECT_EQ(at(3, 2, 2), cv::Vec3b(200, 180, 120));
}

TEST(ContactSheet, FixedDepthRangeSaturates) {
  ContactSheetOptions o;
  o.min_depth_m = 1.5;
  o.max_depth_m = 1.6;
  const cv::Mat sheet = MakeContactSheet(MakeFrame(false), Classes(), o);
  EXPECT_EQ(sheet.cols, 3 * 8);  // no gt labels: rgb | depth | labels
  const auto near = sheet.at<cv::Vec3b>(o.caption_px + 1, 8 + 0);
  const auto nearer = sheet.at<cv::Vec3b>(o.caption_px + 1, 8 + 1);
  const auto far = sheet.at<cv::Vec3b>(o.caption_px + 1, 8 + 7);
  EXPECT_EQ(near, nearer);  // both below the range
  EXPECT_NE(near, far);
}

TEST(ContactSheet, LabelColoursAndBadInput) {
  cv::Mat labels(1, 3, CV_16UC1);
  labels.at<std::uint16_t>(0, 0) = 7;
  labels.at<std::uint16_t>(0, 1) = 99;  // not in the list
  labels.at<std::uint16_t>(0, 2) = kUnknownClassId;
  const cv::Mat c = ColourLabels(labels, Classes());
  EXPECT_EQ(c.at<cv::Vec3b>(0, 0), cv::Vec3b(230, 60, 20));
  EXPECT_EQ(c.at<cv::Vec3b>(0, 1), cv::Vec3b(128, 128, 128));
  EXPECT_EQ(c.at<cv::Vec3b>(0, 2), cv::Vec3b(0, 0, 0));

  ContactSheetOptions o;
  o.min_depth_m = 3.0;
  o.max_depth_m = 2.0;
  testing::ExpectInputError([&] { MakeContactSheet(MakeFrame(true), Classes(), o); }, {"max_depth_m"});
  Frame empty;
  testing::ExpectInputError([&] { MakeContactSheet(empty, Classes()); }, {"no rgb or depth"});
}

}  // namespace
}  // namespace reefmap
