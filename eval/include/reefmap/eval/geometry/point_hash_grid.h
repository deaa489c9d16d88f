#pragma once
// Static uniform hash grid over a point set for "nearest point within r" queries, r ≤ cell size.
//
// Points are sorted by cell into one contiguous array; a query scans the 3×3×3 cells around it.
// Hash collisions only add candidates (true distances are always computed), never wrong answers.

#include <cstdint>
#include <limits>
#include <unordered_map>
#include <utility>
#include <vector>

#include <Eigen/Core>

namespace reefmap {

class PointHashGrid {
 public:
  // `cell_size_m` must be positive: the largest radius later queries will use.
  PointHashGrid(const std::vector<Eigen::Vector3d>& points, double cell_size_m);

  // Distance from q to its nearest point if that is ≤ max_distance_m (≤ cell size), else
  // infinity.
  double NearestDistance(const Eigen::Vector3d& q, double max_distance_m) const;

  double cell_size_m() const { return cell_size_m_; }
  std::size_t size() const { return points_.size(); }

 private:
  Eigen::Vector3i CellOf(const Eigen::Vector3d& p) const;
  static std::uint64_t Key(const Eigen::Vector3i& cell);

  double cell_size_m_;
  std::vector<Eigen::Vector3d> points_;  // sorted by cell key
  std::unordered_map<std::uint64_t, std::pair<std::uint32_t, std::uint32_t>> cells_;  // [begin, end)
};

}  // namespace reefmap
