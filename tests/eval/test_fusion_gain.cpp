#include <cmath>

#include <gtest/gtest.h>

#include "reefmap/eval/semantics/fusion_gain.h"
#include "support/expect_error.h"

namespace reefmap {
namespace {

// An 80x60 camera at the origin looking along +z at a wall z = 2 m; a pixel's ray meets the wall
// at x = 2 (u − cx) / fx.
PinholeCamera Camera() { return {60.0, 60.0, 39.5, 29.5, 80, 60}; }
constexpr double kWallZ = 2.0;

double WallX(int u) { return kWallZ * (u - Camera().cx) / Camera().fx; }

ClassList Classes() {
  return ClassList({{0, "floor", 1, 1, 1}, {1, "wall", 2, 2, 2}, {4, "blue_object", 3, 3, 3}});
}

// Surfels facing the camera on the wall, 2 cm apart, labelled by `label_of(x)`; covers
// x ∈ [x_min, x_max] and the full height.
template <typename LabelOf>
MapCloud Wall(double x_min, double x_max, LabelOf label_of) {
  MapCloud map;
  for (double x = x_min + 0.01; x < x_max; x += 0.02) {
    for (double y = -1.2; y < 1.2; y += 0.02) {
      MapElement e;
      e.p_W = Eigen::Vector3f(static_cast<float>(x), static_cast<float>(y), static_cast<float>(kWallZ));
      e.n_W = -Eigen::Vector3f::UnitZ();
      e.radius_m = 0.015f;
      e.area_m2 = 0.0004f;
      e.label = label_of(x);
      map.elements.push_back(e);
    }
  }
  return map;
}

// Ground truth: floor left of x = 0, wall right of it (pixel columns 0..39 and 40..79).
Frame TruthFrame(std::size_t index) {
  Frame f;
  f.index = index;
  f.has_pose = true;
  f.gt_labels = cv::Mat(60, 80, CV_16UC1);
  for (int u = 0; u < 80; ++u) f.gt_labels.col(u).setTo(WallX(u) < 0.0 ? 0 : 1);
  f.labels = f.gt_labels.clone();
  f.depth_m = cv::Mat(60, 80, CV_32FC1, cv::Scalar(kWallZ));  // the wall is at z-depth 2 m everywhere
  return f;
}

TEST(FusionGain, ScoresTheMapAndTheInputOnTheSamePixels) {
  // Input: every 4th row of the wall half is labelled floor. Per pixel, with N pixels per half:
  // floor IoU = N / (N + N/4) = 0.8, wall IoU = 0.75 → frame mIoU 0.775; the map is right.
  FusionGainEvaluator evaluator(Classes(), Camera(), 3, std::nullopt, FusionGainOptions{});
  for (std::size_t i = 0; i < 3; ++i) {
    Frame f = TruthFrame(i);
    for (int v = 0; v < 60; v += 4) f.labels.row(v).colRange(40, 80).setTo(0);
    evaluator.Add(f);
  }
  const MapCloud map = Wall(-1.5, 1.5, [](double x) -> std::uint16_t { return x < 0.0 ? 0 : 1; });
  const FusionGainResult r = evaluator.Evaluate(map);
  EXPECT_EQ(r.num_frames, 3u);
  EXPECT_EQ(r.num_truth_pixels, 3u * 80 * 60);
  EXPECT_EQ(r.num_pixels, r.num_truth_pixels);
  EXPECT_DOUBLE_EQ(r.coverage, 1.0);
  EXPECT_NEAR(r.frame.mean_iou, 0.5 * (0.8 + 0.75), 1e-9);
  // Each pixel's wall point takes the label of the nearest disc: exact away from x = 0, and the
  // border falls between pixel columns 39 and 40.
  EXPECT_DOUBLE_EQ(r.map.mean_iou, 1.0);
  EXPECT_NEAR(r.gain, 1.0 - 0.5 * (0.8 + 0.75), 1e-9);  // 0.225
  ASSERT_EQ(r.class_names.size(), 3u);
  EXPECT_EQ(r.class_names[2], "blue_object");
  EXPECT_EQ(r.frame.num_classes_in_gt, 2u);  // the class set is the pixels', the same on both sides
  EXPECT_EQ(r.map.num_classes_in_gt, 2u);
}

TEST(FusionGain, PixelsTheMapDoesNotShowCountForNeitherSide) {
  FusionGainEvaluator evaluator(Classes(), Camera(), 1, std::nullopt, FusionGainOptions{});
  Frame f = TruthFrame(0);
  f.labels.colRange(0, 40).setTo(1);  // the whole floor half is wrong in the input
  // The map covers only part of the wall half, correctly: discs from x = 0.095 m, matched up to
  // 5 cm farther, label columns from x = 0.045 m on (u ≥ 41, 39 of 80). Pixels without depth
  // count nowhere.
  f.depth_m.row(0).setTo(0.0f);
  evaluator.Add(f);
  const FusionGainResult r =
      evaluator.Evaluate(Wall(0.1, 1.5, [](double) -> std::uint16_t { return 1; }));
  EXPECT_EQ(r.num_truth_pixels, 80u * 59);
  EXPECT_NEAR(r.coverage, 39.0 / 80.0, 1.5 / 80.0);
  // On the covered pixels the input was right too: no gain from pixels the map never saw.
  EXPECT_DOUBLE_EQ(r.frame.mean_iou, 1.0);
  EXPECT_DOUBLE_EQ(r.map.mean_iou, 1.0);
  EXPECT_DOUBLE_EQ(r.gain, 0.0);
}

TEST(FusionGain, ABinaryMapIsScoredOnItsClassOfInterestAgainstTheRest) {
  // Ground truth floor | wall; a blue object in the middle rows of the wall half.
  const auto truth = [](std::size_t index) {
    Frame f = TruthFrame(index);
    f.gt_labels(cv::Rect(50, 20, 20, 20)).setTo(4);
    f.labels = f.gt_labels.clone();
    f.labels.setTo(1, f.gt_labels == 0);  // floor read as wall: irrelevant to the binary task
    return f;
  };
  // The map says blue exactly on the object (x of columns 50..69, y of rows 20..39), else floor.
  const double x0 = WallX(50) - 1.0 / 60.0, x1 = WallX(69) + 1.0 / 60.0;
  const double y0 = kWallZ * (20 - 29.5) / 60.0 - 1.0 / 60.0, y1 = kWallZ * (39 - 29.5) / 60.0 + 1.0 / 60.0;
  MapCloud map = Wall(-1.5, 1.5, [](double) -> std::uint16_t { return 0; });
  for (MapElement& e : map.elements) {
    if (e.p_W.x() > x0 && e.p_W.x() < x1 && e.p_W.y() > y0 && e.p_W.y() < y1) e.label = 4;
  }
  FusionGainEvaluator binary(Classes(), Camera(), 1, std::uint16_t{4}, FusionGainOptions{});
  binary.Add(truth(0));
  const FusionGainResult b = binary.Evaluate(map);
  ASSERT_EQ(b.class_names, std::vector<std::string>({"rest", "blue_object"}));
  EXPECT_DOUBLE_EQ(b.frame.mean_iou, 1.0);  // folded, the input is perfect
  EXPECT_GT(b.map.mean_iou, 0.9);
  // Unfolded, the same input and map read as poor: the folding is what makes them comparable.
  FusionGainEvaluator multi(Classes(), Camera(), 1, std::nullopt, FusionGainOptions{});
  multi.Add(truth(0));
  const FusionGainResult m = multi.Evaluate(map);
  EXPECT_LT(m.frame.mean_iou, 0.8);
  EXPECT_LT(m.map.mean_iou, 0.8);
}

TEST(FusionGain, KeepsFramesSpreadOverTheSequence) {
  FusionGainOptions o;
  o.max_frames = 3;
  FusionGainEvaluator evaluator(Classes(), Camera(), 10, std::nullopt, o);  // every 4th: 0, 4, 8
  for (std::size_t i = 0; i < 10; ++i) {
    Frame f = TruthFrame(i);
    if (i % 4 != 0) f.gt_labels.release();  // frames that are not kept are not even checked
    evaluator.Add(f);
  }
  EXPECT_EQ(evaluator.num_kept(), 3u);
}

TEST(FusionGain, BadInputNamesTheFrameOrField) {
  using testing::ExpectInputError;
  FusionGainOptions o;
  o.max_frames = 0;
  ExpectInputError([&] { FusionGainEvaluator(Classes(), Camera(), 5, std::nullopt, o); },
                   {"fusion gain", "max_frames"});
  ExpectInputError([&] { FusionGainEvaluator(Classes(), Camera(), 5, std::uint16_t{9}, FusionGainOptions{}); },
                   {"binary class id 9"});
  FusionGainEvaluator evaluator(Classes(), Camera(), 5, std::nullopt, FusionGainOptions{});
  Frame f = TruthFrame(0);
  f.gt_labels.release();
  ExpectInputError([&] { evaluator.Add(f); }, {"frame 0", "ground-truth"});
  FusionGainEvaluator second(Classes(), Camera(), 5, std::nullopt, FusionGainOptions{});
  f = TruthFrame(0);
  f.labels = cv::Mat(30, 40, CV_16UC1, cv::Scalar(0));
  ExpectInputError([&] { second.Add(f); }, {"frame 0", "input labels"});
  FusionGainEvaluator third(Classes(), Camera(), 5, std::nullopt, FusionGainOptions{});
  f = TruthFrame(0);
  f.has_pose = false;
  ExpectInputError([&] { third.Add(f); }, {"frame 0", "pose"});
  FusionGainEvaluator fourth(Classes(), Camera(), 5, std::nullopt, FusionGainOptions{});
  f = TruthFrame(0);
  f.depth_m.release();
  ExpectInputError([&] { fourth.Add(f); }, {"frame 0", "depth"});
  o = FusionGainOptions{};
  o.match_distance_m = 0.0;
  ExpectInputError([&] { FusionGainEvaluator(Classes(), Camera(), 5, std::nullopt, o); },
                   {"fusion gain", "match_distance_m"});
}

}  // namespace
}  // namespace reefmap
