#include "reefmap/core/semantics/semantic_layer.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <string>

#include "reefmap/core/semantics/log_odds.h"

namespace reefmap {
namespace {

// Index of the largest value; the lowest index wins ties so labels are deterministic.
int ArgMax(const float* values, int count) {
  int best = 0;
  for (int i = 1; i < count; ++i) {
    if (values[i] > values[best]) best = i;
  }
  return best;
}

float DistributionEntropyNats(const float* p, int count) {
  float h = 0.0f;
  for (int i = 0; i < count; ++i) {
    if (p[i] > 0.0f) h -= p[i] * std::log(p[i]);
  }
  return h;
}

// Shifts log-probabilities so the largest is 0: the distribution (its softmax) is unchanged
// and the values stay bounded however many updates arrive.
void ShiftMaxToZero(float* log_p, int count) {
  const float top = log_p[ArgMax(log_p, count)];
  for (int i = 0; i < count; ++i) log_p[i] -= top;
}

bool IsLogOdds(FusionModel model) {
  return model == FusionModel::kBinaryLogOdds || model == FusionModel::kMulticlassLogOdds;
}

}  // namespace

SemanticLayer::SemanticLayer(const SemanticOptions& options)
    : SemanticLayer(options, options.Validate().ok() ? FixedSensorModel(options) : SensorModel()) {}

SemanticLayer::SemanticLayer(const SemanticOptions& options, const SensorModel& sensor_model)
    : options_(options), sensor_model_(sensor_model) {
  options_.Validate().WithContext("semantics.").ThrowIfError();
  sensor_model_.Validate().WithContext("semantics.sensor_model.").ThrowIfError();
  if (sensor_model_.num_classes != options_.num_classes) {
    throw InputError("semantics.sensor_model.num_classes: " +
                     std::to_string(sensor_model_.num_classes) + " differs from num_classes = " +
                     std::to_string(options_.num_classes));
  }
  const int k = options_.num_classes;
  if (IsLogOdds(options_.model)) {
    for (int c = 0; c < k; ++c) {
      const float l0 = sensor_model_.prior_log_odds[c];
      if (!(l0 > options_.min_log_odds && l0 < options_.max_log_odds)) {
        throw InputError("semantics.sensor_model.prior_log_odds[" + std::to_string(c) +
                         "]: " + std::to_string(l0) + " lies outside the clamping bounds (" +
                         std::to_string(options_.min_log_odds) + ", " +
                         std::to_string(options_.max_log_odds) + ")");
      }
    }
  }
  stride_ = options_.model == FusionModel::kBinaryLogOdds ? 1 : std::size_t(k);
  switch (options_.model) {
    case FusionModel::kBinaryLogOdds:
      initial_state_ = {sensor_model_.prior_log_odds[options_.binary_class_index]};
      break;
    case FusionModel::kMulticlassLogOdds:
      initial_state_ = sensor_model_.prior_log_odds;
      break;
    case FusionModel::kBayesian:
      initial_state_ = sensor_model_.log_prior;
      ShiftMaxToZero(initial_state_.data(), k);
      break;
    case FusionModel::kMajority:
      initial_state_.assign(k, 0.0f);
      break;
  }
  hit_increment_.resize(k);
  miss_increment_.resize(k);
  for (int c = 0; c < k; ++c) {
    hit_increment_[c] = sensor_model_.hit_log_odds[c] - sensor_model_.prior_log_odds[c];
    miss_increment_[c] = sensor_model_.miss_log_odds[c] - sensor_model_.prior_log_odds[c];
  }
}

void SemanticLayer::Resize(std::size_t num_slots) {
  const std::size_t old_slots = this->num_slots();
  state_.resize(num_slots * stride_);
  num_updates_.resize(num_slots, 0);
  for (std::size_t slot = old_slots; slot < num_slots; ++slot) {
    std::copy(initial_state_.begin(), initial_state_.end(), MutableState(slot));
  }
}

void SemanticLayer::ResetSlot(std::size_t slot) {
  assert(slot < num_slots());
  std::copy(initial_state_.begin(), initial_state_.end(), MutableState(slot));
  num_updates_[slot] = 0;
}

void SemanticLayer::CopySlot(std::size_t from, std::size_t to) {
  assert(from < num_slots() && to < num_slots());
  std::copy_n(SlotState(from), stride_, MutableState(to));
  num_updates_[to] = num_updates_[from];
}

void SemanticLayer::UpdateSlot(std::size_t slot, const float* row, MeasurementKind kind) {
  assert(slot < num_slots());
  const int k = options_.num_classes;
  float total = 0.0f;
  for (int c = 0; c < k; ++c) total += row[c];
  if (!(total > 0.0f)) return;
  const float inv_total = 1.0f / total;
  // A hard measurement is one label: the superpixel's majority label of a histogram.
  const bool hard = kind == MeasurementKind::kLabelHistogram &&
                    options_.histogram_policy == HistogramPolicy::kMajorityLabel;
  const float lo = options_.min_log_odds, hi = options_.max_log_odds;
  const float* hit = hit_increment_.data();
  const float* miss = miss_increment_.data();
  float* s = MutableState(slot);
  switch (options_.model) {
    case FusionModel::kBinaryLogOdds: {
      const int c = options_.binary_class_index;
      float increment;
      if (hard) {
        // The thesis' binary mask: a hit when most labelled pixels are the class of interest.
        increment = 2.0f * row[c] > total ? hit[c] : miss[c];
      } else {
        increment = miss[c] + row[c] * inv_total * (hit[c] - miss[c]);
      }
      s[0] = std::clamp(s[0] + increment, lo, hi);
      break;
    }
    case FusionModel::kMulticlassLogOdds:
      if (hard) {
        const int j = ArgMax(row, k);
        for (int c = 0; c < k; ++c) s[c] = std::clamp(s[c] + (c == j ? hit[c] : miss[c]), lo, hi);
      } else {
        for (int c = 0; c < k; ++c) {
          s[c] = std::clamp(s[c] + miss[c] + row[c] * inv_total * (hit[c] - miss[c]), lo, hi);
        }
      }
      break;
    case FusionModel::kBayesian:
      if (options_.bayesian_likelihood == BayesianLikelihood::kConfusion) {
        const float* log_likelihood = sensor_model_.log_likelihood.data();
        if (hard) {
          const float* ll = log_likelihood + std::size_t(ArgMax(row, k)) * k;
          for (int i = 0; i < k; ++i) s[i] += ll[i];
        } else {
          for (int j = 0; j < k; ++j) {
            if (row[j] <= 0.0f) continue;
            const float q = row[j] * inv_total;
            const float* ll = log_likelihood + std::size_t(j) * k;
            for (int i = 0; i < k; ++i) s[i] += q * ll[i];
          }
        }
      } else {
        const float floor = options_.min_likelihood;
        if (hard) {
          const int j = ArgMax(row, k);
          const float log_floor = std::log(floor);
          for (int i = 0; i < k; ++i) s[i] += i == j ? 0.0f : log_floor;
        } else {
          for (int i = 0; i < k; ++i) s[i] += std::log(std::max(row[i] * inv_total, floor));
        }
      }
      ShiftMaxToZero(s, k);
      break;
    case FusionModel::kMajority:
      if (hard) {
        s[ArgMax(row, k)] += 1.0f;
      } else {
        for (int c = 0; c < k; ++c) s[c] += row[c] * inv_total;
      }
      break;
  }
  ++num_updates_[slot];
}

SemanticUpdateSummary SemanticLayer::Update(const SemanticMeasurements& measurements,
                                            const std::vector<std::int32_t>& slot_of_element) {
  const std::string frame = "frame " + std::to_string(measurements.frame_index) + ": ";
  if (measurements.num_classes != options_.num_classes) {
    throw InputError(frame + "semantic measurements have " +
                     std::to_string(measurements.num_classes) +
                     " classes, semantics.num_classes is " +
                     std::to_string(options_.num_classes));
  }
  if (slot_of_element.size() != measurements.size()) {
    throw InputError(frame + "slot_of_element has " + std::to_string(slot_of_element.size()) +
                     " entries for " + std::to_string(measurements.size()) + " measurements");
  }
  SemanticUpdateSummary summary;
  // A frame's surfels are scattered over the map: fetch the state a few elements ahead so the
  // cache misses overlap instead of stalling one by one.
  constexpr std::size_t kPrefetchDistance = 8;
  for (std::size_t e = 0; e < measurements.size(); ++e) {
    if (e + kPrefetchDistance < measurements.size()) {
      const std::int32_t ahead = slot_of_element[e + kPrefetchDistance];
      if (ahead >= 0 && std::size_t(ahead) < num_slots()) {
        __builtin_prefetch(state_.data() + std::size_t(ahead) * stride_, 1);
      }
    }
    const std::int32_t slot = slot_of_element[e];
    if (slot < 0) {
      ++summary.num_without_slot;
    } else if (measurements.num_pixels[e] == 0) {
      ++summary.num_without_pixels;
    } else {
      UpdateSlot(std::size_t(slot), measurements.row(e), measurements.kind);
      ++summary.num_updated;
    }
  }
  return summary;
}

void SemanticLayer::Probabilities(std::size_t slot, float* out) const {
  assert(slot < num_slots());
  const int k = options_.num_classes;
  const float* s = SlotState(slot);
  switch (options_.model) {
    case FusionModel::kBinaryLogOdds: {
      std::fill(out, out + k, 0.0f);
      const float p = ProbabilityFromLogOdds(s[0]);
      out[options_.binary_class_index] = p;
      out[options_.binary_rest_index] = 1.0f - p;
      return;
    }
    case FusionModel::kMulticlassLogOdds:
      for (int c = 0; c < k; ++c) out[c] = ProbabilityFromLogOdds(s[c]);
      break;
    case FusionModel::kBayesian:
      for (int c = 0; c < k; ++c) out[c] = std::exp(s[c]);
      break;
    case FusionModel::kMajority:
      std::copy_n(s, k, out);
      break;
  }
  float total = 0.0f;
  for (int c = 0; c < k; ++c) total += out[c];
  if (total > 0.0f) {
    for (int c = 0; c < k; ++c) out[c] /= total;
  } else {
    std::fill(out, out + k, 1.0f / float(k));
  }
}

std::vector<float> SemanticLayer::Probabilities(std::size_t slot) const {
  std::vector<float> p(options_.num_classes);
  Probabilities(slot, p.data());
  return p;
}

SemanticEstimate SemanticLayer::Estimate(std::size_t slot) const {
  float p[255];
  const int k = options_.num_classes;
  Probabilities(slot, p);
  SemanticEstimate estimate;
  if (options_.model == FusionModel::kBinaryLogOdds) {
    // p(class of interest) = 0.5 counts as "not the class of interest". Equal numbers of hits
    // and misses leave float rounding, not 0 (ln(0.95/0.05) and ln(0.05/0.95) differ in their
    // last bit, 2.994 sums round up): states within kBinaryTieLogOdds of 0 are that tie, so a
    // tie is decided the same way for every inverse sensor model.
    estimate.label = SlotState(slot)[0] > kBinaryTieLogOdds ? options_.binary_class_index
                                                             : options_.binary_rest_index;
  } else if (options_.model == FusionModel::kMulticlassLogOdds) {
    // Argmax of the log-odds, not of the normalised σ(l), which can round two saturated
    // classes to the same float.
    estimate.label = ArgMax(SlotState(slot), k);
  } else {
    estimate.label = ArgMax(p, k);
  }
  estimate.confidence = p[estimate.label];
  estimate.entropy_nats = DistributionEntropyNats(p, k);
  return estimate;
}

}  // namespace reefmap
