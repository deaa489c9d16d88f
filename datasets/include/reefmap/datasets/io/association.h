#pragma once
// Timestamp association (as TUM's associate.py) and ground-truth pose interpolation.

#include <optional>
#include <utility>
#include <vector>

#include "reefmap/datasets/io/tum_files.h"

namespace reefmap {

// One-to-one matching of two stamp lists, as associate.py does: every pair with
// |a − b| < max_difference_s is a candidate; candidates are taken greedily in order of
// increasing difference, each stamp used at most once. Returns (index in a, index in b) pairs
// sorted by a.
std::vector<std::pair<std::size_t, std::size_t>> AssociateStamps(const std::vector<double>& a,
                                                                 const std::vector<double>& b,
                                                                 double max_difference_s);

struct PoseInterpolationOptions {
  // A stamp this far outside the trajectory's first/last sample takes the end pose; beyond it,
  // no pose (seconds).
  double max_extrapolation_s = 0.02;
  // Bracketing samples further apart than this are a gap: no pose inside it (seconds).
  double max_gap_s = 0.5;
};

// Interpolates a trajectory with strictly increasing stamps at arbitrary stamps.
class PoseInterpolator {
 public:
  PoseInterpolator() = default;
  PoseInterpolator(std::vector<StampedPose> poses, PoseInterpolationOptions options = {});

  bool empty() const { return poses_.empty(); }
  const std::vector<StampedPose>& poses() const { return poses_; }

  // Pose at `stamp` (slerp/lerp between the bracketing samples), or nullopt outside the
  // trajectory or inside a gap.
  std::optional<SE3d> At(double stamp) const;

 private:
  std::vector<StampedPose> poses_;
  PoseInterpolationOptions options_;
};

}  // namespace reefmap
