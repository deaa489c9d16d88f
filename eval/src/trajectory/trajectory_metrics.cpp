#include "reefmap/eval/trajectory/trajectory_metrics.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include <Eigen/Geometry>

#include "reefmap/datasets/io/association.h"

namespace reefmap {
namespace {

Status CheckWindow(double max_time_difference_s) {
  if (!(max_time_difference_s > 0.0) || !std::isfinite(max_time_difference_s)) {
    return Status::Error("max_time_difference_s must be positive, got " +
                         std::to_string(max_time_difference_s));
  }
  return Status::Ok();
}

void CheckFinite(const std::vector<StampedPose>& poses, const char* which) {
  for (const StampedPose& p : poses) {
    if (!std::isfinite(p.stamp) || !IsFinite(p.T)) {
      throw InputError(std::string(which) + " trajectory: non-finite pose at stamp " +
                       std::to_string(p.stamp));
    }
  }
}

// Associated (ground truth, estimate) pose pairs in estimate-stamp order.
struct PosePairs {
  std::vector<double> stamps;  // estimate stamps
  std::vector<SE3d> gt, est;
};

PosePairs Associate(const std::vector<StampedPose>& ground_truth,
                    const std::vector<StampedPose>& estimate, double max_time_difference_s,
                    const char* metric) {
  CheckFinite(ground_truth, (std::string(metric) + ": ground-truth").c_str());
  CheckFinite(estimate, (std::string(metric) + ": estimated").c_str());
  std::vector<double> est_stamps, gt_stamps;
  for (const StampedPose& p : estimate) est_stamps.push_back(p.stamp);
  for (const StampedPose& p : ground_truth) gt_stamps.push_back(p.stamp);
  std::vector<std::pair<std::size_t, std::size_t>> matches =
      AssociateStamps(est_stamps, gt_stamps, max_time_difference_s);
  std::sort(matches.begin(), matches.end(), [&](const auto& x, const auto& y) {
    return est_stamps[x.first] < est_stamps[y.first];
  });
  PosePairs pairs;
  for (const auto& [e, g] : matches) {
    pairs.stamps.push_back(est_stamps[e]);
    pairs.est.push_back(estimate[e].T);
    pairs.gt.push_back(ground_truth[g].T);
  }
  return pairs;
}

std::string TooFew(const char* metric, std::size_t have, std::size_t need, std::size_t num_est,
                   std::size_t num_gt, double window_s) {
  return std::string(metric) + ": " + std::to_string(have) + " associated poses (need " +
         std::to_string(need) + ") between " + std::to_string(num_est) + " estimated and " +
         std::to_string(num_gt) + " ground-truth poses within max_time_difference_s = " +
         std::to_string(window_s);
}

// evaluate_rpe.py's find_closest_index, with its bisection and tie order: the index of the
// value of the sorted list `values` closest to t.
std::size_t FindClosestIndex(const std::vector<double>& values, double t) {
  std::size_t begin = 0, end = values.size(), best = 0;
  double difference = std::abs(values[0] - t);
  while (begin < end) {
    const std::size_t middle = (begin + end) / 2;
    if (std::abs(values[middle] - t) < difference) {
      difference = std::abs(values[middle] - t);
      best = middle;
    }
    if (t == values[middle]) return middle;
    if (values[middle] > t) {
      end = middle;
    } else {
      begin = middle + 1;
    }
  }
  return best;
}

void CheckIncreasing(const std::vector<StampedPose>& poses, const char* which) {
  for (std::size_t i = 1; i < poses.size(); ++i) {
    if (!(poses[i].stamp > poses[i - 1].stamp)) {
      throw InputError(std::string("RPE: ") + which + " stamps must increase strictly (pose " +
                       std::to_string(i) + ")");
    }
  }
}

double Median(std::vector<double> v) {  // numpy.median: the mean of the middle two when even
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// evaluate_rpe.py --fixed_delta (see the header): pairs of estimate poses, each end matched to
// the closest ground-truth stamp.
RpeResult ComputeRpeAsEvaluateRpe(const std::vector<StampedPose>& ground_truth,
                                  const std::vector<StampedPose>& estimate,
                                  const RpeOptions& options) {
  CheckFinite(ground_truth, "RPE: ground-truth");
  CheckFinite(estimate, "RPE: estimated");
  CheckIncreasing(ground_truth, "ground-truth");
  CheckIncreasing(estimate, "estimated");
  if (ground_truth.size() < 2 || estimate.size() < 2) {
    throw InputError("RPE: evaluate_rpe needs at least 2 poses in each trajectory (" +
                     std::to_string(estimate.size()) + " estimated, " +
                     std::to_string(ground_truth.size()) + " ground truth)");
  }
  std::vector<double> gt_stamps, est_stamps;
  for (const StampedPose& p : ground_truth) gt_stamps.push_back(p.stamp);
  for (const StampedPose& p : estimate) est_stamps.push_back(p.stamp);
  // The script's overlap check: estimate stamps that are the closest to their closest
  // ground-truth stamp.
  std::vector<std::size_t> overlap;
  for (double t : est_stamps) {
    const std::size_t back = FindClosestIndex(est_stamps, gt_stamps[FindClosestIndex(gt_stamps, t)]);
    if (std::find(overlap.begin(), overlap.end(), back) == overlap.end()) overlap.push_back(back);
  }
  if (overlap.size() < 2) {
    throw InputError("RPE: the estimated and ground-truth stamps overlap in fewer than 2 poses (" +
                     std::to_string(estimate.size()) + " estimated, " +
                     std::to_string(ground_truth.size()) + " ground truth)");
  }
  const std::size_t n = estimate.size();
  std::vector<double> index(n);
  for (std::size_t i = 0; i < n; ++i) {
    index[i] = options.delta_unit == RpeDeltaUnit::kFrames ? static_cast<double>(i) : est_stamps[i];
  }
  std::vector<double> gt_intervals;
  for (std::size_t i = 1; i < gt_stamps.size(); ++i) gt_intervals.push_back(gt_stamps[i] - gt_stamps[i - 1]);
  const double max_difference = 2.0 * Median(gt_intervals);

  std::vector<double> trans, rot;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t j = FindClosestIndex(index, index[i] + options.delta);
    if (j == n - 1) continue;
    const std::size_t g0 = FindClosestIndex(gt_stamps, est_stamps[i]);
    const std::size_t g1 = FindClosestIndex(gt_stamps, est_stamps[j]);
    if (std::abs(gt_stamps[g0] - est_stamps[i]) > max_difference ||
        std::abs(gt_stamps[g1] - est_stamps[j]) > max_difference) {
      continue;
    }
    // ominus(a, b) = a⁻¹ b; error44 = ominus(ominus(P_j, P_i), ominus(Q_j, Q_i)).
    const SE3d est_step = Inverse(estimate[j].T) * estimate[i].T;
    const SE3d gt_step = Inverse(ground_truth[g1].T) * ground_truth[g0].T;
    const SE3d error = Inverse(est_step) * gt_step;
    trans.push_back(error.translation().norm());
    rot.push_back(RotationAngleRad(error) * 180.0 / M_PI);
  }
  if (trans.size() < 2) {
    throw InputError("RPE: " + std::to_string(trans.size()) + " pose pairs " +
                     std::to_string(options.delta) + " " + EnumName(options.delta_unit) +
                     " apart with ground truth within " + std::to_string(max_difference) +
                     " s (evaluate_rpe needs 2) among " + std::to_string(n) + " estimated poses");
  }
  RpeResult result;
  result.num_pairs = trans.size();
  result.translation_error_m = ComputeDistributionStats(std::move(trans));
  result.rotation_error_deg = ComputeDistributionStats(std::move(rot));
  return result;
}

}  // namespace

Status AteOptions::Validate() const { return CheckWindow(max_time_difference_s); }

Status RpeOptions::Validate() const {
  if (Status s = CheckWindow(max_time_difference_s); !s.ok()) return s;
  if (!(delta > 0.0) || !std::isfinite(delta)) {
    return Status::Error("delta must be positive, got " + std::to_string(delta));
  }
  if (delta_unit == RpeDeltaUnit::kFrames && delta != std::floor(delta)) {
    return Status::Error("delta must be a whole number of frames when delta_unit is frames, got " +
                         std::to_string(delta));
  }
  if (!(max_delta_deviation_s > 0.0)) {
    return Status::Error("max_delta_deviation_s must be positive, got " +
                         std::to_string(max_delta_deviation_s));
  }
  return Status::Ok();
}

AteResult ComputeAte(const std::vector<StampedPose>& ground_truth,
                     const std::vector<StampedPose>& estimate, const AteOptions& options) {
  options.Validate().WithContext("ATE options: ").ThrowIfError();
  const PosePairs pairs = Associate(ground_truth, estimate, options.max_time_difference_s, "ATE");
  const std::size_t n = pairs.stamps.size();
  const std::size_t need = options.alignment == TrajectoryAlignment::kNone ? 1 : 3;
  if (n < need) {
    throw InputError(TooFew("ATE", n, need, estimate.size(), ground_truth.size(),
                            options.max_time_difference_s));
  }

  Eigen::Matrix3Xd est(3, n), gt(3, n);
  for (std::size_t i = 0; i < n; ++i) {
    est.col(i) = pairs.est[i].translation();
    gt.col(i) = pairs.gt[i].translation();
  }
  AteResult result;
  result.num_pairs = n;
  result.alignment = options.alignment;
  Eigen::Matrix4d sim = Eigen::Matrix4d::Identity();  // gt ≈ s R est + t
  if (options.alignment != TrajectoryAlignment::kNone) {
    sim = Eigen::umeyama(est, gt, options.alignment == TrajectoryAlignment::kSim3);
  }
  result.scale = sim.block<3, 1>(0, 0).norm();
  result.T_gt_est = MakeSE3(sim.block<3, 3>(0, 0) / result.scale, sim.block<3, 1>(0, 3));

  std::vector<double> errors(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d aligned = sim.block<3, 3>(0, 0) * est.col(i) + sim.block<3, 1>(0, 3);
    errors[i] = (aligned - gt.col(i)).norm();
  }
  result.translation_error_m = ComputeDistributionStats(std::move(errors));
  return result;
}

RpeResult ComputeRpe(const std::vector<StampedPose>& ground_truth,
                     const std::vector<StampedPose>& estimate, const RpeOptions& options) {
  options.Validate().WithContext("RPE options: ").ThrowIfError();
  if (options.pairing == RpePairing::kEvaluateRpe) {
    return ComputeRpeAsEvaluateRpe(ground_truth, estimate, options);
  }
  const PosePairs pairs = Associate(ground_truth, estimate, options.max_time_difference_s, "RPE");
  const std::size_t n = pairs.stamps.size();

  std::vector<std::pair<std::size_t, std::size_t>> index_pairs;
  if (options.delta_unit == RpeDeltaUnit::kFrames) {
    const auto step = static_cast<std::size_t>(options.delta);
    for (std::size_t i = 0; i + step < n; ++i) index_pairs.emplace_back(i, i + step);
  } else {
    std::size_t j = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const double target = pairs.stamps[i] + options.delta;
      // Stamps increase, so the closest stamp to the target only moves forward with i.
      while (j + 1 < n && std::abs(pairs.stamps[j + 1] - target) <= std::abs(pairs.stamps[j] - target)) {
        ++j;
      }
      if (j > i && std::abs(pairs.stamps[j] - target) <= options.max_delta_deviation_s) {
        index_pairs.emplace_back(i, j);
      }
    }
  }
  if (index_pairs.empty()) {
    throw InputError("RPE: no pose pair " + std::to_string(options.delta) + " " +
                     EnumName(options.delta_unit) + " apart among " + std::to_string(n) +
                     " associated poses (" + std::to_string(estimate.size()) + " estimated, " +
                     std::to_string(ground_truth.size()) + " ground truth)");
  }

  std::vector<double> trans, rot;
  for (const auto& [i, j] : index_pairs) {
    const SE3d gt_delta = Inverse(pairs.gt[i]) * pairs.gt[j];
    const SE3d est_delta = Inverse(pairs.est[i]) * pairs.est[j];
    const SE3d error = Inverse(gt_delta) * est_delta;
    trans.push_back(error.translation().norm());
    rot.push_back(RotationAngleRad(error) * 180.0 / M_PI);
  }
  RpeResult result;
  result.num_pairs = index_pairs.size();
  result.translation_error_m = ComputeDistributionStats(std::move(trans));
  result.rotation_error_deg = ComputeDistributionStats(std::move(rot));
  return result;
}

}  // namespace reefmap
