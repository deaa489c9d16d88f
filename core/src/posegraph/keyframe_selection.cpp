#include "reefmap/core/posegraph/keyframe_selection.h"

#include <cmath>

namespace reefmap {

Status KeyframeSelectionOptions::Validate() const {
  if (!(min_translation_m > 0.0 && std::isfinite(min_translation_m))) {
    return Status::Error("min_translation_m must be > 0");
  }
  if (!(min_rotation_deg > 0.0 && min_rotation_deg <= 180.0)) {
    return Status::Error("min_rotation_deg must be in (0, 180]");
  }
  if (!(min_overlap_ratio >= 0.0 && min_overlap_ratio <= 1.0)) {
    return Status::Error("min_overlap_ratio must be in [0, 1]");
  }
  return Status::Ok();
}

bool IsNewKeyframe(const SE3d& T_W_K, const SE3d& T_W_C, double overlap_ratio,
                   const KeyframeSelectionOptions& options) {
  const SE3d T_K_C = Inverse(T_W_K) * T_W_C;
  if (T_K_C.translation().norm() >= options.min_translation_m) return true;
  if (RotationAngleRad(T_K_C) * 180.0 / M_PI >= options.min_rotation_deg) return true;
  return overlap_ratio < options.min_overlap_ratio;
}

}  // namespace reefmap
