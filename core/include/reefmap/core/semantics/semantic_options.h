#pragma once
// Options of the semantic fusion (thesis §4.4): which model, how measurements enter it, the fixed
// inverse sensor model and its clamping.

#include "reefmap/core/class_list.h"
#include "reefmap/core/semantics/fusion_model.h"
#include "reefmap/core/status.h"

namespace reefmap {

// Semantic fusion needs at least two classes. Every mapper given a class list with fewer (a
// label-free recording such as TUM RGB-D or ICL-NUIM) maps geometry only: it ignores its
// SemanticOptions and the frames' labels, and exports every element with label kUnknownClassId,
// confidence 0 and entropy 0.
inline bool HasSemanticClasses(const ClassList& classes) { return classes.size() >= 2; }

struct SemanticOptions {
  FusionModel model = FusionModel::kBinaryLogOdds;  // fusion model, see fusion_model.h
  int num_classes = 2;  // classes of the run's ClassList (2..255); class index = list position

  // binary_logodds only: the class of interest and the label reported for "the rest".
  int binary_class_index = 1;  // class of interest (the thesis' black mask pixels)
  int binary_rest_index = 0;   // label of elements whose p(class of interest) ≤ 0.5

  HistogramPolicy histogram_policy = HistogramPolicy::kMajorityLabel;  // histogram → measurement

  // Fixed inverse sensor model (thesis §4.4), used when no calibrated SensorModel is given.
  float p_hit = 0.95f;   // p(element is class c | measured c), log-odds +2.944 (eq. 4.10)
  float p_miss = 0.05f;  // p(element is class c | measured another class), log-odds −2.944
  IsmLogOdds ism_log_odds = IsmLogOdds::kFromProbabilities;  // kThesisPrinted → ±2.994 instead
  // Prior log-odds l0 of every class for the log-odds models (eq. 4.10; 0 = p 0.5). The update
  // is l_t = l_{t−1} + ism − l0 (eq. 4.9; the "+ l0" printed in eq. 4.10 is a sign slip that
  // vanishes for the thesis' l0 = 0).
  float prior_log_odds = 0.0f;
  // Clamping bounds of the log-odds models, so an element can still change its label after
  // contrary evidence: at ±10 and ±2.944 per observation four contrary observations flip a
  // saturated binary label.
  float min_log_odds = -10.0f;  // l_min
  float max_log_odds = 10.0f;   // l_max

  // bayesian only.
  BayesianLikelihood bayesian_likelihood = BayesianLikelihood::kConfusion;  // likelihood source
  // Floor on every likelihood (eq. 4.1) so one zero probability cannot rule a class out forever.
  float min_likelihood = 1e-4f;

  // Checks ranges and consistency; the message names the field.
  Status Validate() const;
};

}  // namespace reefmap
