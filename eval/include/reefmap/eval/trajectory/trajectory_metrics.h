#pragma once
// Trajectory error as defined by the TUM RGB-D benchmark (Sturm et al., IROS 2012;
// evaluate_ate.py and evaluate_rpe.py).
//
// Estimate and ground-truth poses are paired by stamp with AssociateStamps (associate.py's
// greedy one-to-one matching). ATE: RMSE of the position differences after aligning the estimate
// to the ground truth (Horn/Umeyama, optionally with scale). RPE: for pose pairs (i, j) a delta
// apart, E = (Q_i⁻¹ Q_j)⁻¹ (P_i⁻¹ P_j) with Q the ground truth and P the estimate; the
// translational error is ‖trans(E)‖, the rotational error the angle of rot(E).

#include <cstddef>
#include <vector>

#include "reefmap/core/geometry/se3.h"
#include "reefmap/core/status.h"
#include "reefmap/datasets/io/tum_files.h"
#include "reefmap/eval/metric_types.h"
#include "reefmap/eval/stats/distribution_stats.h"

namespace reefmap {

struct AteOptions {
  TrajectoryAlignment alignment = TrajectoryAlignment::kSE3;  // evaluate_ate.py aligns in SE(3)
  double max_time_difference_s = 0.02;  // association window (evaluate_ate.py --max_difference)

  Status Validate() const;
};

struct AteResult {
  std::size_t num_pairs = 0;                    // associated poses
  TrajectoryAlignment alignment = TrajectoryAlignment::kSE3;
  SE3d T_gt_est = SE3d::Identity();             // rigid part of the alignment, estimate → gt
  double scale = 1.0;                           // scale of the alignment (1 unless sim3)
  DistributionStats translation_error_m;        // rmse is the ATE
};

struct RpeOptions {
  RpeDeltaUnit delta_unit = RpeDeltaUnit::kFrames;
  double delta = 1.0;  // pair distance: associated poses (integer ≥ 1) or seconds (> 0)
  double max_time_difference_s = 0.02;  // association window, as for the ATE
  // Seconds mode: a pair (i, j) is used only if t_j − t_i is within this of delta, so the end of
  // the trajectory does not produce short pairs.
  double max_delta_deviation_s = 0.05;

  Status Validate() const;
};

struct RpeResult {
  std::size_t num_pairs = 0;               // pose pairs evaluated
  DistributionStats translation_error_m;   // ‖trans(E)‖ per pair
  DistributionStats rotation_error_deg;    // angle of rot(E) per pair, degrees
};

// Both throw InputError for invalid options, non-finite poses, or too few associated poses
// (ATE: 3 when aligning, 1 otherwise; RPE: one pair), naming the count and the window.
AteResult ComputeAte(const std::vector<StampedPose>& ground_truth,
                     const std::vector<StampedPose>& estimate, const AteOptions& options);
RpeResult ComputeRpe(const std::vector<StampedPose>& ground_truth,
                     const std::vector<StampedPose>& estimate, const RpeOptions& options);

}  // namespace reefmap
