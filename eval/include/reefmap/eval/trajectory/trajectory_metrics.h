#pragma once
// Trajectory error as defined by the TUM RGB-D benchmark (Sturm et al., IROS 2012;
// evaluate_ate.py and evaluate_rpe.py).
//
// ATE, as evaluate_ate.py: estimate and ground-truth poses are paired by stamp with
// AssociateStamps (associate.py's greedy one-to-one matching of |t_gt − t_est| <
// max_difference, 0.02 s by default); the estimate's positions are aligned to the ground
// truth's by least squares (Umeyama: rotation + translation, or with scale for sim3; without
// scale this is the Horn alignment evaluate_ate.py computes) and the ATE is the RMSE of the
// remaining position differences (translation_error_m.rmse; mean, median, std, min, max as the
// script prints them). evaluate_ate.py's --offset is a shift of the estimate's stamps (the caller
// adds it); its --scale is found by sim3 instead.
//
// RPE, with Q the ground truth and P the estimate, for pose pairs (i, j) a delta apart; the
// translational error is ‖trans(E)‖, the rotational error the angle of rot(E) (degrees):
//   associated (default): the pairs are associated poses (as for the ATE) delta frames or
//     seconds apart, and E = (Q_i⁻¹ Q_j)⁻¹ (P_i⁻¹ P_j), eq. 2 of Sturm et al.
//   evaluate_rpe: evaluate_rpe.py --fixed_delta exactly: for every estimate pose i, j is the
//     estimate pose closest to i + delta (frames: the index; seconds: the stamp) and the pair
//     is dropped when j is the last pose; each end takes the ground-truth pose of the closest
//     stamp, and the pair is dropped when that is more than twice the median ground-truth
//     interval away; E = (P_i⁻¹ P_j)(Q_i⁻¹ Q_j)⁻¹, what the script computes. Both E have the same
//     rotation angle; their translations differ when the estimate's rotation is wrong (by up to
//     the rotation error times the step length).
// The script's other mode (every pair, randomly subsampled) is not reproduced.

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
  RpePairing pairing = RpePairing::kAssociated;
  RpeDeltaUnit delta_unit = RpeDeltaUnit::kFrames;
  double delta = 1.0;  // pair distance: associated poses (integer ≥ 1) or seconds (> 0)
  double max_time_difference_s = 0.02;  // association window, as for the ATE (associated)
  // Seconds mode (associated): a pair (i, j) is used only if t_j − t_i is within this of delta, so the end of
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
// (ATE: 3 when aligning, 1 otherwise; RPE: one pair; evaluate_rpe: two, as the script), naming
// the count and the window. evaluate_rpe needs strictly increasing stamps in both trajectories.
AteResult ComputeAte(const std::vector<StampedPose>& ground_truth,
                     const std::vector<StampedPose>& estimate, const AteOptions& options);
RpeResult ComputeRpe(const std::vector<StampedPose>& ground_truth,
                     const std::vector<StampedPose>& estimate, const RpeOptions& options);

}  // namespace reefmap
