#include "reefmap/core/semantics/semantic_options.h"

#include <cmath>
#include <string>

namespace reefmap {
namespace {

bool IsOpenProbability(float p) { return std::isfinite(p) && p > 0.0f && p < 1.0f; }

}  // namespace

Status SemanticOptions::Validate() const {
  if (num_classes < 2 || num_classes > 255) {
    return Status::Error("num_classes: " + std::to_string(num_classes) + " is outside 2..255");
  }
  if (model == FusionModel::kBinaryLogOdds) {
    if (binary_class_index < 0 || binary_class_index >= num_classes) {
      return Status::Error("binary_class_index: " + std::to_string(binary_class_index) +
                           " is not a class index below num_classes = " +
                           std::to_string(num_classes));
    }
    if (binary_rest_index < 0 || binary_rest_index >= num_classes) {
      return Status::Error("binary_rest_index: " + std::to_string(binary_rest_index) +
                           " is not a class index below num_classes = " +
                           std::to_string(num_classes));
    }
    if (binary_rest_index == binary_class_index) {
      return Status::Error("binary_rest_index: must differ from binary_class_index (" +
                           std::to_string(binary_class_index) + ")");
    }
  }
  if (!IsOpenProbability(p_hit)) {
    return Status::Error("p_hit: " + std::to_string(p_hit) + " must lie strictly between 0 and 1");
  }
  if (!IsOpenProbability(p_miss)) {
    return Status::Error("p_miss: " + std::to_string(p_miss) +
                         " must lie strictly between 0 and 1");
  }
  if (!(p_hit > p_miss)) {
    return Status::Error("p_hit: " + std::to_string(p_hit) + " must exceed p_miss (" +
                         std::to_string(p_miss) + ")");
  }
  if (!std::isfinite(prior_log_odds)) return Status::Error("prior_log_odds: must be finite");
  if (!std::isfinite(min_log_odds) || !std::isfinite(max_log_odds)) {
    return Status::Error("min_log_odds/max_log_odds: must be finite");
  }
  if (!(min_log_odds < prior_log_odds && prior_log_odds < max_log_odds)) {
    return Status::Error("prior_log_odds: " + std::to_string(prior_log_odds) +
                         " must lie strictly between min_log_odds (" +
                         std::to_string(min_log_odds) + ") and max_log_odds (" +
                         std::to_string(max_log_odds) + ")");
  }
  if (!(min_likelihood > 0.0f && min_likelihood < 1.0f)) {
    return Status::Error("min_likelihood: " + std::to_string(min_likelihood) +
                         " must lie strictly between 0 and 1");
  }
  return Status::Ok();
}

}  // namespace reefmap
