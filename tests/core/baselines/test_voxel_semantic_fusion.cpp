// VoxelSemanticFusion against the SemanticLayer it drives: one histogram update per voxel.

#include <gtest/gtest.h>

#include "reefmap/core/baselines/voxel_semantic_fusion.h"
#include "support/expect_error.h"
#include "support/fixtures.h"

namespace reefmap::testing {
namespace {

Frame LabelFrame(const std::vector<std::uint16_t>& ids) {
  Frame f;
  f.index = 2;
  f.depth_m = cv::Mat(1, int(ids.size()), CV_32FC1, cv::Scalar(1.0f));
  f.labels = cv::Mat(1, int(ids.size()), CV_16UC1);
  for (std::size_t i = 0; i < ids.size(); ++i) f.labels.at<std::uint16_t>(0, int(i)) = ids[i];
  return f;
}

TEST(VoxelSemanticFusion, GroupsPixelsPerVoxelIntoOneHistogramUpdate) {
  SemanticOptions options;
  options.model = FusionModel::kMulticlassLogOdds;
  options.histogram_policy = HistogramPolicy::kLabelFraction;
  VoxelSemanticFusion fusion(options, TwoClasses());
  const Frame frame = LabelFrame({1, 0, 1, kUnknownClassId, 0});
  std::int32_t slot_a = -1, slot_b = -1;
  // Voxel 9 sees pixels 0, 1, 2 (labels 1, 0, 1) and the unknown pixel 3; voxel 4 sees pixel 4.
  std::vector<VoxelObservation> obs = {
      {9, &slot_a, 2}, {4, &slot_b, 4}, {9, &slot_a, 0}, {9, &slot_a, 3}, {9, &slot_a, 1}};
  EXPECT_EQ(fusion.Fuse(frame, &obs), 2u);
  // Slots are created in key order: voxel 4 first.
  EXPECT_EQ(slot_b, 0);
  EXPECT_EQ(slot_a, 1);

  SemanticLayer reference(options);
  reference.Resize(2);
  const float row_a[2] = {1.0f, 2.0f}, row_b[2] = {1.0f, 0.0f};
  reference.UpdateSlot(1, row_a, MeasurementKind::kLabelHistogram);
  reference.UpdateSlot(0, row_b, MeasurementKind::kLabelHistogram);
  for (std::size_t s = 0; s < 2; ++s) {
    EXPECT_EQ(fusion.layer().NumUpdates(s), 1u);
    for (int c = 0; c < 2; ++c) {
      EXPECT_FLOAT_EQ(fusion.layer().SlotState(s)[c], reference.SlotState(s)[c]) << "slot " << s;
    }
  }
}

TEST(VoxelSemanticFusion, ProbabilityPixelsOfOneVoxelEnterAsTheirMean) {
  SemanticOptions options;
  options.model = FusionModel::kBayesian;
  options.bayesian_likelihood = BayesianLikelihood::kMeasurement;
  VoxelSemanticFusion fusion(options, TwoClasses());
  Frame frame = LabelFrame({0, 0, 0});
  frame.labels = cv::Mat();
  frame.probabilities = cv::Mat(1, 3, CV_32FC2);
  frame.probabilities.at<cv::Vec2f>(0, 0) = {0.9f, 0.1f};
  frame.probabilities.at<cv::Vec2f>(0, 1) = {0.5f, 0.5f};
  frame.probabilities.at<cv::Vec2f>(0, 2) = {0.2f, 0.8f};
  ASSERT_TRUE(fusion.CheckFrame(frame).ok());
  std::int32_t slot = -1;
  std::vector<VoxelObservation> obs = {{1, &slot, 0}, {1, &slot, 1}, {1, &slot, 2}};
  EXPECT_EQ(fusion.Fuse(frame, &obs), 1u);
  SemanticLayer reference(options);
  reference.Resize(1);
  const float mean[2] = {1.6f / 3.0f, 1.4f / 3.0f};
  reference.UpdateSlot(0, mean, MeasurementKind::kProbabilities);
  for (int c = 0; c < 2; ++c) {
    EXPECT_NEAR(fusion.layer().SlotState(0)[c], reference.SlotState(0)[c], 1e-6);
  }
  EXPECT_EQ(fusion.layer().NumUpdates(0), 1u);
}

TEST(VoxelSemanticFusion, RejectsUnlistedLabelsAndWrongProbabilityChannels) {
  VoxelSemanticFusion fusion(SemanticOptions{}, TwoClasses());
  const Status s = fusion.CheckFrame(LabelFrame({0, 7}));
  ASSERT_FALSE(s.ok());
  ExpectContains(s.message(), "frame 2");
  ExpectContains(s.message(), "label id 7");
  Frame f = LabelFrame({0, 1});
  f.probabilities = cv::Mat(1, 2, CV_32FC3, cv::Scalar(0.2f, 0.3f, 0.5f));
  const Status p = fusion.CheckFrame(f);
  ASSERT_FALSE(p.ok());
  ExpectContains(p.message(), "CV_32FC2");
}

TEST(VoxelSemanticFusion, EmptyClassListDisablesSemantics) {
  VoxelSemanticFusion fusion(SemanticOptions{}, ClassList());
  EXPECT_FALSE(fusion.enabled());
  EXPECT_FALSE(fusion.FrameHasSemantics(LabelFrame({0, 1})));
  EXPECT_TRUE(CheckSemanticClassCount(SemanticOptions{}, ClassList()).ok());
}

}  // namespace
}  // namespace reefmap::testing
