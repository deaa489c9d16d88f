#pragma once
// A perfect place recogniser for simulation: detects revisits from ground-truth keyframe poses
// and returns a loop constraint (ground-truth relative pose plus configurable noise), missing a
// configurable fraction of them. Stands in for an appearance-based detector so that experiments
// can separate mapping quality from place-recognition quality.

#include <optional>
#include <random>
#include <vector>

#include "reefmap/core/posegraph/keyframe_graph.h"
#include "reefmap/core/status.h"

namespace reefmap {

struct LoopClosureOptions {
  bool enabled = true;          // false: never propose loop constraints
  double max_distance_m = 0.5;  // revisit when ground-truth keyframe centres are this close …
  double max_angle_deg = 30.0;  // … and their orientations differ by at most this
  // Candidates must be at least this many keyframes older than the current one (on top of
  // not being in the current local map), so that consecutive keyframes never form a "loop".
  int min_keyframe_gap = 10;
  double miss_rate = 0.0;             // probability in [0, 1) that a true revisit is missed
  double translation_noise_m = 0.0;   // σ of Gaussian noise added to each translation axis
  double rotation_noise_deg = 0.0;    // σ of Gaussian noise on each rotation-vector axis
  double translation_sigma_m = 0.01;  // σ the optimiser assumes for the constraint
  double rotation_sigma_deg = 0.5;    // σ the optimiser assumes for the constraint

  Status Validate() const;
};

// Looks for the ground-truth-closest old keyframe of `current` that is not in `local_keyframes`.
// Returns the constraint T_Kold_Kcurrent (EdgeType::kLoop, from = old, to = current), or nullopt
// when there is no revisit, it is missed, or the keyframes lack ground truth. Every call draws
// the same number of random values, so results depend only on the seed and the call sequence.
std::optional<PoseGraphEdge> DetectGroundTruthLoop(const KeyframeGraph& graph, KeyframeId current,
                                                   const std::vector<KeyframeId>& local_keyframes,
                                                   const LoopClosureOptions& options,
                                                   std::mt19937_64* rng);

}  // namespace reefmap
