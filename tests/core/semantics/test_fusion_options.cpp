// Fusion model names, option validation and the fixed sensor model of the options.

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "reefmap/core/semantics/fusion_model.h"
#include "reefmap/core/semantics/log_odds.h"
#include "reefmap/core/semantics/semantic_layer.h"
#include "reefmap/core/semantics/sensor_model.h"

namespace reefmap {
namespace {

TEST(FusionModelNames, RoundTripAndRejectUnknownNames) {
  for (FusionModel m : {FusionModel::kBinaryLogOdds, FusionModel::kMulticlassLogOdds,
                        FusionModel::kBayesian, FusionModel::kMajority}) {
    FusionModel parsed = FusionModel::kMajority == m ? FusionModel::kBayesian : FusionModel::kMajority;
    ASSERT_TRUE(ParseEnum(EnumName(m), &parsed).ok());
    EXPECT_EQ(parsed, m);
  }
  EXPECT_STREQ(EnumName(FusionModel::kBinaryLogOdds), "binary_logodds");
  EXPECT_STREQ(EnumName(FusionModel::kMulticlassLogOdds), "multiclass_logodds");
  FusionModel m = FusionModel::kBayesian;
  const Status s = ParseEnum("binary_log_odds", &m);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("'binary_log_odds'"), std::string::npos);
  EXPECT_NE(s.message().find("binary_logodds, multiclass_logodds, bayesian, majority"),
            std::string::npos)
      << s.message();
  EXPECT_EQ(m, FusionModel::kBayesian);  // untouched on error

  for (HistogramPolicy p : {HistogramPolicy::kMajorityLabel, HistogramPolicy::kLabelFraction}) {
    HistogramPolicy parsed{};
    ASSERT_TRUE(ParseEnum(EnumName(p), &parsed).ok());
    EXPECT_EQ(parsed, p);
  }
  for (BayesianLikelihood l : {BayesianLikelihood::kMeasurement, BayesianLikelihood::kConfusion}) {
    BayesianLikelihood parsed{};
    ASSERT_TRUE(ParseEnum(EnumName(l), &parsed).ok());
    EXPECT_EQ(parsed, l);
  }
  IsmLogOdds preset{};
  ASSERT_TRUE(ParseEnum("thesis_printed", &preset).ok());
  EXPECT_EQ(preset, IsmLogOdds::kThesisPrinted);
  HistogramPolicy policy{};
  EXPECT_FALSE(ParseEnum("mode", &policy).ok());
  BayesianLikelihood likelihood{};
  EXPECT_FALSE(ParseEnum("", &likelihood).ok());
  EXPECT_FALSE(ParseEnum("2.994", &preset).ok());
}

TEST(SemanticOptions, ValidateNamesTheOffendingField) {
  EXPECT_TRUE(SemanticOptions().Validate().ok());
  const std::pair<const char*, std::function<void(SemanticOptions&)>> cases[] = {
      {"num_classes", [](SemanticOptions& o) { o.num_classes = 1; }},
      {"num_classes", [](SemanticOptions& o) { o.num_classes = 256; }},
      {"binary_class_index", [](SemanticOptions& o) { o.binary_class_index = 2; }},
      {"binary_rest_index", [](SemanticOptions& o) { o.binary_rest_index = -1; }},
      {"binary_rest_index", [](SemanticOptions& o) { o.binary_rest_index = 1; }},
      {"p_hit", [](SemanticOptions& o) { o.p_hit = 1.0f; }},
      {"p_miss", [](SemanticOptions& o) { o.p_miss = 0.0f; }},
      {"p_hit", [](SemanticOptions& o) { o.p_hit = 0.04f; }},
      {"prior_log_odds", [](SemanticOptions& o) { o.prior_log_odds = NAN; }},
      {"prior_log_odds", [](SemanticOptions& o) { o.max_log_odds = -1.0f; }},
      {"min_log_odds", [](SemanticOptions& o) { o.min_log_odds = -INFINITY; }},
      {"min_likelihood", [](SemanticOptions& o) { o.min_likelihood = 0.0f; }},
  };
  for (const auto& [field, mutate] : cases) {
    SemanticOptions o;
    mutate(o);
    const Status s = o.Validate();
    ASSERT_FALSE(s.ok()) << field;
    EXPECT_EQ(s.message().rfind(field, 0), 0u) << s.message();
  }
  SemanticOptions multi;
  multi.model = FusionModel::kMulticlassLogOdds;
  multi.binary_class_index = 9;  // only binary_logodds reads it
  EXPECT_TRUE(multi.Validate().ok());
}

TEST(SemanticOptions, LayerConstructionReportsInvalidOptions) {
  SemanticOptions o;
  o.num_classes = 300;
  try {
    SemanticLayer layer(o);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("semantics.num_classes", 0), 0u) << e.what();
  }
}

TEST(FixedSensorModel, UsesTheThesisValuesOrThePrintedPreset) {
  SemanticOptions o;
  o.num_classes = 5;
  SensorModel m = FixedSensorModel(o);
  ASSERT_TRUE(m.Validate().ok()) << m.Validate().message();
  EXPECT_NEAR(m.hit_log_odds[3], 2.9444f, 1e-4f);
  EXPECT_NEAR(m.miss_log_odds[3], -2.9444f, 1e-4f);
  EXPECT_NEAR(std::exp(m.log_likelihood[2 * 5 + 2]), 0.95f, 1e-6f);
  EXPECT_NEAR(std::exp(m.log_likelihood[2 * 5 + 4]), 0.0125f, 1e-6f);
  o.ism_log_odds = IsmLogOdds::kThesisPrinted;
  m = FixedSensorModel(o);
  EXPECT_EQ(m.hit_log_odds[0], kThesisPrintedLogOdds);
  EXPECT_EQ(m.miss_log_odds[0], -kThesisPrintedLogOdds);

  SensorModel broken = m;
  broken.log_likelihood[0] = 0.0f;  // p(measured 0 | true 0) = 1, row no longer sums to 1
  EXPECT_NE(broken.Validate().message().find("log_likelihood"), std::string::npos);
  broken = m;
  broken.hit_log_odds.pop_back();
  EXPECT_NE(broken.Validate().message().find("hit_log_odds"), std::string::npos);
}

}  // namespace
}  // namespace reefmap
