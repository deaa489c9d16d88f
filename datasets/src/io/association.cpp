#include "reefmap/datasets/io/association.h"

#include <algorithm>
#include <cmath>
#include <tuple>

namespace reefmap {

std::vector<std::pair<std::size_t, std::size_t>> AssociateStamps(const std::vector<double>& a,
                                                                 const std::vector<double>& b,
                                                                 double max_difference_s) {
  // Candidates: for each a, the b stamps inside the window (b need not be sorted for
  // correctness of the result, but index files are, which makes this a binary search).
  std::vector<std::size_t> b_order(b.size());
  for (std::size_t j = 0; j < b.size(); ++j) b_order[j] = j;
  std::sort(b_order.begin(), b_order.end(), [&](std::size_t x, std::size_t y) { return b[x] < b[y]; });
  std::vector<double> b_sorted(b.size());
  for (std::size_t j = 0; j < b.size(); ++j) b_sorted[j] = b[b_order[j]];

  std::vector<std::tuple<double, std::size_t, std::size_t>> candidates;
  for (std::size_t i = 0; i < a.size(); ++i) {
    auto it = std::lower_bound(b_sorted.begin(), b_sorted.end(), a[i] - max_difference_s);
    for (; it != b_sorted.end() && *it < a[i] + max_difference_s; ++it) {
      const double diff = std::abs(a[i] - *it);
      if (diff < max_difference_s) {
        candidates.emplace_back(diff, i, b_order[static_cast<std::size_t>(it - b_sorted.begin())]);
      }
    }
  }
  std::sort(candidates.begin(), candidates.end());

  std::vector<bool> a_used(a.size(), false), b_used(b.size(), false);
  std::vector<std::pair<std::size_t, std::size_t>> matches;
  for (const auto& [diff, i, j] : candidates) {
    if (a_used[i] || b_used[j]) continue;
    a_used[i] = b_used[j] = true;
    matches.emplace_back(i, j);
  }
  std::sort(matches.begin(), matches.end());
  return matches;
}

PoseInterpolator::PoseInterpolator(std::vector<StampedPose> poses, PoseInterpolationOptions options)
    : poses_(std::move(poses)), options_(options) {}

std::optional<SE3d> PoseInterpolator::At(double stamp) const {
  if (poses_.empty()) return std::nullopt;
  if (stamp <= poses_.front().stamp) {
    if (poses_.front().stamp - stamp <= options_.max_extrapolation_s) return poses_.front().T;
    return std::nullopt;
  }
  if (stamp >= poses_.back().stamp) {
    if (stamp - poses_.back().stamp <= options_.max_extrapolation_s) return poses_.back().T;
    return std::nullopt;
  }
  const auto upper = std::upper_bound(poses_.begin(), poses_.end(), stamp,
                                      [](double t, const StampedPose& p) { return t < p.stamp; });
  const StampedPose& p1 = *upper;
  const StampedPose& p0 = *(upper - 1);
  if (stamp == p0.stamp) return p0.T;
  const double gap = p1.stamp - p0.stamp;
  if (gap > options_.max_gap_s) return std::nullopt;
  return Interpolate(p0.T, p1.T, (stamp - p0.stamp) / gap);
}

}  // namespace reefmap
