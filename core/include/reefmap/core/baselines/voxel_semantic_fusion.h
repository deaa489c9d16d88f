#pragma once
// Per-voxel semantic fusion shared by the voxel baselines (OctoMap, TSDF), so that they fuse
// labels exactly as the surfels do: the pixels of one frame that fall into a voxel are grouped,
// and the voxel receives one measurement per frame — the histogram of its pixels' class labels,
// or the mean of their class probabilities — through the same SemanticLayer (thesis §4.4).

#include <cstdint>
#include <vector>

#include "reefmap/core/class_list.h"
#include "reefmap/core/frame.h"
#include "reefmap/core/semantics/semantic_layer.h"
#include "reefmap/core/semantics/semantic_options.h"
#include "reefmap/core/status.h"

namespace reefmap {

// One pixel seen in one voxel during one frame.
struct VoxelObservation {
  std::uint64_t voxel_key = 0;  // deterministic voxel identity: groups and orders observations
  std::int32_t* slot = nullptr; // the voxel's semantic slot (−1 = none yet), assigned on demand
  std::int32_t pixel = 0;       // row-major pixel index into the frame's label image
};

// Error unless semantics.num_classes equals the class list size (a list of fewer than two
// classes disables semantics, HasSemanticClasses, and is always accepted). The message names
// the field.
Status CheckSemanticClassCount(const SemanticOptions& semantics, const ClassList& classes);

class VoxelSemanticFusion {
 public:
  // Semantics are enabled when `classes` has at least two classes (HasSemanticClasses). Throws
  // InputError when they are and the options are invalid or their class count differs.
  VoxelSemanticFusion(const SemanticOptions& options, const ClassList& classes);

  bool enabled() const { return enabled_; }
  // True if the frame carries labels or probabilities this fusion will use.
  bool FrameHasSemantics(const Frame& frame) const;
  // Labels: CV_16UC1 ids of the class list (kUnknownClassId = no label); probabilities:
  // CV_32FC(num_classes) with values in [0, 1] summing to 1. The message names the frame, and
  // the pixel and value at fault.
  Status CheckFrame(const Frame& frame) const;

  // True if the pixel contributes evidence (a listed label, or a probability vector).
  bool PixelHasEvidence(const Frame& frame, std::int32_t pixel) const;

  // Fuses one frame: observations are sorted by (voxel_key, pixel), each voxel gets one update,
  // new slots are created in key order, so equal frames give equal slots. Returns the number of
  // voxels updated.
  std::size_t Fuse(const Frame& frame, std::vector<VoxelObservation>* observations);

  const SemanticLayer& layer() const { return layer_; }
  const ClassList& classes() const { return classes_; }
  // Fills label (class id), confidence and entropy of a slot; −1 gives the unknown label.
  void Describe(std::int32_t slot, std::uint16_t* label, float* confidence,
                float* entropy_nats) const;
  std::size_t MemoryBytes() const;

 private:
  bool enabled_ = false;
  ClassList classes_;
  SemanticLayer layer_;
  std::vector<std::int16_t> index_of_id_;  // label id → class index, −1 = not listed
  std::vector<float> row_;                 // num_classes floats of the measurement being built
};

}  // namespace reefmap
