#include "reefmap/core/posegraph/ground_truth_loop_detector.h"

#include <algorithm>
#include <cmath>

#include "reefmap/core/geometry/angles.h"

namespace reefmap {
Status LoopClosureOptions::Validate() const {
  if (!(max_distance_m > 0.0 && std::isfinite(max_distance_m))) {
    return Status::Error("max_distance_m must be > 0");
  }
  if (!(max_angle_deg > 0.0 && max_angle_deg <= 180.0)) {
    return Status::Error("max_angle_deg must be in (0, 180]");
  }
  if (min_keyframe_gap < 1) return Status::Error("min_keyframe_gap must be >= 1");
  if (!(miss_rate >= 0.0 && miss_rate < 1.0)) return Status::Error("miss_rate must be in [0, 1)");
  if (!(translation_noise_m >= 0.0 && std::isfinite(translation_noise_m))) {
    return Status::Error("translation_noise_m must be >= 0");
  }
  if (!(rotation_noise_deg >= 0.0 && std::isfinite(rotation_noise_deg))) {
    return Status::Error("rotation_noise_deg must be >= 0");
  }
  if (!(translation_sigma_m > 0.0 && std::isfinite(translation_sigma_m))) {
    return Status::Error("translation_sigma_m must be > 0");
  }
  if (!(rotation_sigma_deg > 0.0 && std::isfinite(rotation_sigma_deg))) {
    return Status::Error("rotation_sigma_deg must be > 0");
  }
  return Status::Ok();
}

std::optional<PoseGraphEdge> DetectGroundTruthLoop(const KeyframeGraph& graph, KeyframeId current,
                                                   const std::vector<KeyframeId>& local_keyframes,
                                                   const LoopClosureOptions& options,
                                                   std::mt19937_64* rng) {
  // Draw all random numbers up front: the stream advances identically whatever is found.
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::normal_distribution<double> normal(0.0, 1.0);
  const double miss_draw = uniform(*rng);
  Eigen::Vector3d dt, dr;
  for (int i = 0; i < 3; ++i) dt[i] = normal(*rng);
  for (int i = 0; i < 3; ++i) dr[i] = normal(*rng);

  if (!options.enabled || current >= graph.size() || !graph[current].T_W_K_gt) return std::nullopt;
  const SE3d& T_W_cur = *graph[current].T_W_K_gt;
  const double max_angle_rad = options.max_angle_deg * kDegToRad;
  std::optional<KeyframeId> best;
  double best_distance = options.max_distance_m;
  for (KeyframeId k = 0; k < graph.size(); ++k) {
    if (k == current || k + static_cast<KeyframeId>(options.min_keyframe_gap) > current) continue;
    const auto& gt = graph[k].T_W_K_gt;
    if (!gt) continue;
    const SE3d T_k_cur = Inverse(*gt) * T_W_cur;
    const double distance = T_k_cur.translation().norm();
    if (distance > best_distance || RotationAngleRad(T_k_cur) > max_angle_rad) continue;
    if (std::find(local_keyframes.begin(), local_keyframes.end(), k) != local_keyframes.end()) {
      continue;
    }
    best = k;
    best_distance = distance;
  }
  if (!best || miss_draw < options.miss_rate) return std::nullopt;

  PoseGraphEdge edge;
  edge.from = *best;
  edge.to = current;
  edge.type = EdgeType::kLoop;
  SE3d noise = SE3d::Identity();
  const Eigen::Vector3d rotvec = dr * (options.rotation_noise_deg * kDegToRad);
  if (rotvec.norm() > 0.0) {
    noise.linear() = Eigen::AngleAxisd(rotvec.norm(), rotvec.normalized()).toRotationMatrix();
  }
  noise.translation() = dt * options.translation_noise_m;
  edge.T_from_to = Inverse(*graph[*best].T_W_K_gt) * T_W_cur * noise;
  edge.translation_sigma_m = options.translation_sigma_m;
  edge.rotation_sigma_rad = options.rotation_sigma_deg * kDegToRad;
  return edge;
}

}  // namespace reefmap
