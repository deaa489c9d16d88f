// The thesis' single-frame figures: superpixel boundaries (Fig. 4.1), the binary mask (Fig. 4.2)
// and the segmented image (Fig. 4.4) of `reefmap preview --panel`.

#include <gtest/gtest.h>

#include "reefmap/experiments/generate/frame_figures.h"
#include "support/expect_error.h"

namespace reefmap {
namespace {

ClassList Classes() {
  return ClassList({{0, "floor", 150, 150, 150}, {13, "blue_object", 30, 60, 220}});
}

// 64×48 grey frame at 2 m with a saturated blue square (u, v ∈ [16, 32)).
Frame BlueSquareFrame() {
  Frame f;
  f.index = 3;
  f.rgb = cv::Mat(48, 64, CV_8UC3, cv::Scalar(128, 128, 128));
  f.rgb(cv::Rect(16, 16, 16, 16)).setTo(cv::Scalar(20, 40, 230));  // RGB order: blue
  f.depth_m = cv::Mat(48, 64, CV_32FC1, cv::Scalar(2.0f));
  return f;
}

PinholeCamera Camera() {
  PinholeCamera c;
  c.fx = c.fy = 50.0;
  c.cx = 31.5;
  c.cy = 23.5;
  c.width = 64;
  c.height = 48;
  return c;
}

FramePanelOptions ColourThreshold() {
  FramePanelOptions o;
  YAML::Node block = YAML::Load("{source: colour_threshold, object_class: blue_object, background_class: floor}");
  YAML::Node resolved;
  o.segmentation = ReadSegmentationSource(block, OptionsSource{"test", ""}, Classes(), &resolved);
  o.mask_class = "blue_object";
  return o;
}

TEST(FrameFigures, BoundariesMarkEveryChangeOfSuperpixelOncePerEdge) {
  // Two superpixels split after column 1 and one below: rows 0-1 are 0 0 | 1 1, row 2 is 2.
  const std::vector<std::int32_t> a = {0, 0, 1, 1, 0, 0, 1, 1, 2, 2, 2, 2};
  const cv::Mat b = SuperpixelBoundaries(a, 4, 3, 1);
  const std::uint8_t expected[3][4] = {{0, 255, 0, 0}, {255, 255, 255, 255}, {0, 0, 0, 0}};
  for (int v = 0; v < 3; ++v)
    for (int u = 0; u < 4; ++u) EXPECT_EQ(b.at<std::uint8_t>(v, u), expected[v][u]) << u << "," << v;
  // At scale 2 the edge stays one output pixel wide, on the last output pixel of the left cell.
  const cv::Mat b2 = SuperpixelBoundaries(a, 4, 3, 2);
  ASSERT_EQ(b2.cols, 8);
  ASSERT_EQ(b2.rows, 6);
  EXPECT_EQ(b2.at<std::uint8_t>(0, 3), 255);
  EXPECT_EQ(b2.at<std::uint8_t>(0, 2), 0);
  EXPECT_EQ(b2.at<std::uint8_t>(0, 4), 0);
  EXPECT_EQ(b2.at<std::uint8_t>(3, 0), 255);  // last output row of frame row 1
  EXPECT_EQ(b2.at<std::uint8_t>(2, 0), 0);
}

TEST(FrameFigures, SuperpixelsFollowTheSquaresEdges) {
  FramePanelOptions o;
  o.slic.grid_size_px = 8;
  o.slic.min_valid_depth_pixels = 4;
  const cv::Mat out = MakeFramePanel(BlueSquareFrame(), Camera(), Classes(), FramePanel::kSuperpixels, o);
  ASSERT_EQ(out.size(), cv::Size(64, 48));
  const auto is_boundary = [&](int u, int v) { return out.at<cv::Vec3b>(v, u) == o.boundary_rgb; };
  // The square's left edge (between columns 15 and 16) is a superpixel boundary along its rows.
  int on_edge = 0;
  for (int v = 17; v < 31; ++v) on_edge += is_boundary(15, v) || is_boundary(16, v);
  EXPECT_GE(on_edge, 12);
  // Inside the square the image is untouched where no boundary runs.
  int untouched = 0;
  for (int v = 16; v < 32; ++v)
    for (int u = 16; u < 32; ++u) untouched += out.at<cv::Vec3b>(v, u) == cv::Vec3b(20, 40, 230);
  EXPECT_GT(untouched, 100);
}

TEST(FrameFigures, MaskIsBlackExactlyOnTheClassAndSegmentedUsesClassColours) {
  FramePanelOptions o = ColourThreshold();
  o.scale = 2;
  const cv::Mat mask = MakeFramePanel(BlueSquareFrame(), Camera(), Classes(), FramePanel::kMask, o);
  ASSERT_EQ(mask.size(), cv::Size(128, 96));
  for (int v = 0; v < 96; ++v) {
    for (int u = 0; u < 128; ++u) {
      const bool inside = u >= 32 && u < 64 && v >= 32 && v < 64;
      ASSERT_EQ(mask.at<cv::Vec3b>(v, u), inside ? cv::Vec3b(0, 0, 0) : cv::Vec3b(255, 255, 255))
          << u << "," << v;
    }
  }
  const cv::Mat seg = MakeFramePanel(BlueSquareFrame(), Camera(), Classes(), FramePanel::kSegmented, o);
  EXPECT_EQ(seg.at<cv::Vec3b>(40, 40), cv::Vec3b(30, 60, 220));
  EXPECT_EQ(seg.at<cv::Vec3b>(2, 2), cv::Vec3b(150, 150, 150));
}

TEST(FrameFigures, BadRequestsNameTheProblem) {
  FramePanelOptions o = ColourThreshold();
  o.mask_class = "keyboard";
  testing::ExpectInputError(
      [&] { MakeFramePanel(BlueSquareFrame(), Camera(), Classes(), FramePanel::kMask, o); },
      {"keyboard", "not a class"});
  o = ColourThreshold();
  o.scale = 9;
  testing::ExpectInputError(
      [&] { MakeFramePanel(BlueSquareFrame(), Camera(), Classes(), FramePanel::kRgb, o); }, {"scale"});
  Frame no_depth = BlueSquareFrame();
  no_depth.depth_m.release();
  testing::ExpectInputError(
      [&] { MakeFramePanel(no_depth, Camera(), Classes(), FramePanel::kSuperpixels, FramePanelOptions{}); },
      {"frame 3", "depth"});
  testing::ExpectInputError([] { ParseFramePanel("edges"); }, {"edges", "superpixels"});
}

}  // namespace
}  // namespace reefmap
