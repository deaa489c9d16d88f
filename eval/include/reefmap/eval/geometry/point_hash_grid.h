#pragma once
// Static uniform hash grid over a point set for "nearest point within r" queries, r ≤ cell size.
// The points may be discs (centre, unit normal, radius: surfels, voxel faces); distances are
// then to the nearest point of a disc, and the cell size must be ≥ r + the largest radius.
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

// Distance from q to the disc of `centre`, unit `normal` and `radius` (its nearest point: on the
// face when q projects inside, else on the rim). A zero normal makes it a ball of that radius
// (an unoriented voxel cell), a zero radius the centre point.
double DistanceToDisc(const Eigen::Vector3d& q, const Eigen::Vector3d& centre,
                      const Eigen::Vector3d& normal, double radius);

class PointHashGrid {
 public:
  // `cell_size_m` must be positive: the largest radius later queries will use.
  PointHashGrid(const std::vector<Eigen::Vector3d>& points, double cell_size_m);
  // Discs: one normal (zero = a ball) and radius (≥ 0, 0 = a point) per centre; `cell_size_m` must be at
  // least the largest query radius plus the largest disc radius.
  PointHashGrid(const std::vector<Eigen::Vector3d>& centres,
                const std::vector<Eigen::Vector3d>& normals, const std::vector<double>& radii,
                double cell_size_m);

  // Distance from q to its nearest point (or disc) if that is ≤ max_distance_m, else infinity.
  // With `index`, the input index of that point (unchanged when none is that close); among
  // discs at the same distance (q inside several), the one with the nearest centre.
  double NearestDistance(const Eigen::Vector3d& q, double max_distance_m,
                         std::size_t* index = nullptr) const;

  double cell_size_m() const { return cell_size_m_; }
  std::size_t size() const { return points_.size(); }

 private:
  Eigen::Vector3i CellOf(const Eigen::Vector3d& p) const;
  static std::uint64_t Key(const Eigen::Vector3i& cell);

  double cell_size_m_;
  std::vector<Eigen::Vector3d> points_;  // sorted by cell key
  std::vector<Eigen::Vector3d> normals_;  // discs only, same order
  std::vector<double> radii_;             // discs only, same order
  double max_radius_ = 0.0;
  std::vector<std::uint32_t> input_index_;  // input index of each sorted point
  std::unordered_map<std::uint64_t, std::pair<std::uint32_t, std::uint32_t>> cells_;  // [begin, end)
};

}  // namespace reefmap
