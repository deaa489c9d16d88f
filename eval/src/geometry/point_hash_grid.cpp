#include "reefmap/eval/geometry/point_hash_grid.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <numeric>

namespace reefmap {

PointHashGrid::PointHashGrid(const std::vector<Eigen::Vector3d>& points, double cell_size_m)
    : cell_size_m_(cell_size_m) {
  assert(cell_size_m > 0.0);
  std::vector<std::uint64_t> keys(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) keys[i] = Key(CellOf(points[i]));
  std::vector<std::uint32_t> order(points.size());
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(),
            [&keys](std::uint32_t a, std::uint32_t b) { return keys[a] < keys[b]; });
  points_.reserve(points.size());
  for (std::size_t i = 0; i < order.size(); ++i) {
    points_.push_back(points[order[i]]);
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

double PointHashGrid::NearestDistance(const Eigen::Vector3d& q, double max_distance_m) const {
  assert(max_distance_m <= cell_size_m_);
  const Eigen::Vector3i centre = CellOf(q);
  // Distance from q to the lower and upper faces of its own cell, per axis: the lower bound of
  // the distance to any point of a neighbouring cell, which prunes most of the 26 neighbours
  // once the own cell has produced a close point.
  const Eigen::Vector3d to_lower = q - centre.cast<double>() * cell_size_m_;
  const Eigen::Vector3d to_upper = Eigen::Vector3d::Constant(cell_size_m_) - to_lower;
  double best_sq = max_distance_m * max_distance_m;
  bool found = false;
  const auto scan = [&](const Eigen::Vector3i& offset) {
    double bound_sq = 0.0;
    for (int k = 0; k < 3; ++k) {
      if (offset[k] < 0) bound_sq += to_lower[k] * to_lower[k];
      if (offset[k] > 0) bound_sq += to_upper[k] * to_upper[k];
    }
    if (bound_sq > best_sq) return;
    const auto it = cells_.find(Key(centre + offset));
    if (it == cells_.end()) return;
    for (std::uint32_t i = it->second.first; i < it->second.second; ++i) {
      const double d_sq = (points_[i] - q).squaredNorm();
      if (d_sq <= best_sq) {
        best_sq = d_sq;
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
  return found ? std::sqrt(best_sq) : std::numeric_limits<double>::infinity();
}

}  // namespace reefmap
