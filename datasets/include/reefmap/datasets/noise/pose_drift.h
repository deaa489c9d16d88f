#pragma once
// Odometry drift: a random walk in translation and yaw, accumulated along the path so that a yaw
// error rotates all later motion, as in dead reckoning. The exact trajectory stays beside it as
// ground truth.
//
// With Δs the distance travelled between poses i−1 and i:
//   ψ_i = ψ_{i−1} + N(0, yaw_sigma² · Δs),
//   p'_i = p'_{i−1} + Rz(ψ_i)·(p_i − p_{i−1}) + N(0, translation_sigma² · Δs · I),
//   R'_i = Rz(ψ_i)·R_i,
// so after a straight path of length L without yaw noise each axis errs by σ = translation_sigma·√L.

#include <random>

#include "reefmap/core/status.h"
#include "reefmap/datasets/trajectory/trajectory.h"

namespace reefmap {

struct PoseDriftOptions {
  double translation_sigma_m_per_sqrt_m = 0.01;   // per-axis position random walk, m/√m travelled
  double yaw_sigma_rad_per_sqrt_m = 0.002;        // heading random walk, rad/√m travelled
  Status Validate() const;
};

// The drifting odometry for `ground_truth` (same stamps; the first pose is exact).
Trajectory ApplyPoseDrift(const Trajectory& ground_truth, const PoseDriftOptions& options,
                          std::mt19937_64& rng);

}  // namespace reefmap
