#include "reefmap/eval/geometry/point_hash_grid.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <numeric>

namespace reefmap {

double DistanceToDisc(const Eigen::Vector3d& q, const Eigen::Vector3d& centre,
                      const Eigen::Vector3d& normal, double radius) {
  const Eigen::Vector3d d = q - centre;
  if (!(radius > 0.0)) return d.norm();
  if (normal.squaredNorm() == 0.0) return std::max(0.0, d.norm() - radius);  // a ball
  const double height = d.dot(normal);                       // along the normal
  const double in_plane = (d - height * normal).norm();      // from the centre, in the plane
  const double outside = std::max(0.0, in_plane - radius);   // beyond the rim
  return std::sqrt(height * height + outside * outside);
}

PointHashGrid::PointHashGrid(const std::vector<Eigen::Vector3d>& points, double cell_size_m)
    : PointHashGrid(points, {}, {}, cell_size_m) {}

PointHashGrid::PointHashGrid(const std::vector<Eigen::Vector3d>& centres,
                             const std::vector<Eigen::Vector3d>& normals,
                             const std::vector<double>& radii, double cell_size_m)
    : cell_size_m_(cell_size_m) {
  assert(cell_size_m > 0.0);
  assert(normals.size() == radii.size() && (normals.empty() || normals.size() == centres.size()));
  const std::vector<Eigen::Vector3d>& points = centres;
  std::vector<std::uint64_t> keys(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) keys[i] = Key(CellOf(points[i]));
  std::vector<std::uint32_t> order(points.size());
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(),
            [&keys](std::uint32_t a, std::uint32_t b) { return keys[a] < keys[b]; });
  points_.reserve(points.size());
  input_index_ = order;
  for (std::size_t i = 0; i < order.size(); ++i) {
    points_.push_back(points[order[i]]);
    if (!normals.empty()) {
      normals_.push_back(normals[order[i]]);
      radii_.push_back(radii[order[i]]);
      max_radius_ = std::max(max_radius_, radii[order[i]]);
    }
    const std::uint64_t key = keys[order[i]];
    auto [it, inserted] = cells_.try_emplace(key, static_cast<std::uint32_t>(i),
                                             static_cast<std::uint32_t>(i + 1));
    if (!inserted) it->second.second = static_cast<std::uint32_t>(i + 1);
  }
}

Eigen::Vector3i PointHashGrid::CellOf(const Eigen::Vector3d& p) const {
  return (p / cell_size_m_).array().floor().cast<int>();
}

std::uint64_t PointHashGrid::Key(const Eigen::Vector3i& cell) {
  // 21 bits per axis (±1M cells); farther cells wrap around and merely share a bucket.
  const auto bits = [](int v) { return static_cast<std::uint64_t>(v) & 0x1FFFFFu; };
  return bits(cell.x()) | (bits(cell.y()) << 21) | (bits(cell.z()) << 42);
}

double PointHashGrid::NearestDistance(const Eigen::Vector3d& q, double max_distance_m,
                                     std::size_t* index) const {
  assert(max_distance_m + max_radius_ <= cell_size_m_ * (1.0 + 1e-12));
  const Eigen::Vector3i centre = CellOf(q);
  // Distance from q to the lower and upper faces of its own cell, per axis: the lower bound of
  // the distance to any centre in a neighbouring cell (less the largest disc radius for discs),
  // which prunes most of the 26 neighbours once the own cell has produced a close point.
  const Eigen::Vector3d to_lower = q - centre.cast<double>() * cell_size_m_;
  const Eigen::Vector3d to_upper = Eigen::Vector3d::Constant(cell_size_m_) - to_lower;
  double best_sq = max_distance_m * max_distance_m;
  double best_centre_sq = std::numeric_limits<double>::infinity();  // tie-break between discs
  std::uint32_t best = 0;
  bool found = false;
  const bool discs = !normals_.empty();
  const auto scan = [&](const Eigen::Vector3i& offset) {
    double bound_sq = 0.0;
    for (int k = 0; k < 3; ++k) {
      if (offset[k] < 0) bound_sq += to_lower[k] * to_lower[k];
      if (offset[k] > 0) bound_sq += to_upper[k] * to_upper[k];
    }
    if (discs) {
      const double bound = std::max(0.0, std::sqrt(bound_sq) - max_radius_);
      bound_sq = bound * bound;
    }
    if (bound_sq > best_sq) return;
    const auto it = cells_.find(Key(centre + offset));
    if (it == cells_.end()) return;
    for (std::uint32_t i = it->second.first; i < it->second.second; ++i) {
      const double centre_sq = (points_[i] - q).squaredNorm();
      double d_sq = centre_sq;
      if (discs) {
        const double d = DistanceToDisc(q, points_[i], normals_[i], radii_[i]);
        d_sq = d * d;
      }
      // Overlapping discs all contain q at distance 0: the nearest centre decides among them.
      if (d_sq < best_sq || (d_sq == best_sq && centre_sq < best_centre_sq)) {
        best_sq = d_sq;
        best_centre_sq = centre_sq;
        best = i;
        found = true;
      }
    }
  };
  scan(Eigen::Vector3i::Zero());
  for (int dz = -1; dz <= 1; ++dz) {
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        if (dx != 0 || dy != 0 || dz != 0) scan(Eigen::Vector3i(dx, dy, dz));
      }
    }
  }
  if (!found) return std::numeric_limits<double>::infinity();
  if (index) *index = input_index_[best];
  return std::sqrt(best_sq);
}

}  // namespace reefmap
