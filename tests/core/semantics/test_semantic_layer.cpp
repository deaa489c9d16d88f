// SemanticLayer: clamping arithmetic of eq. 4.10, merging (eq. 4.3), estimates of known
// distributions, slot management and the frame update.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "reefmap/core/semantics/log_odds.h"
#include "reefmap/core/semantics/semantic_layer.h"
#include "semantics_test_util.h"

namespace reefmap {
namespace {

using testing::kAllModels;
using testing::NoisyLabel;
using testing::OneHotRow;
using testing::OptionsFor;

// Updates `slot` with `count` identical one-class measurements.
void Observe(SemanticLayer& layer, std::size_t slot, int label, int count) {
  const std::vector<float> row = OneHotRow(layer.num_classes(), label);
  for (int i = 0; i < count; ++i) layer.UpdateSlot(slot, row.data(), MeasurementKind::kLabelHistogram);
}

TEST(LogOdds, ThesisInverseSensorModelValues) {
  EXPECT_NEAR(LogOdds(0.95f), 2.9444f, 1e-4f);
  EXPECT_NEAR(LogOdds(0.05f), -2.9444f, 1e-4f);
  EXPECT_NEAR(kThesisPrintedLogOdds - LogOdds(0.95f), 0.0496f, 1e-4f);  // the printed typo
  EXPECT_NEAR(ProbabilityFromLogOdds(LogOdds(0.3f)), 0.3f, 1e-6f);
}

struct ClampCase {
  float prior_log_odds;
  float max_log_odds;
  IsmLogOdds preset;
};

// With a constant correct measurement l_n = l0 + n (hit − l0) until it is clamped, so the clamp
// is first reached after n = ceil((l_max − l0) / (hit − l0)) updates.
TEST(BinaryLogOdds, ReachesTheClampAfterThePredictedNumberOfUpdates) {
  const ClampCase cases[] = {{0.0f, 10.0f, IsmLogOdds::kFromProbabilities},
                             {0.0f, 3.5f, IsmLogOdds::kFromProbabilities},
                             {0.0f, 8.9f, IsmLogOdds::kFromProbabilities},
                             {0.0f, 8.9f, IsmLogOdds::kThesisPrinted},
                             {-1.0f, 10.0f, IsmLogOdds::kFromProbabilities},
                             {0.5f, 20.0f, IsmLogOdds::kFromProbabilities}};
  const int expected_updates[] = {4, 2, 4, 3, 3, 8};
  for (int i = 0; i < 6; ++i) {
    const ClampCase& c = cases[i];
    SemanticOptions options = OptionsFor(FusionModel::kBinaryLogOdds, 2);
    options.prior_log_odds = c.prior_log_odds;
    options.max_log_odds = c.max_log_odds;
    options.ism_log_odds = c.preset;
    const double hit = c.preset == IsmLogOdds::kThesisPrinted ? 2.994 : std::log(0.95 / 0.05);
    const int predicted = int(std::ceil((c.max_log_odds - c.prior_log_odds) / (hit - c.prior_log_odds)));
    ASSERT_EQ(predicted, expected_updates[i]) << "case " << i;
    SemanticLayer layer(options);
    layer.Resize(1);
    int updates = 0;
    while (layer.SlotState(0)[0] < c.max_log_odds && updates < 100) {
      Observe(layer, 0, 1, 1);
      ++updates;
    }
    EXPECT_EQ(updates, predicted) << "case " << i;
    EXPECT_EQ(layer.SlotState(0)[0], c.max_log_odds) << "case " << i;
  }
}

// With one hard hit or miss per update the label is the sign of the clamped walk hits − misses,
// and the clamp at ±10 is reached and left after the same numbers of steps for ±2.944 and
// ±2.994 (10/2.944 = 3.40, 10/2.994 = 3.34): the thesis' printed value changes no label, only
// the confidence — also on ties (equal hits and misses), which float rounding must not decide.
TEST(BinaryLogOdds, ThePrintedLogOddsChangeNoHardLabel) {
  SemanticOptions from_p = OptionsFor(FusionModel::kBinaryLogOdds, 2);
  SemanticOptions printed = from_p;
  printed.ism_log_odds = IsmLogOdds::kThesisPrinted;
  SemanticLayer a(from_p), b(printed);
  const int slots = 20000;
  a.Resize(slots);
  b.Resize(slots);
  std::mt19937 rng(3);
  int ties = 0, confidence_differs = 0;
  for (int slot = 0; slot < slots; ++slot) {
    const int updates = 1 + static_cast<int>(rng() % 24);
    const double p_hit = (rng() % 1001) / 1000.0;
    // Reference: the walk in double with ln(19) = 2.944 per step, clamped at ±10.
    double walk = 0.0;
    for (int t = 0; t < updates; ++t) {
      const bool hit = (rng() % 1000) / 1000.0 < p_hit;
      Observe(a, slot, hit ? 1 : 0, 1);
      Observe(b, slot, hit ? 1 : 0, 1);
      walk = std::clamp(walk + (hit ? 1.0 : -1.0) * std::log(19.0), -10.0, 10.0);
    }
    ASSERT_EQ(a.Label(slot), b.Label(slot)) << "slot " << slot << ", " << updates << " updates";
    // A tie is "not the class of interest" for both.
    if (std::abs(a.SlotState(slot)[0]) < 1e-3f) {
      ++ties;
      EXPECT_EQ(a.Label(slot), 0);
    }
    if (walk > 1e-3) {
      EXPECT_EQ(a.Label(slot), 1);
    }
    if (walk < -1e-3) {
      EXPECT_EQ(a.Label(slot), 0);
    }
    confidence_differs += a.Confidence(slot) != b.Confidence(slot);
  }
  EXPECT_GT(ties, 500);
  EXPECT_GT(confidence_differs, slots / 4);  // saturated slots (±10) agree
}

// Where the clamp lies between three steps of the two models (8.9: 3 · 2.944 < 8.9 < 3 · 2.994)
// the printed value saturates one update earlier and forgets more: after 4 hits and 3 misses
// ±2.944 says 8.9 − 3 · 2.944 = +0.068 (the class), ±2.994 says 8.9 − 3 · 2.994 = −0.082.
TEST(BinaryLogOdds, AClampBetweenTheirThirdStepsSeparatesTheTwoModelsLabels) {
  SemanticOptions from_p = OptionsFor(FusionModel::kBinaryLogOdds, 2);
  from_p.max_log_odds = 8.9f;
  from_p.min_log_odds = -8.9f;
  SemanticOptions printed = from_p;
  printed.ism_log_odds = IsmLogOdds::kThesisPrinted;
  SemanticLayer a(from_p), b(printed);
  a.Resize(1);
  b.Resize(1);
  for (int hit : {1, 1, 1, 1, 0, 0, 0}) {
    Observe(a, 0, hit, 1);
    Observe(b, 0, hit, 1);
  }
  EXPECT_NEAR(a.SlotState(0)[0], 8.9 - 3.0 * std::log(19.0), 1e-4);
  EXPECT_NEAR(b.SlotState(0)[0], 8.9 - 3.0 * 2.994, 1e-4);
  EXPECT_EQ(a.Label(0), 1);
  EXPECT_EQ(b.Label(0), 0);
}

TEST(BinaryLogOdds, ReachesTheLowerClampAfterThePredictedNumberOfMisses) {
  SemanticOptions options = OptionsFor(FusionModel::kBinaryLogOdds, 2);
  options.min_log_odds = -7.0f;
  SemanticLayer layer(options);
  layer.Resize(1);
  Observe(layer, 0, 0, 2);
  EXPECT_NEAR(layer.SlotState(0)[0], 2 * LogOdds(0.05f), 1e-5f);
  Observe(layer, 0, 0, 1);  // ceil(7 / 2.944) = 3
  EXPECT_EQ(layer.SlotState(0)[0], -7.0f);
}

TEST(BinaryLogOdds, ClampingDiscardsEvidenceBeyondTheBound) {
  SemanticLayer layer(OptionsFor(FusionModel::kBinaryLogOdds, 2));
  layer.Resize(1);
  Observe(layer, 0, 1, 50);
  EXPECT_EQ(layer.SlotState(0)[0], 10.0f);
  Observe(layer, 0, 0, 1);
  EXPECT_NEAR(layer.SlotState(0)[0], 10.0f - 2.9444f, 1e-4f);
  Observe(layer, 0, 0, 3);  // four contrary observations flip a saturated label
  EXPECT_EQ(layer.Label(0), 0);
}

TEST(MulticlassLogOdds, EveryClassStaysWithinTheBounds) {
  SemanticLayer layer(OptionsFor(FusionModel::kMulticlassLogOdds, 6));
  layer.Resize(1);
  std::mt19937_64 rng(3);
  for (int i = 0; i < 300; ++i) Observe(layer, 0, NoisyLabel(rng, 2, 6, 0.6), 1);
  for (int c = 0; c < 6; ++c) {
    EXPECT_GE(layer.SlotState(0)[c], -10.0f);
    EXPECT_LE(layer.SlotState(0)[c], 10.0f);
  }
  EXPECT_EQ(layer.Label(0), 2);
}

// Random evidence: a mix of hard and soft label histograms over k classes.
std::vector<std::vector<float>> RandomEvidence(std::mt19937_64& rng, int count, int k) {
  std::uniform_int_distribution<int> pixels(0, 6);
  std::vector<std::vector<float>> rows;
  for (int i = 0; i < count; ++i) {
    std::vector<float> row(k);
    float total = 0.0f;
    for (float& v : row) total += v = float(pixels(rng));
    if (total == 0.0f) row[0] = 1.0f;
    rows.push_back(row);
  }
  return rows;
}

TEST(SemanticLayer, EstimatesOfKnownDistributions) {
  const float ln2 = std::log(2.0f);
  {
    SemanticLayer layer(OptionsFor(FusionModel::kBinaryLogOdds, 3));
    layer.Resize(2);
    EXPECT_EQ(layer.Label(0), 0);  // p = 0.5 exactly is "rest"
    EXPECT_NEAR(layer.Confidence(0), 0.5f, 1e-6f);
    EXPECT_NEAR(layer.EntropyNats(0), ln2, 1e-6f);
    Observe(layer, 1, 1, 1);
    const SemanticEstimate e = layer.Estimate(1);
    EXPECT_EQ(e.label, 1);
    EXPECT_NEAR(e.confidence, 0.95f, 1e-5f);
    EXPECT_NEAR(e.entropy_nats, -(0.95f * std::log(0.95f) + 0.05f * std::log(0.05f)), 1e-5f);
    const std::vector<float> p = layer.Probabilities(1);
    EXPECT_NEAR(p[0], 0.05f, 1e-5f);
    EXPECT_NEAR(p[1], 0.95f, 1e-5f);
    EXPECT_EQ(p[2], 0.0f);
  }
  {
    SemanticLayer layer(OptionsFor(FusionModel::kMajority, 4));
    layer.Resize(2);
    EXPECT_NEAR(layer.EntropyNats(0), std::log(4.0f), 1e-6f);  // no votes: uniform
    EXPECT_NEAR(layer.Confidence(0), 0.25f, 1e-6f);
    Observe(layer, 1, 2, 3);
    Observe(layer, 1, 0, 1);
    const SemanticEstimate e = layer.Estimate(1);
    EXPECT_EQ(e.label, 2);
    EXPECT_NEAR(e.confidence, 0.75f, 1e-6f);
    EXPECT_NEAR(e.entropy_nats, -(0.75f * std::log(0.75f) + 0.25f * std::log(0.25f)), 1e-6f);
  }
  {
    SemanticLayer layer(OptionsFor(FusionModel::kBayesian, 4));
    layer.Resize(2);
    EXPECT_NEAR(layer.EntropyNats(0), std::log(4.0f), 1e-5f);
    Observe(layer, 1, 3, 1);  // fixed confusion: p_hit on the diagonal, rest spread evenly
    const std::vector<float> p = layer.Probabilities(1);
    EXPECT_NEAR(p[3], 0.95f, 1e-5f);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(p[c], 0.05f / 3.0f, 1e-6f);
    EXPECT_EQ(layer.Label(1), 3);
  }
  {
    SemanticLayer layer(OptionsFor(FusionModel::kMulticlassLogOdds, 2));
    layer.Resize(1);
    Observe(layer, 0, 1, 1);  // σ(+2.944) = 0.95 and σ(−2.944) = 0.05: already normalised
    EXPECT_NEAR(layer.Confidence(0), 0.95f, 1e-5f);
    EXPECT_EQ(layer.Label(0), 1);
  }
}

TEST(Bayesian, MeasurementLikelihoodMultipliesByTheMeasuredProbabilities) {
  SemanticOptions options = OptionsFor(FusionModel::kBayesian, 3);
  options.bayesian_likelihood = BayesianLikelihood::kMeasurement;
  SemanticLayer layer(options);
  layer.Resize(1);
  const float q1[] = {0.2f, 0.5f, 0.3f};
  const float q2[] = {0.6f, 0.3f, 0.1f};
  layer.UpdateSlot(0, q1, MeasurementKind::kProbabilities);
  layer.UpdateSlot(0, q2, MeasurementKind::kProbabilities);
  // eq. 4.1 with a uniform prior: p ∝ q1 · q2.
  const float z = 0.2f * 0.6f + 0.5f * 0.3f + 0.3f * 0.1f;
  const std::vector<float> p = layer.Probabilities(0);
  EXPECT_NEAR(p[0], 0.12f / z, 1e-5f);
  EXPECT_NEAR(p[1], 0.15f / z, 1e-5f);
  EXPECT_NEAR(p[2], 0.03f / z, 1e-5f);
  // A zero probability is floored, so the class is improbable but not impossible.
  const float q3[] = {0.0f, 0.0f, 1.0f};
  layer.UpdateSlot(0, q3, MeasurementKind::kProbabilities);
  EXPECT_TRUE(std::isfinite(layer.SlotState(0)[0]));
  EXPECT_EQ(layer.Label(0), 2);
}

// Consistent evidence = every model sees the same measurements. Multi-class log-odds (p_hit on
// the true class, p_miss elsewhere) and the Bayesian update with the matching confusion matrix
// both rank classes by their accumulated (fractional) votes, so their argmax must agree.
TEST(SemanticLayer, MulticlassAndBayesianAgreeOnTheArgmax) {
  const int k = 7;
  for (HistogramPolicy policy : {HistogramPolicy::kMajorityLabel, HistogramPolicy::kLabelFraction}) {
    SemanticOptions multi = OptionsFor(FusionModel::kMulticlassLogOdds, k);
    multi.min_log_odds = -1e4f;
    multi.max_log_odds = 1e4f;
    multi.histogram_policy = policy;
    SemanticOptions bayes = OptionsFor(FusionModel::kBayesian, k);
    bayes.histogram_policy = policy;
    SemanticLayer multi_layer(multi), bayes_layer(bayes);
    const int slots = 2000;
    multi_layer.Resize(slots);
    bayes_layer.Resize(slots);
    std::mt19937_64 rng(21);
    int compared = 0;
    for (int s = 0; s < slots; ++s) {
      const auto rows = RandomEvidence(rng, 8, k);
      std::vector<double> votes(k, 0.0);
      for (const auto& row : rows) {
        multi_layer.UpdateSlot(s, row.data(), MeasurementKind::kLabelHistogram);
        bayes_layer.UpdateSlot(s, row.data(), MeasurementKind::kLabelHistogram);
        double total = 0.0;
        for (float v : row) total += v;
        const int top = int(std::max_element(row.begin(), row.end()) - row.begin());
        for (int c = 0; c < k; ++c) {
          votes[c] += policy == HistogramPolicy::kMajorityLabel ? (c == top) : row[c] / total;
        }
      }
      std::vector<double> sorted = votes;
      std::sort(sorted.rbegin(), sorted.rend());
      if (sorted[0] - sorted[1] < 1e-3) continue;  // tied votes: either label is right
      ++compared;
      const int expected = int(std::max_element(votes.begin(), votes.end()) - votes.begin());
      ASSERT_EQ(multi_layer.Label(s), expected) << EnumName(policy) << " slot " << s;
      ASSERT_EQ(bayes_layer.Label(s), expected) << EnumName(policy) << " slot " << s;
    }
    EXPECT_GT(compared, slots / 2);
  }
}

TEST(BinaryLogOdds, MajorityLabelFollowsTheThesisBinaryMask) {
  SemanticLayer layer(OptionsFor(FusionModel::kBinaryLogOdds, 3));
  layer.Resize(2);
  // Class 1 is the most frequent single label but not the majority of the mask: a miss.
  const float plurality[] = {4.0f, 5.0f, 3.0f};
  layer.UpdateSlot(0, plurality, MeasurementKind::kLabelHistogram);
  EXPECT_NEAR(layer.SlotState(0)[0], LogOdds(0.05f), 1e-5f);
  const float majority[] = {2.0f, 7.0f, 3.0f};
  layer.UpdateSlot(1, majority, MeasurementKind::kLabelHistogram);
  EXPECT_NEAR(layer.SlotState(1)[0], LogOdds(0.95f), 1e-5f);
}

TEST(BinaryLogOdds, LabelFractionWeightsHitAndMiss) {
  SemanticOptions options = OptionsFor(FusionModel::kBinaryLogOdds, 2);
  options.histogram_policy = HistogramPolicy::kLabelFraction;
  SemanticLayer layer(options);
  layer.Resize(2);
  const float half[] = {5.0f, 5.0f};
  layer.UpdateSlot(0, half, MeasurementKind::kLabelHistogram);
  EXPECT_NEAR(layer.SlotState(0)[0], 0.0f, 1e-6f);  // symmetric ISM: half a hit + half a miss
  const float quarter[] = {3.0f, 1.0f};
  layer.UpdateSlot(1, quarter, MeasurementKind::kLabelHistogram);
  EXPECT_NEAR(layer.SlotState(1)[0], 0.25f * LogOdds(0.95f) + 0.75f * LogOdds(0.05f), 1e-5f);
}

TEST(SemanticLayer, ResizeResetAndCopySlots) {
  for (FusionModel model : kAllModels) {
    SemanticOptions options = OptionsFor(model, 5);
    options.prior_log_odds = -0.5f;
    SemanticLayer layer(options);
    layer.Resize(2);
    const std::vector<float> prior(layer.SlotState(0), layer.SlotState(0) + layer.stride());
    Observe(layer, 0, 1, 3);
    layer.Resize(4);
    EXPECT_EQ(layer.num_slots(), 4u);
    for (std::size_t i = 0; i < layer.stride(); ++i) {
      EXPECT_EQ(layer.SlotState(3)[i], prior[i]) << EnumName(model);
    }
    EXPECT_EQ(layer.Label(0), 1) << EnumName(model);
    layer.CopySlot(0, 2);
    EXPECT_EQ(layer.NumUpdates(2), 3u);
    EXPECT_EQ(layer.Probabilities(2), layer.Probabilities(0)) << EnumName(model);
    layer.ResetSlot(0);
    EXPECT_EQ(layer.NumUpdates(0), 0u);
    for (std::size_t i = 0; i < layer.stride(); ++i) {
      EXPECT_EQ(layer.SlotState(0)[i], prior[i]) << EnumName(model);
    }
    layer.Resize(1);
    EXPECT_EQ(layer.num_slots(), 1u);
  }
}

TEST(SemanticLayer, EmptyHistogramIsIgnored) {
  SemanticLayer layer(OptionsFor(FusionModel::kMulticlassLogOdds, 3));
  layer.Resize(1);
  const float empty[] = {0.0f, 0.0f, 0.0f};
  layer.UpdateSlot(0, empty, MeasurementKind::kLabelHistogram);
  EXPECT_EQ(layer.NumUpdates(0), 0u);
  EXPECT_EQ(layer.SlotState(0)[0], 0.0f);
}

TEST(SemanticLayer, FrameUpdateRoutesElementsToSlots) {
  SemanticLayer layer(OptionsFor(FusionModel::kMajority, 3));
  layer.Resize(3);
  SemanticMeasurements m;
  m.num_classes = 3;
  m.values = {0, 4, 1,  /**/ 0, 0, 0,  /**/ 2, 0, 0,  /**/ 0, 0, 9};
  m.num_pixels = {5, 0, 2, 9};
  const SemanticUpdateSummary summary = layer.Update(m, {2, 0, -1, 0});
  EXPECT_EQ(summary.num_updated, 2u);
  EXPECT_EQ(summary.num_without_pixels, 1u);
  EXPECT_EQ(summary.num_without_slot, 1u);
  EXPECT_EQ(layer.Label(2), 1);
  EXPECT_EQ(layer.Label(0), 2);
  EXPECT_EQ(layer.NumUpdates(1), 0u);
}

TEST(SemanticLayer, FrameUpdateRejectsMismatchedMeasurements) {
  SemanticLayer layer(OptionsFor(FusionModel::kMajority, 3));
  layer.Resize(1);
  SemanticMeasurements m;
  m.frame_index = 31;
  m.num_classes = 4;
  m.values.assign(4, 1.0f);
  m.num_pixels = {4};
  try {
    layer.Update(m, {0});
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("frame 31: semantic measurements have 4 classes"),
              std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("num_classes is 3"), std::string::npos) << e.what();
  }
  m.num_classes = 3;
  m.values.assign(3, 1.0f);
  EXPECT_THROW(layer.Update(m, {0, 0}), InputError);
}

}  // namespace
}  // namespace reefmap
