#pragma once
// When does a frame become a new keyframe: enough motion since the reference keyframe, or too
// little of the current view explained by the map.

#include "reefmap/core/geometry/se3.h"
#include "reefmap/core/status.h"

namespace reefmap {

struct KeyframeSelectionOptions {
  double min_translation_m = 0.3;  // new keyframe once the camera moved this far from it
  double min_rotation_deg = 15.0;  // … or turned this much
  // … or once fewer than this fraction of the usable superpixels matched a map surfel.
  double min_overlap_ratio = 0.6;

  Status Validate() const;
};

// True when a frame at T_W_C with the given overlap ratio should become a keyframe, the
// reference keyframe being at T_W_K.
bool IsNewKeyframe(const SE3d& T_W_K, const SE3d& T_W_C, double overlap_ratio,
                   const KeyframeSelectionOptions& options);

}  // namespace reefmap
