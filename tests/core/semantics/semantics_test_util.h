#pragma once
// Helpers shared by the semantics tests: synthetic noisy labels and one-hot measurement rows.

#include <random>
#include <vector>

#include "reefmap/core/semantics/semantic_options.h"

namespace reefmap::testing {

// The label a segmentation with the given accuracy reports for `truth`: correct with probability
// p_correct, otherwise uniform over the other classes.
inline int NoisyLabel(std::mt19937_64& rng, int truth, int num_classes, double p_correct) {
  std::uniform_real_distribution<double> coin(0.0, 1.0);
  if (coin(rng) < p_correct) return truth;
  std::uniform_int_distribution<int> other(0, num_classes - 2);
  const int wrong = other(rng);
  return wrong >= truth ? wrong + 1 : wrong;
}

// A label histogram of `pixels` pixels that all carry `label`.
inline std::vector<float> OneHotRow(int num_classes, int label, float pixels = 1.0f) {
  std::vector<float> row(num_classes, 0.0f);
  row[label] = pixels;
  return row;
}

inline SemanticOptions OptionsFor(FusionModel model, int num_classes) {
  SemanticOptions options;
  options.model = model;
  options.num_classes = num_classes;
  return options;
}

constexpr FusionModel kAllModels[] = {FusionModel::kBinaryLogOdds,
                                      FusionModel::kMulticlassLogOdds, FusionModel::kBayesian,
                                      FusionModel::kMajority};

}  // namespace reefmap::testing
