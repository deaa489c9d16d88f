#include "reefmap/core/semantics/sensor_model.h"

#include <cmath>
#include <string>

#include "reefmap/core/semantics/log_odds.h"

namespace reefmap {
namespace {

bool AllFinite(const std::vector<float>& values) {
  for (float v : values) {
    if (!std::isfinite(v)) return false;
  }
  return true;
}

}  // namespace

Status SensorModel::Validate() const {
  if (num_classes < 2 || num_classes > 255) {
    return Status::Error("num_classes: " + std::to_string(num_classes) + " is outside 2..255");
  }
  const std::size_t k = static_cast<std::size_t>(num_classes);
  const std::pair<const char*, const std::vector<float>*> per_class[] = {
      {"prior_log_odds", &prior_log_odds},
      {"hit_log_odds", &hit_log_odds},
      {"miss_log_odds", &miss_log_odds},
      {"log_prior", &log_prior}};
  for (const auto& [name, values] : per_class) {
    if (values->size() != k) {
      return Status::Error(std::string(name) + ": has " + std::to_string(values->size()) +
                           " values, expected num_classes = " + std::to_string(k));
    }
    if (!AllFinite(*values)) return Status::Error(std::string(name) + ": values must be finite");
  }
  if (log_likelihood.size() != k * k) {
    return Status::Error("log_likelihood: has " + std::to_string(log_likelihood.size()) +
                         " values, expected num_classes² = " + std::to_string(k * k));
  }
  if (!AllFinite(log_likelihood)) return Status::Error("log_likelihood: values must be finite");
  for (std::size_t i = 0; i < k; ++i) {
    double sum = 0.0;
    for (std::size_t j = 0; j < k; ++j) sum += std::exp(double(log_likelihood[j * k + i]));
    if (std::abs(sum - 1.0) > 1e-3) {
      return Status::Error("log_likelihood: p(measured | true " + std::to_string(i) +
                           ") sums to " + std::to_string(sum) + ", expected 1");
    }
  }
  return Status::Ok();
}

SensorModel FixedSensorModel(const SemanticOptions& options) {
  const int k = options.num_classes;
  const bool printed = options.ism_log_odds == IsmLogOdds::kThesisPrinted;
  const float hit = printed ? kThesisPrintedLogOdds : LogOdds(options.p_hit);
  const float miss = printed ? -kThesisPrintedLogOdds : LogOdds(options.p_miss);
  SensorModel model;
  model.num_classes = k;
  model.prior_log_odds.assign(k, options.prior_log_odds);
  model.hit_log_odds.assign(k, hit);
  model.miss_log_odds.assign(k, miss);
  const float log_hit = std::log(options.p_hit);
  const float log_other = std::log((1.0f - options.p_hit) / float(k - 1));
  model.log_likelihood.resize(std::size_t(k) * k);
  for (int j = 0; j < k; ++j) {
    for (int i = 0; i < k; ++i) model.log_likelihood[j * k + i] = i == j ? log_hit : log_other;
  }
  model.log_prior.assign(k, -std::log(float(k)));
  return model;
}

}  // namespace reefmap
