#pragma once
// The inverse sensor model every fusion model reads its evidence from (thesis §4.4): per-class
// hit/miss log-odds for the log-odds models, a likelihood matrix for the bayesian model.
//
// The fixed model uses the thesis' p = 0.95 / 0.05 for every class; a calibrated one is
// estimated from a confusion matrix (confusion_calibration.h).

#include <vector>

#include "reefmap/core/semantics/semantic_options.h"
#include "reefmap/core/status.h"

namespace reefmap {

struct SensorModel {
  int num_classes = 0;
  // Log-odds models, per class c (eq. 4.10):
  std::vector<float> prior_log_odds;  // l0_c: log-odds of p(element is c) before any measurement
  std::vector<float> hit_log_odds;    // l(p(element is c | measured c))
  std::vector<float> miss_log_odds;   // l(p(element is c | measured another class))
  // Bayesian model (eq. 4.1), num_classes² values indexed [measured j · K + true i]:
  // ln p(measured j | true i), so the likelihoods of one measured label are contiguous.
  std::vector<float> log_likelihood;
  std::vector<float> log_prior;  // ln p(true i), the bayesian state before any measurement

  // Sizes agree with num_classes, values are finite, each true class' likelihoods sum to 1.
  Status Validate() const;
};

// The fixed model of the options: hit/miss log-odds ±ln(p/(1−p)) (or the thesis' printed
// ±2.994), prior l0 for every class; likelihood p_hit on the diagonal and (1 − p_hit)/(K − 1)
// elsewhere, uniform bayesian prior. With uniform priors and errors spread evenly over the other
// classes this forward model and the inverse hit/miss model describe the same sensor.
SensorModel FixedSensorModel(const SemanticOptions& options);

}  // namespace reefmap
