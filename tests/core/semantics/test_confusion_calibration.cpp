// Calibrated inverse sensor model: recovering a known confusion matrix, the derived log-odds,
// and counting confusions from label images.

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "reefmap/core/semantics/confusion_calibration.h"
#include "reefmap/core/semantics/log_odds.h"
#include "reefmap/core/semantics/semantic_layer.h"
#include "semantics_test_util.h"

namespace reefmap {
namespace {

// p(measured j | true i), rows = true class.
const double kTrueConfusion[3][3] = {{0.8, 0.15, 0.05}, {0.1, 0.6, 0.3}, {0.0, 0.25, 0.75}};
const double kTruePrior[3] = {0.5, 0.3, 0.2};

TEST(Calibration, SmoothedProbabilitiesFollowTheLaplaceFormula) {
  ConfusionCounts counts(3);
  counts.Add(0, 0, 8);
  counts.Add(0, 2, 2);
  counts.Add(2, 1, 1);
  CalibrationOptions options;
  options.laplace_pseudo_count = 0.5;
  const std::vector<double> p = MeasurementProbabilities(counts, options);
  EXPECT_DOUBLE_EQ(p[0 * 3 + 0], 8.5 / 11.5);
  EXPECT_DOUBLE_EQ(p[0 * 3 + 1], 0.5 / 11.5);
  EXPECT_DOUBLE_EQ(p[0 * 3 + 2], 2.5 / 11.5);
  for (int j = 0; j < 3; ++j) EXPECT_DOUBLE_EQ(p[1 * 3 + j], 1.0 / 3.0);  // never seen: uniform
  EXPECT_DOUBLE_EQ(p[2 * 3 + 1], 1.5 / 2.5);
}

// Counts drawn from a known sensor: the calibrated likelihood, prior and per-class hit/miss
// log-odds must match the values computed from the known matrix by Bayes' rule.
TEST(Calibration, RecoversAKnownConfusionMatrixFromSyntheticCounts) {
  std::mt19937_64 rng(31);
  std::discrete_distribution<int> truth({kTruePrior[0], kTruePrior[1], kTruePrior[2]});
  std::discrete_distribution<int> measured[3] = {
      {kTrueConfusion[0][0], kTrueConfusion[0][1], kTrueConfusion[0][2]},
      {kTrueConfusion[1][0], kTrueConfusion[1][1], kTrueConfusion[1][2]},
      {kTrueConfusion[2][0], kTrueConfusion[2][1], kTrueConfusion[2][2]}};
  ConfusionCounts counts(3);
  const int n = 400000;
  for (int i = 0; i < n; ++i) {
    const int t = truth(rng);
    counts.Add(t, measured[t](rng));
  }
  SensorModel model;
  ASSERT_TRUE(CalibrateSensorModel(counts, CalibrationOptions(), &model).ok());
  ASSERT_TRUE(model.Validate().ok()) << model.Validate().message();
  // Binomial standard error is below 0.0015 for every cell at these counts; 0.005 is > 3 σ.
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(std::exp(model.log_prior[i]), kTruePrior[i], 0.005) << "prior " << i;
    for (int j = 0; j < 3; ++j) {
      EXPECT_NEAR(std::exp(model.log_likelihood[j * 3 + i]), kTrueConfusion[i][j], 0.005)
          << "p(measured " << j << " | true " << i << ")";
    }
  }
  for (int c = 0; c < 3; ++c) {
    double p_measured_c = 0.0, p_measured_c_and_c = kTrueConfusion[c][c] * kTruePrior[c];
    for (int i = 0; i < 3; ++i) p_measured_c += kTrueConfusion[i][c] * kTruePrior[i];
    const double hit = p_measured_c_and_c / p_measured_c;
    const double miss = (kTruePrior[c] - p_measured_c_and_c) / (1.0 - p_measured_c);
    EXPECT_NEAR(ProbabilityFromLogOdds(model.hit_log_odds[c]), hit, 0.005) << "hit " << c;
    EXPECT_NEAR(ProbabilityFromLogOdds(model.miss_log_odds[c]), miss, 0.005) << "miss " << c;
    EXPECT_NEAR(ProbabilityFromLogOdds(model.prior_log_odds[c]), kTruePrior[c], 0.005);
  }
  // Measured class 0 never comes from true class 2: smoothing keeps it possible but tiny.
  EXPECT_GT(model.log_likelihood[0 * 3 + 2], -20.0f);
  EXPECT_LT(std::exp(model.log_likelihood[0 * 3 + 2]), 1e-4);
}

TEST(Calibration, RejectsInvalidInput) {
  SensorModel model;
  CalibrationOptions bad;
  bad.laplace_pseudo_count = 0.0;
  Status s = CalibrateSensorModel(ConfusionCounts(3), bad, &model);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("laplace_pseudo_count"), std::string::npos) << s.message();
  s = CalibrateSensorModel(ConfusionCounts(1), CalibrationOptions(), &model);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("1 classes"), std::string::npos) << s.message();
  ConfusionCounts broken(3);
  broken.counts.pop_back();
  EXPECT_FALSE(CalibrateSensorModel(broken, CalibrationOptions(), &model).ok());
}

TEST(Calibration, AccumulatesConfusionsFromLabelImages) {
  const ClassList classes({{10, "a", 0, 0, 0}, {20, "b", 0, 0, 0}});
  cv::Mat measured(2, 3, CV_16UC1), truth(2, 3, CV_16UC1);
  const std::uint16_t m[] = {10, 20, 20, kUnknownClassId, 10, 10};
  const std::uint16_t t[] = {10, 10, 20, 20, kUnknownClassId, 20};
  for (int i = 0; i < 6; ++i) {
    measured.at<std::uint16_t>(i / 3, i % 3) = m[i];
    truth.at<std::uint16_t>(i / 3, i % 3) = t[i];
  }
  ConfusionCounts counts(2);
  ASSERT_TRUE(AccumulateConfusion(measured, truth, classes, 4, &counts).ok());
  EXPECT_EQ(counts.at(0, 0), 1u);
  EXPECT_EQ(counts.at(0, 1), 1u);
  EXPECT_EQ(counts.at(1, 1), 1u);
  EXPECT_EQ(counts.at(1, 0), 1u);

  measured.at<std::uint16_t>(1, 2) = 30;
  Status s = AccumulateConfusion(measured, truth, classes, 4, &counts);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("frame 4: measured label image pixel (u=2, v=1) has class id 30"),
            std::string::npos)
      << s.message();
  ConfusionCounts wrong_size(3);
  s = AccumulateConfusion(truth, truth, classes, 4, &wrong_size);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("confusion matrix has 3 classes, class list has 2"),
            std::string::npos)
      << s.message();
  EXPECT_FALSE(AccumulateConfusion(truth, truth(cv::Rect(0, 0, 2, 2)), classes, 4, &counts).ok());
}

TEST(Calibration, LayerRejectsAModelThatDoesNotFit) {
  ConfusionCounts counts(3);
  counts.Add(0, 0, 1000000000);  // class 1 and 2 almost never occur: prior far below −10
  SensorModel model;
  ASSERT_TRUE(CalibrateSensorModel(counts, CalibrationOptions(), &model).ok());
  EXPECT_THROW(SemanticLayer(testing::OptionsFor(FusionModel::kMulticlassLogOdds, 3), model),
               InputError);
  EXPECT_NO_THROW(SemanticLayer(testing::OptionsFor(FusionModel::kBayesian, 3), model));
  EXPECT_THROW(SemanticLayer(testing::OptionsFor(FusionModel::kBayesian, 4), model), InputError);
}

}  // namespace
}  // namespace reefmap
