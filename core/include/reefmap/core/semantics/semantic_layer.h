#pragma once
// The semantic state of many map elements (surfels), slot-indexed, in one contiguous array
// (thesis §4.4 and its multi-class extension). The surfel map keeps a slot index per surfel;
// the layer knows nothing about geometry.
//
// State per slot, `stride()` floats:
//   binary_logodds      1: log-odds of the class of interest (eq. 4.10), clamped
//   multiclass_logodds  K: one-vs-rest log-odds per class, clamped
//   bayesian            K: log-probabilities, shifted so the largest is 0 (eq. 4.1 up to 1/Z)
//   majority            K: votes per class
// plus an update counter per slot.

#include <cstdint>
#include <vector>

#include "reefmap/core/semantics/measurement.h"
#include "reefmap/core/semantics/semantic_options.h"
#include "reefmap/core/semantics/sensor_model.h"

namespace reefmap {

// What a slot currently believes.
struct SemanticEstimate {
  int label = 0;             // class index with the highest probability (ties → lowest index)
  float confidence = 0.0f;   // probability of `label`
  float entropy_nats = 0.0f; // entropy of the class distribution
};

// Counts of one frame's Update().
struct SemanticUpdateSummary {
  std::size_t num_updated = 0;         // slots that received a measurement
  std::size_t num_without_slot = 0;    // elements whose slot index was −1
  std::size_t num_without_pixels = 0;  // elements with no labelled pixel (nothing to fuse)
};

// A binary log-odds state within this of 0 is a tie (p = 0.5: "not the class of interest"):
// float rounding of equal hit and miss counts, far below any real evidence (±2.9 per update).
inline constexpr float kBinaryTieLogOdds = 1e-4f;

class SemanticLayer {
 public:
  // Fixed inverse sensor model from the options. Throws InputError if options are invalid.
  explicit SemanticLayer(const SemanticOptions& options);
  // Calibrated (or any other) sensor model. Throws InputError if either is invalid, the class
  // counts differ, or a log-odds model's calibrated prior lies outside the clamping bounds.
  SemanticLayer(const SemanticOptions& options, const SensorModel& sensor_model);

  const SemanticOptions& options() const { return options_; }
  const SensorModel& sensor_model() const { return sensor_model_; }
  int num_classes() const { return options_.num_classes; }
  std::size_t stride() const { return stride_; }
  std::size_t num_slots() const { return num_updates_.size(); }

  // Grows (new slots start at the prior) or shrinks the slot array.
  void Resize(std::size_t num_slots);
  void ResetSlot(std::size_t slot);
  void CopySlot(std::size_t from, std::size_t to);

  // Fuses one measurement row (num_classes floats of the given kind) into `slot`; the row is
  // normalised by its sum, and a row summing to 0 (no labelled pixel) is ignored.
  void UpdateSlot(std::size_t slot, const float* row, MeasurementKind kind);
  // Fuses a frame: element e updates slot slot_of_element[e] (−1 = no slot). Throws InputError
  // naming the frame when the measurements' class count or element count does not match.
  SemanticUpdateSummary Update(const SemanticMeasurements& measurements,
                               const std::vector<std::int32_t>& slot_of_element);

  SemanticEstimate Estimate(std::size_t slot) const;
  int Label(std::size_t slot) const { return Estimate(slot).label; }
  float Confidence(std::size_t slot) const { return Estimate(slot).confidence; }
  float EntropyNats(std::size_t slot) const { return Estimate(slot).entropy_nats; }
  // Class distribution of a slot, num_classes values summing to 1 (`out` must hold them).
  // binary: p and 1 − p on the class of interest and the rest class, 0 elsewhere;
  // multiclass: the one-vs-rest probabilities σ(l_c) normalised; bayesian: softmax of the
  // state; majority: vote shares (uniform before any vote).
  void Probabilities(std::size_t slot, float* out) const;
  std::vector<float> Probabilities(std::size_t slot) const;

  std::uint32_t NumUpdates(std::size_t slot) const { return num_updates_[slot]; }
  const float* SlotState(std::size_t slot) const { return state_.data() + slot * stride_; }

 private:
  void InitIncrements();
  float* MutableState(std::size_t slot) { return state_.data() + slot * stride_; }

  SemanticOptions options_;
  SensorModel sensor_model_;
  std::size_t stride_ = 0;
  std::vector<float> initial_state_;  // stride_ values a fresh slot starts with
  std::vector<float> hit_increment_;  // log-odds models: hit − l0 per class
  std::vector<float> miss_increment_; // log-odds models: miss − l0 per class
  std::vector<float> state_;          // num_slots × stride_
  std::vector<std::uint32_t> num_updates_;
};

}  // namespace reefmap
