#pragma once
// The run-time choices of the semantic fusion (thesis §4.4), each an enum with its string name.
//
// Each enum's name table follows it (EnumName / ParseEnum in reefmap/core/enum_names.h):
//   FusionModel         binary_logodds | multiclass_logodds | bayesian | majority
//   HistogramPolicy     majority_label | label_fraction
//   BayesianLikelihood  measurement | confusion
//   IsmLogOdds          from_probabilities | thesis_printed

#include "reefmap/core/enum_names.h"

namespace reefmap {

// How a map element's class belief is represented and updated.
enum class FusionModel {
  kBinaryLogOdds,      // "binary_logodds": one log-odds for a class of interest vs the rest (eq. 4.10)
  kMulticlassLogOdds,  // "multiclass_logodds": one one-vs-rest log-odds per class (thesis §5.1 future work)
  kBayesian,           // "bayesian": normalised categorical update of SemanticFusion (eq. 4.1), log space
  kMajority,           // "majority": vote counting, a naive baseline
};
template <>
struct EnumNames<FusionModel> {
  static constexpr const char* kWhat = "fusion model";
  static constexpr EnumNameEntry<FusionModel> kTable[] = {
      {FusionModel::kBinaryLogOdds, "binary_logodds"},
      {FusionModel::kMulticlassLogOdds, "multiclass_logodds"},
      {FusionModel::kBayesian, "bayesian"},
      {FusionModel::kMajority, "majority"},
  };
};

// How a superpixel's label histogram becomes the measurement that enters a model.
enum class HistogramPolicy {
  // "majority_label": the superpixel takes its most frequent label (ties → lowest class index) and
  // the model applies its inverse sensor model to that one label. For binary_logodds the vote is
  // between the class of interest and everything else, i.e. the thesis' binary mask: a hit when
  // more than half of the labelled pixels are the class of interest.
  kMajorityLabel,
  // "label_fraction": the fraction q_c of labelled pixels per class weights the evidence, as if the
  // superpixel delivered q_c of a hit and (1 − q_c) of a miss for class c (log-odds models), added
  // q_c votes (majority), Σ_j q_j ln p(measured j | true i) (bayesian, confusion likelihood) or
  // ln max(q_i, min_likelihood) (bayesian, measurement likelihood). Probability measurements
  // always enter this way with q = the mean probability vector.
  kLabelFraction,
};
template <>
struct EnumNames<HistogramPolicy> {
  static constexpr const char* kWhat = "histogram policy";
  static constexpr EnumNameEntry<HistogramPolicy> kTable[] = {
      {HistogramPolicy::kMajorityLabel, "majority_label"},
      {HistogramPolicy::kLabelFraction, "label_fraction"},
  };
};

// Where the bayesian model's likelihood p(measurement | true class) comes from.
enum class BayesianLikelihood {
  kMeasurement,  // "measurement": the measurement's own probability of each class, as SemanticFusion does
  kConfusion,    // "confusion": a confusion matrix p(measured j | true i) (fixed or calibrated)
};
template <>
struct EnumNames<BayesianLikelihood> {
  static constexpr const char* kWhat = "bayesian likelihood";
  static constexpr EnumNameEntry<BayesianLikelihood> kTable[] = {
      {BayesianLikelihood::kMeasurement, "measurement"},
      {BayesianLikelihood::kConfusion, "confusion"},
  };
};

// Which hit/miss log-odds the fixed inverse sensor model uses.
enum class IsmLogOdds {
  kFromProbabilities,  // "from_probabilities": ln(p / (1 − p)) of the configured p_hit / p_miss
                       // (±2.944 for 0.95 / 0.05)
  kThesisPrinted,      // "thesis_printed": ±2.994 exactly as printed in thesis §4.4, a typo for
                       // ln(0.95 / 0.05) = 2.944; kept so the published numbers can be reproduced
};
template <>
struct EnumNames<IsmLogOdds> {
  static constexpr const char* kWhat = "ism log-odds preset";
  static constexpr EnumNameEntry<IsmLogOdds> kTable[] = {
      {IsmLogOdds::kFromProbabilities, "from_probabilities"},
      {IsmLogOdds::kThesisPrinted, "thesis_printed"},
  };
};

}  // namespace reefmap
