#pragma once
// Calibrated inverse sensor model (beyond the thesis, which assumes p = 0.95 for every class):
// count how often the segmentation reports class j where the truth is class i on part of a
// sequence, smooth the counts (Laplace) and derive the sensor model every fusion model uses.

#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "reefmap/core/class_list.h"
#include "reefmap/core/semantics/sensor_model.h"
#include "reefmap/core/status.h"

namespace reefmap {

// Confusion counts, row-major [true i · K + measured j].
struct ConfusionCounts {
  int num_classes = 0;
  std::vector<std::uint64_t> counts;

  ConfusionCounts() = default;
  explicit ConfusionCounts(int classes)
      : num_classes(classes), counts(std::size_t(classes) * std::size_t(classes), 0) {}

  void Add(int true_index, int measured_index, std::uint64_t n = 1) {
    counts[std::size_t(true_index) * num_classes + measured_index] += n;
  }
  std::uint64_t at(int true_index, int measured_index) const {
    return counts[std::size_t(true_index) * num_classes + measured_index];
  }
};

// Adds one frame's pixels to `confusion`: measured and true label images are CV_16UC1 class ids
// of `classes` (same size); pixels where either is kUnknownClassId are skipped. Sizes, types,
// ids outside the class list and a class-count mismatch are errors naming `frame_index`.
Status AccumulateConfusion(const cv::Mat& measured_labels, const cv::Mat& true_labels,
                           const ClassList& classes, std::size_t frame_index,
                           ConfusionCounts* confusion);

struct CalibrationOptions {
  // Laplace pseudo-count added to every cell, so a pair never seen still has non-zero
  // probability: p(measured j | true i) = (n_ij + α) / (n_i + K α).
  double laplace_pseudo_count = 1.0;

  Status Validate() const;
};

// Smoothed p(measured j | true i), row-major [true i · K + measured j].
std::vector<double> MeasurementProbabilities(const ConfusionCounts& confusion,
                                             const CalibrationOptions& options);

// The sensor model of a confusion matrix. With the smoothed joint p(i, j) = (n_ij + α)/(n + K²α):
// bayesian likelihood = p(measured j | true i), bayesian prior = p(true i); per class c the
// log-odds models use l0_c = l(p(true c)), hit = l(p(true c | measured c)) and
// miss = l(p(true c | measured ≠ c)), so each one-vs-rest update adds the exact log likelihood
// ratio of the observation. Errors: fewer than 2 or more than 255 classes, wrong count array
// size, invalid options.
Status CalibrateSensorModel(const ConfusionCounts& confusion, const CalibrationOptions& options,
                            SensorModel* model);

}  // namespace reefmap
