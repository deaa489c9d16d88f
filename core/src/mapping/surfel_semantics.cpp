#include "reefmap/core/mapping/surfel_semantics.h"

#include <algorithm>

namespace reefmap {

SurfelSemantics::SurfelSemantics(const SemanticOptions& options, const ClassList& classes)
    : classes_(classes), layer_(options) {
  if (options.num_classes != static_cast<int>(classes.size())) {
    throw InputError("semantics.num_classes is " + std::to_string(options.num_classes) +
                     " but the class list has " + std::to_string(classes.size()) + " classes");
  }
}

Status SurfelSemantics::Measure(const Frame& frame, const SuperpixelImage& superpixels) {
  has_measurements_ = false;
  Status s = Status::Ok();
  if (!frame.probabilities.empty()) {
    s = BuildProbabilityMeasurements(superpixels, frame.probabilities, layer_.num_classes(),
                                     MeasurementOptions{}, frame.index, &measurements_);
  } else if (!frame.labels.empty()) {
    s = histograms_.Build(superpixels, frame.labels, classes_, frame.index, &measurements_);
  } else {
    return Status::Ok();
  }
  has_measurements_ = s.ok();
  return s;
}

void SurfelSemantics::Apply(const std::vector<SurfelObservation>& observations,
                            const SurfelMap& map) {
  if (!has_measurements_) return;
  for (const SurfelObservation& o : observations) {
    if (o.superpixel < 0 || !map.IsLive(o.slot)) continue;
    const auto sp = static_cast<std::size_t>(o.superpixel);
    if (measurements_.num_pixels[sp] == 0) continue;
    layer_.UpdateSlot(o.slot, measurements_.row(sp), measurements_.kind);
  }
}

void SurfelSemantics::Describe(SurfelSlot slot, MapElement* element) const {
  if (slot >= layer_.num_slots() || layer_.NumUpdates(slot) == 0) return;  // never labelled
  const SemanticEstimate e = layer_.Estimate(slot);
  element->label = classes_[static_cast<std::size_t>(e.label)].id;
  element->confidence = e.confidence;
  element->entropy = e.entropy_nats;
}

std::size_t SurfelSemantics::MemoryBytes() const {
  return layer_.num_slots() * (layer_.stride() * sizeof(float) + sizeof(std::uint32_t));
}

void SurfelSemantics::OnAllocate(SurfelSlot slot) {
  if (slot >= layer_.num_slots()) layer_.Resize(std::max<std::size_t>(2 * layer_.num_slots(), slot + 1));
  layer_.ResetSlot(slot);
}

}  // namespace reefmap
