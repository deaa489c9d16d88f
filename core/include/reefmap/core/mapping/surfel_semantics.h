#pragma once
// The semantic state of the surfel map (thesis §4.4): one SemanticLayer slot per surfel slot,
// updated with the label measurement of the superpixel each surfel was fused with or created
// from in the current frame.

#include <vector>

#include "reefmap/core/frame.h"
#include "reefmap/core/mapping/mapper.h"
#include "reefmap/core/semantics/measurement.h"
#include "reefmap/core/semantics/semantic_layer.h"
#include "reefmap/core/surfel/surfel_fusion.h"
#include "reefmap/core/surfel/surfel_map.h"

namespace reefmap {

class SurfelSemantics final : public SlotObserver {
 public:
  // options.num_classes must equal classes.size() (checked; throws InputError).
  SurfelSemantics(const SemanticOptions& options, const ClassList& classes);

  // Builds this frame's per-superpixel measurements from frame.labels (histograms) or
  // frame.probabilities (mean probabilities). A frame with neither has no measurement.
  // Out-of-range ids or malformed probabilities: an error naming the frame; nothing changes.
  Status Measure(const Frame& frame, const SuperpixelImage& superpixels);

  // Applies the measurements to the surfels observed in this frame (fused or created).
  void Apply(const std::vector<SurfelObservation>& observations, const SurfelMap& map);

  // Label (class id), confidence and entropy of a slot.
  void Describe(SurfelSlot slot, MapElement* element) const;

  std::size_t MemoryBytes() const;

  void OnAllocate(SurfelSlot slot) override;
  void OnFree(SurfelSlot slot) override {}

 private:
  ClassList classes_;
  SemanticLayer layer_;
  LabelHistogramBuilder histograms_;
  SemanticMeasurements measurements_;
  bool has_measurements_ = false;
};

}  // namespace reefmap
