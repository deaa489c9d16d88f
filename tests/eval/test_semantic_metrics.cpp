#include <cmath>

#include <gtest/gtest.h>

#include "eval_test_util.h"
#include "reefmap/eval/semantics/frame_segmentation.h"
#include "reefmap/eval/semantics/map_semantics.h"
#include "support/expect_error.h"

namespace reefmap {
namespace {

using testing::AddSquare;
using testing::ElementAt;

// Ids deliberately not 0..n−1, so id → index mapping is exercised.
ClassList ThreeClasses() {
  return ClassList({{10, "coral"}, {20, "sand"}, {30, "rock"}});
}

// Three 1 m squares 10 m apart: coral at x = 0, sand at x = 10, rock at x = 20.
GroundTruthSurface ThreeSquares() {
  TriangleMesh mesh;
  AddSquare(&mesh, 0.0f, 0.0f, 0.0f, 1.0f, 10);
  AddSquare(&mesh, 10.0f, 0.0f, 0.0f, 1.0f, 20);
  AddSquare(&mesh, 20.0f, 0.0f, 0.0f, 1.0f, 30);
  return GroundTruthSurface(mesh, {});
}

// On coral: 4 × coral (area 1), 1 × sand (area 2). On sand: 3 × sand (area 1), 2 × coral
// (area 0.5). On rock: 1 × rock (area 1), 1 × unknown label (area 3). One element 1 m above
// the coral square (unmatched at τ = 5 cm) and one matched to coral but 1 cm off the surface.
MapCloud CraftedMap() {
  MapCloud map;
  for (int i = 0; i < 4; ++i) map.elements.push_back(ElementAt(0.1f + 0.1f * i, 0.5f, 0.0f, 10, 1.0f));
  map.elements.push_back(ElementAt(0.9f, 0.5f, 0.01f, 20, 2.0f));
  for (int i = 0; i < 3; ++i) map.elements.push_back(ElementAt(10.1f + 0.1f * i, 0.5f, 0.0f, 20, 1.0f));
  for (int i = 0; i < 2; ++i) map.elements.push_back(ElementAt(10.6f + 0.1f * i, 0.5f, 0.0f, 10, 0.5f));
  map.elements.push_back(ElementAt(20.5f, 0.5f, 0.0f, 30, 1.0f));
  map.elements.push_back(ElementAt(20.6f, 0.5f, 0.0f, kUnknownClassId, 3.0f));
  map.elements.push_back(ElementAt(0.5f, 0.5f, 1.0f, 10, 7.0f));
  return map;
}

TEST(MapSemantics, CraftedLabellingGivesTheExpectedConfusionAndScores) {
  const MapSemanticsResult r =
      EvaluateMapSemantics(CraftedMap(), ThreeSquares(), ThreeClasses(), MapSemanticsOptions{});
  EXPECT_EQ(r.num_elements, 13u);
  EXPECT_EQ(r.num_unmatched, 1u);
  EXPECT_FLOAT_EQ(r.unmatched_area_m2, 7.0);
  EXPECT_EQ(r.num_matched, 12u);

  const ConfusionMatrix& m = r.per_element.confusion;
  const double expected[3][4] = {{4, 1, 0, 0}, {2, 3, 0, 0}, {0, 0, 1, 1}};
  for (int t = 0; t < 3; ++t) {
    for (int p = 0; p < 4; ++p) EXPECT_EQ(m.At(t, p), expected[t][p]) << t << "," << p;
  }
  const auto& pc = r.per_element.per_class;
  EXPECT_DOUBLE_EQ(pc[0].precision, 4.0 / 6.0);
  EXPECT_DOUBLE_EQ(pc[0].recall, 4.0 / 5.0);
  EXPECT_DOUBLE_EQ(pc[0].iou, 4.0 / 7.0);   // 4 / (5 + 6 − 4)
  EXPECT_DOUBLE_EQ(pc[1].iou, 3.0 / 6.0);   // 3 / (5 + 4 − 3)
  EXPECT_DOUBLE_EQ(pc[2].precision, 1.0);
  EXPECT_DOUBLE_EQ(pc[2].recall, 0.5);      // the unknown label counts as a miss
  EXPECT_DOUBLE_EQ(pc[2].iou, 0.5);         // 1 / (2 + 1 − 1)
  EXPECT_DOUBLE_EQ(r.per_element.mean_iou, (4.0 / 7.0 + 0.5 + 0.5) / 3.0);
  EXPECT_DOUBLE_EQ(r.per_element.accuracy, 8.0 / 12.0);
  // The counts behind the ratios: rock's precision of exactly 1 is 1 TP and 0 FP.
  EXPECT_DOUBLE_EQ(pc[0].false_positive, 2.0);  // the two coral labels on sand
  EXPECT_DOUBLE_EQ(pc[0].false_negative, 1.0);  // the sand label on coral
  EXPECT_DOUBLE_EQ(pc[1].false_positive, 1.0);
  EXPECT_DOUBLE_EQ(pc[1].false_negative, 2.0);
  EXPECT_DOUBLE_EQ(pc[2].false_positive, 0.0);
  EXPECT_DOUBLE_EQ(pc[2].false_negative, 1.0);
  // The element 1 m above the coral, labelled coral, is in no precision: counted by its label.
  ASSERT_EQ(r.unmatched_area_m2_by_label.size(), 3u);
  EXPECT_DOUBLE_EQ(r.unmatched_area_m2_by_label[0], 7.0);
  EXPECT_DOUBLE_EQ(r.unmatched_area_m2_by_label[1], 0.0);
  EXPECT_DOUBLE_EQ(r.unmatched_area_m2_by_label[2], 0.0);

  // Area-weighted: coral row {4, 2, 0, 0}, sand row {1, 3, 0, 0}, rock row {0, 0, 1, 3}.
  const auto& aw = r.area_weighted;
  EXPECT_DOUBLE_EQ(aw.confusion.At(0, 1), 2.0);
  EXPECT_DOUBLE_EQ(aw.confusion.At(1, 0), 1.0);
  EXPECT_DOUBLE_EQ(aw.confusion.At(2, 3), 3.0);
  EXPECT_DOUBLE_EQ(aw.accuracy, 8.0 / 14.0);
  EXPECT_DOUBLE_EQ(aw.per_class[0].iou, 4.0 / 7.0);  // 4 / (6 + 5 − 4)
  EXPECT_DOUBLE_EQ(aw.per_class[2].iou, 0.25);       // 1 / (4 + 1 − 1)
  EXPECT_DOUBLE_EQ(aw.per_class[0].false_positive, 1.0);  // m² of coral labels on sand (2 × 0.5)
  EXPECT_DOUBLE_EQ(aw.per_class[0].false_negative, 2.0);  // m² of coral labelled sand
  EXPECT_DOUBLE_EQ(aw.per_class[2].false_negative, 3.0);  // m² of rock with an unknown label
}

TEST(MapSemantics, MatchDistanceDecidesUnmatched) {
  MapSemanticsOptions options;
  options.match_distance_m = 0.005;  // the 1 cm-off sand element now has no match
  const MapSemanticsResult r =
      EvaluateMapSemantics(CraftedMap(), ThreeSquares(), ThreeClasses(), options);
  EXPECT_EQ(r.num_unmatched, 2u);
  EXPECT_EQ(r.per_element.confusion.At(0, 1), 0.0);
}

TEST(MapSemantics, AnElementsRadiusExtendsItsMatchDistance) {
  // A 10 cm voxel cell whose centre is 7 cm above the sand it stands for: unmatched at 5 cm,
  // matched once its 5 cm half-size is added.
  MapCloud map;
  map.elements.push_back(testing::ElementAt(0.5f, 0.5f, 0.07f, 10));
  map.elements[0].radius_m = 0.05f;
  MapSemanticsOptions plain;
  plain.add_element_radius = false;
  const MapSemanticsResult without =
      EvaluateMapSemantics(map, ThreeSquares(), ThreeClasses(), plain);
  EXPECT_EQ(without.num_unmatched, 1u);
  const MapSemanticsResult with =
      EvaluateMapSemantics(map, ThreeSquares(), ThreeClasses(), MapSemanticsOptions{});
  EXPECT_EQ(with.num_unmatched, 0u);
  EXPECT_EQ(with.num_matched, 1u);
  // A surfel (oriented) that far off the surface is an outlier: it stays unmatched.
  map.elements[0].n_W = Eigen::Vector3f::UnitZ();
  EXPECT_EQ(EvaluateMapSemantics(map, ThreeSquares(), ThreeClasses(), MapSemanticsOptions{}).num_unmatched,
            1u);
}

TEST(MapSemantics, ClassesAbsentFromTheGroundTruthStayOutOfTheMeanIou) {
  TriangleMesh mesh;
  AddSquare(&mesh, 0.0f, 0.0f, 0.0f, 1.0f, 10);
  MapCloud map;
  map.elements.push_back(ElementAt(0.5f, 0.5f, 0.0f, 10));
  map.elements.push_back(ElementAt(0.6f, 0.5f, 0.0f, 20));
  const MapSemanticsResult r = EvaluateMapSemantics(map, GroundTruthSurface(mesh, {}),
                                                    ThreeClasses(), MapSemanticsOptions{});
  EXPECT_EQ(r.per_element.num_classes_in_gt, 1u);
  EXPECT_DOUBLE_EQ(r.per_element.mean_iou, 0.5);
  EXPECT_TRUE(std::isnan(r.per_element.per_class[1].recall));
  EXPECT_DOUBLE_EQ(r.per_element.per_class[1].precision, 0.0);
}

TEST(MapSemantics, GroundTruthClassesNotInTheListAreCountedApart) {
  TriangleMesh mesh;
  AddSquare(&mesh, 0.0f, 0.0f, 0.0f, 1.0f, 99);
  MapCloud map;
  map.elements.push_back(ElementAt(0.5f, 0.5f, 0.0f, 10));
  const MapSemanticsResult r = EvaluateMapSemantics(map, GroundTruthSurface(mesh, {}),
                                                    ThreeClasses(), MapSemanticsOptions{});
  EXPECT_EQ(r.num_unlisted_truth, 1u);
  EXPECT_EQ(r.per_element.total, 0.0);
}

cv::Mat Labels(int rows, int cols, std::initializer_list<int> values) {
  cv::Mat m(rows, cols, CV_16UC1);
  auto it = values.begin();
  for (int v = 0; v < rows; ++v) {
    for (int u = 0; u < cols; ++u) m.at<std::uint16_t>(v, u) = static_cast<std::uint16_t>(*it++);
  }
  return m;
}

TEST(FrameSegmentation, PixelScoresAccumulateOverFrames) {
  FrameSegmentationEvaluator evaluator(ThreeClasses());
  const int kU = kUnknownClassId;
  // Frame 1: 6 pixels, one gt-unknown (ignored); 4 correct of 5.
  evaluator.Add(Labels(2, 3, {10, 10, 20, 30, 30, 10}), Labels(2, 3, {10, 20, 20, 30, 30, kU}),
                "frame a");
  // Frame 2: 3 pixels, a prediction of an unlisted id counts as no prediction.
  evaluator.Add(Labels(1, 3, {20, 77, 10}), Labels(1, 3, {20, 30, 10}), "frame b");
  const FrameSegmentationResult r = evaluator.Result();
  EXPECT_EQ(r.num_frames, 2u);
  EXPECT_EQ(r.num_pixels, 8u);
  EXPECT_EQ(r.num_ignored_pixels, 1u);
  const ConfusionMatrix& m = r.scores.confusion;
  EXPECT_EQ(m.At(0, 0), 2.0);
  EXPECT_EQ(m.At(1, 0), 1.0);
  EXPECT_EQ(m.At(1, 1), 2.0);
  EXPECT_EQ(m.At(2, 2), 2.0);
  EXPECT_EQ(m.At(2, m.no_prediction()), 1.0);
  EXPECT_DOUBLE_EQ(r.scores.accuracy, 6.0 / 8.0);
  // IoU: coral 2/(2+3−2), sand 2/(3+2−2), rock 2/(3+2−2).
  EXPECT_DOUBLE_EQ(r.scores.mean_iou, (2.0 / 3.0 + 2.0 / 3.0 + 2.0 / 3.0) / 3.0);
}

TEST(FrameSegmentation, ProbabilitiesAreScoredByTheirArgmax) {
  FrameSegmentationEvaluator evaluator(ThreeClasses());
  Frame frame;
  frame.index = 3;
  frame.probabilities = cv::Mat(1, 2, CV_32FC3);
  frame.probabilities.at<cv::Vec3f>(0, 0) = {0.1f, 0.7f, 0.2f};
  frame.probabilities.at<cv::Vec3f>(0, 1) = {0.1f, 0.2f, 0.7f};
  frame.gt_labels = Labels(1, 2, {20, 10});
  evaluator.Add(frame);
  const FrameSegmentationResult r = evaluator.Result();
  EXPECT_EQ(r.scores.confusion.At(1, 1), 1.0);
  EXPECT_EQ(r.scores.confusion.At(0, 2), 1.0);
}

TEST(FrameSegmentation, MismatchedSizesNameTheFrame) {
  FrameSegmentationEvaluator evaluator(ThreeClasses());
  testing::ExpectInputError(
      [&] { evaluator.Add(Labels(1, 2, {10, 10}), Labels(2, 1, {10, 10}), "frame 17"); },
      {"frame 17", "1x2", "2x1"});
  Frame frame;
  frame.index = 4;
  frame.labels = Labels(1, 1, {10});
  testing::ExpectInputError([&] { evaluator.Add(frame); }, {"frame 4", "ground-truth"});
}

}  // namespace
}  // namespace reefmap
