#include "reefmap/core/baselines/voxel_semantic_fusion.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace reefmap {

Status CheckSemanticClassCount(const SemanticOptions& semantics, const ClassList& classes) {
  if (!HasSemanticClasses(classes) || std::size_t(semantics.num_classes) == classes.size()) {
    return Status::Ok();
  }
  return Status::Error("semantics.num_classes is " + std::to_string(semantics.num_classes) +
                       " but the class list has " + std::to_string(classes.size()) + " classes");
}

namespace {

SemanticOptions CheckedOptions(const SemanticOptions& options, const ClassList& classes) {
  if (!HasSemanticClasses(classes)) return SemanticOptions{};  // off: any valid options will do
  options.Validate().WithContext("semantics.").ThrowIfError();
  CheckSemanticClassCount(options, classes).ThrowIfError();
  return options;
}

}  // namespace

VoxelSemanticFusion::VoxelSemanticFusion(const SemanticOptions& options, const ClassList& classes)
    : enabled_(HasSemanticClasses(classes)), classes_(classes), layer_(CheckedOptions(options, classes)) {
  index_of_id_.assign(classes_.IdSpan(), -1);
  for (std::size_t i = 0; i < classes_.size(); ++i) {
    index_of_id_[classes_[i].id] = std::int16_t(i);
  }
  row_.assign(std::size_t(layer_.num_classes()), 0.0f);
}

bool VoxelSemanticFusion::FrameHasSemantics(const Frame& frame) const {
  return enabled_ && (!frame.probabilities.empty() || !frame.labels.empty());
}

Status VoxelSemanticFusion::CheckFrame(const Frame& frame) const {
  if (!FrameHasSemantics(frame)) return Status::Ok();
  const std::string where = "frame " + std::to_string(frame.index) + ": ";
  if (!frame.probabilities.empty()) {
    const cv::Mat& p = frame.probabilities;
    const int k = layer_.num_classes();
    if (p.depth() != CV_32F || p.channels() != k) {
      return Status::Error(where + "probabilities must be CV_32FC" + std::to_string(k) +
                           " (one channel per class), got " + std::to_string(p.channels()) +
                           " channels");
    }
    if (p.size() != frame.depth_m.size()) {
      return Status::Error(where + "probabilities size differs from the depth image");
    }
    for (int v = 0; v < p.rows; ++v) {
      const float* row = p.ptr<float>(v);
      for (int u = 0; u < p.cols; ++u) {
        float sum = 0.0f;
        for (int c = 0; c < k; ++c) {
          const float q = row[u * k + c];
          if (!(q >= 0.0f && q <= 1.0f)) {
            return Status::Error(where + "probability " + std::to_string(q) + " at pixel (" +
                                 std::to_string(u) + ", " + std::to_string(v) +
                                 ") is outside [0, 1]");
          }
          sum += q;
        }
        if (std::abs(sum - 1.0f) > 0.01f) {
          return Status::Error(where + "probabilities at pixel (" + std::to_string(u) + ", " +
                               std::to_string(v) + ") sum to " + std::to_string(sum) +
                               ", not 1");
        }
      }
    }
    return Status::Ok();
  }
  const cv::Mat& labels = frame.labels;
  if (labels.type() != CV_16UC1) {
    return Status::Error(where + "labels must be CV_16UC1 class ids");
  }
  if (labels.size() != frame.depth_m.size()) {
    return Status::Error(where + "labels size differs from the depth image");
  }
  for (int v = 0; v < labels.rows; ++v) {
    const std::uint16_t* row = labels.ptr<std::uint16_t>(v);
    for (int u = 0; u < labels.cols; ++u) {
      const std::uint16_t id = row[u];
      if (id == kUnknownClassId) continue;
      if (id >= index_of_id_.size() || index_of_id_[id] < 0) {
        return Status::Error(where + "label id " + std::to_string(id) + " at pixel (" +
                             std::to_string(u) + ", " + std::to_string(v) +
                             ") is not in the class list");
      }
    }
  }
  return Status::Ok();
}

bool VoxelSemanticFusion::PixelHasEvidence(const Frame& frame, std::int32_t pixel) const {
  if (!frame.probabilities.empty()) return true;
  return reinterpret_cast<const std::uint16_t*>(frame.labels.data)[pixel] != kUnknownClassId;
}

std::size_t VoxelSemanticFusion::Fuse(const Frame& frame,
                                      std::vector<VoxelObservation>* observations) {
  std::vector<VoxelObservation>& obs = *observations;
  std::sort(obs.begin(), obs.end(), [](const VoxelObservation& a, const VoxelObservation& b) {
    return a.voxel_key != b.voxel_key ? a.voxel_key < b.voxel_key : a.pixel < b.pixel;
  });
  const int k = layer_.num_classes();
  const bool probabilities = !frame.probabilities.empty();
  const MeasurementKind kind =
      probabilities ? MeasurementKind::kProbabilities : MeasurementKind::kLabelHistogram;
  const float* probs = probabilities ? reinterpret_cast<const float*>(frame.probabilities.data)
                                     : nullptr;
  const std::uint16_t* labels =
      probabilities ? nullptr : reinterpret_cast<const std::uint16_t*>(frame.labels.data);
  SemanticLayer& layer = layer_;
  std::size_t updated = 0;
  for (std::size_t begin = 0; begin < obs.size();) {
    std::size_t end = begin;
    std::fill(row_.begin(), row_.end(), 0.0f);
    std::size_t count = 0;
    for (; end < obs.size() && obs[end].voxel_key == obs[begin].voxel_key; ++end) {
      const std::int32_t pixel = obs[end].pixel;
      if (probabilities) {
        const float* q = probs + std::size_t(pixel) * k;
        for (int c = 0; c < k; ++c) row_[c] += q[c];
        ++count;
      } else if (labels[pixel] != kUnknownClassId) {
        row_[index_of_id_[labels[pixel]]] += 1.0f;
        ++count;
      }
    }
    if (count > 0) {
      if (probabilities) {
        for (float& q : row_) q /= float(count);
      }
      std::int32_t& slot = *obs[begin].slot;
      if (slot < 0) {
        slot = std::int32_t(layer.num_slots());
        layer.Resize(layer.num_slots() + 1);
      }
      layer.UpdateSlot(std::size_t(slot), row_.data(), kind);
      ++updated;
    }
    begin = end;
  }
  return updated;
}

void VoxelSemanticFusion::Describe(std::int32_t slot, std::uint16_t* label, float* confidence,
                                   float* entropy_nats) const {
  if (slot < 0) {
    *label = kUnknownClassId;
    *confidence = 0.0f;
    *entropy_nats = 0.0f;
    return;
  }
  const SemanticEstimate e = layer_.Estimate(std::size_t(slot));
  *label = classes_[std::size_t(e.label)].id;
  *confidence = e.confidence;
  *entropy_nats = e.entropy_nats;
}

std::size_t VoxelSemanticFusion::MemoryBytes() const {
  return layer_.num_slots() * (layer_.stride() * sizeof(float) + sizeof(std::uint32_t));
}

}  // namespace reefmap
