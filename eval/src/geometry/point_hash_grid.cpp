#include "reefmap/eval/geometry/point_hash_grid.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <stdexcept>

namespace reefmap {
namespace {

// Cell index of coordinate x / cell, clamped far outside any map so that the cast is defined.
std::int64_t CellIndex(double x_over_cell) {
  constexpr double kLimit = 1e15;
  return static_cast<std::int64_t>(std::floor(std::clamp(x_over_cell, -kLimit, kLimit)));
}

// 21 bits per axis (±1M cells); farther cells wrap around and merely share a bucket.
std::uint64_t CellKey(std::int64_t x, std::int64_t y, std::int64_t z) {
  const auto bits = [](std::int64_t v) { return static_cast<std::uint64_t>(v) & 0x1FFFFFu; };
  return bits(x) | (bits(y) << 21) | (bits(z) << 42);
}

// The cells [lo, hi] (inclusive, per axis) that the box of points within `reach` of element i
// overlaps.
struct CellRange {
  std::int64_t lo[3], hi[3];
  std::int64_t Count() const { return (hi[0] - lo[0] + 1) * (hi[1] - lo[1] + 1) * (hi[2] - lo[2] + 1); }
};

}  // namespace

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

PointHashGrid::PointHashGrid(const std::vector<Eigen::Vector3d>& points,
                             double max_query_distance_m)
    : PointHashGrid(points, {}, {}, max_query_distance_m) {}

PointHashGrid::PointHashGrid(const std::vector<Eigen::Vector3d>& centres,
                             const std::vector<Eigen::Vector3d>& normals,
                             const std::vector<double>& radii, double max_query_distance_m)
    : max_query_distance_m_(max_query_distance_m), points_(centres) {
  assert(max_query_distance_m >= 0.0);
  assert(normals.size() == radii.size() && (normals.empty() || normals.size() == centres.size()));
  if (centres.size() >= std::numeric_limits<std::uint32_t>::max()) {
    throw std::length_error("PointHashGrid: more than 2^32 - 1 elements");
  }
  if (!normals.empty()) {
    normals_ = normals;
    radii_ = radii;
  }
  const bool discs = !normals_.empty();
  const std::size_t n = points_.size();
  // Each element's own half extent per axis (a disc's or a ball's; 0 for a point), and the
  // median radius, shared by both grids.
  std::vector<Eigen::Vector3d> extent(n, Eigen::Vector3d::Zero());
  double median_radius = 0.0;
  if (discs && n > 0) {
    for (std::size_t i = 0; i < n; ++i) {
      if (!(radii_[i] > 0.0)) continue;
      const Eigen::Vector3d& nrm = normals_[i];
      for (int k = 0; k < 3; ++k) {
        // A unit vector in the disc's plane has |u_k| ≤ √(1 − n_k²); a ball reaches r.
        extent[i][k] = nrm.squaredNorm() == 0.0
                           ? radii_[i]
                           : radii_[i] * std::sqrt(std::max(0.0, 1.0 - nrm[k] * nrm[k]));
      }
    }
    std::vector<double> sorted(radii_);
    std::nth_element(sorted.begin(), sorted.begin() + n / 2, sorted.end());
    median_radius = sorted[n / 2];
  }
  if (max_query_distance_m_ > 0.0) {
    levels_.emplace_back();
    BuildLevel(0.25 * max_query_distance_m_, extent, median_radius, &levels_.back());
  }
  levels_.emplace_back();
  BuildLevel(max_query_distance_m_, extent, median_radius, &levels_.back());
}

void PointHashGrid::BuildLevel(double query_distance_m, const std::vector<Eigen::Vector3d>& extent,
                               double median_radius, Level* level) const {
  level->query_distance_m = query_distance_m;
  const std::size_t n = points_.size();
  // Half extent per axis of the points within the query distance of element i: its own grown by
  // the distance, and by a margin that covers the rounding of c ± h.
  std::vector<Eigen::Vector3d> reach(n);
  for (std::size_t i = 0; i < n; ++i) {
    for (int k = 0; k < 3; ++k) {
      reach[i][k] = extent[i][k] + query_distance_m + 1e-9 + 1e-12 * std::abs(points_[i][k]);
    }
  }
  const auto range_of = [&](std::size_t i, double cell) {
    CellRange r;
    for (int k = 0; k < 3; ++k) {
      r.lo[k] = CellIndex((points_[i][k] - reach[i][k]) / cell);
      r.hi[k] = CellIndex((points_[i][k] + reach[i][k]) / cell);
    }
    return r;
  };

  // Cell size: the query distance plus the median radius, grown until the elements make at most
  // 64 entries each on average (a few large discs among many small ones enter many cells; many
  // large ones make the cells larger instead).
  double cell = std::max(query_distance_m + median_radius, 1e-3);
  const std::int64_t budget =
      std::min<std::int64_t>(64 * static_cast<std::int64_t>(n) + 4096,
                             std::numeric_limits<std::uint32_t>::max());  // entries index in 32 bits
  for (;;) {
    std::int64_t total = 0;
    for (std::size_t i = 0; i < n && total <= budget; ++i) total += range_of(i, cell).Count();
    if (total <= budget) break;
    cell *= 1.5;
  }
  level->cell_size_m = cell;

  // Counting sort by cell, elements in ascending order: one pass gives every entry its cell's
  // slot and counts the slots, the other places the elements (4 bytes an entry, twice, instead
  // of sorting 16-byte key and element pairs).
  std::unordered_map<std::uint64_t, std::uint32_t> slot_of;
  std::vector<std::uint32_t> slot_count, last_element, entry_slot;
  std::vector<std::size_t> element_first(n + 1, 0);  // element i's entries in entry_slot
  for (std::size_t i = 0; i < n; ++i) {
    const auto element = static_cast<std::uint32_t>(i);
    const CellRange r = range_of(i, cell);
    for (std::int64_t z = r.lo[2]; z <= r.hi[2]; ++z) {
      for (std::int64_t y = r.lo[1]; y <= r.hi[1]; ++y) {
        for (std::int64_t x = r.lo[0]; x <= r.hi[0]; ++x) {
          const auto [it, inserted] = slot_of.try_emplace(
              CellKey(x, y, z), static_cast<std::uint32_t>(slot_count.size()));
          if (inserted) {
            slot_count.push_back(0);
            last_element.push_back(std::numeric_limits<std::uint32_t>::max());
          }
          const std::uint32_t slot = it->second;
          // A wrapped key can name two cells of one element: it enters the slot once.
          if (last_element[slot] == element) continue;
          last_element[slot] = element;
          ++slot_count[slot];
          entry_slot.push_back(slot);
        }
      }
    }
    element_first[i + 1] = entry_slot.size();
  }
  level->slot_begin.assign(slot_count.size() + 1, 0);
  for (std::size_t s = 0; s < slot_count.size(); ++s) {
    level->slot_begin[s + 1] = level->slot_begin[s] + slot_count[s];
  }
  level->entries.resize(entry_slot.size());
  std::vector<std::uint32_t> fill(level->slot_begin.begin(), level->slot_begin.end() - 1);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t e = element_first[i]; e < element_first[i + 1]; ++e) {
      level->entries[fill[entry_slot[e]]++] = static_cast<std::uint32_t>(i);
    }
  }
  level->slot_of = std::move(slot_of);
}

bool PointHashGrid::Scan(const Level& level, const Eigen::Vector3d& q, double max_distance_m,
                         double* d_sq_out, std::uint32_t* nearest, bool want_index) const {
  const double cell = level.cell_size_m;
  const auto it = level.slot_of.find(
      CellKey(CellIndex(q.x() / cell), CellIndex(q.y() / cell), CellIndex(q.z() / cell)));
  if (it == level.slot_of.end()) return false;
  const std::uint32_t first = level.slot_begin[it->second], last = level.slot_begin[it->second + 1];
  const bool discs = !normals_.empty();
  double best_sq = max_distance_m * max_distance_m;
  double best_centre_sq = std::numeric_limits<double>::infinity();  // tie-break between discs
  bool found = false;
  for (std::uint32_t e = first; e < last; ++e) {
    const std::uint32_t i = level.entries[e];
    const double centre_sq = (points_[i] - q).squaredNorm();
    // Once q lies on an element (distance 0), only a nearer centre can still win.
    if (best_sq == 0.0 && !(centre_sq < best_centre_sq)) continue;
    double d_sq = centre_sq;
    if (discs) {
      // No point of the disc is nearer than |q − c| − r.
      const double lower = std::sqrt(centre_sq) - radii_[i];
      if (radii_[i] > 0.0 && lower > 0.0 && lower * lower > best_sq) continue;
      const double d = DistanceToDisc(q, points_[i], normals_[i], radii_[i]);
      d_sq = d * d;
    }
    // Overlapping discs all contain q at distance 0: the nearest centre decides among them, and
    // the lowest index among equals (entries ascend, so the first one found).
    if (d_sq < best_sq || (d_sq == best_sq && centre_sq < best_centre_sq)) {
      best_sq = d_sq;
      best_centre_sq = centre_sq;
      *nearest = i;
      found = true;
      // Without an index to report, no later element can change the distance 0.
      if (best_sq == 0.0 && !want_index) break;
    }
  }
  *d_sq_out = best_sq;
  return found;
}

double PointHashGrid::NearestDistance(const Eigen::Vector3d& q, double max_distance_m,
                                     std::size_t* index) const {
  assert(max_distance_m <= max_query_distance_m_ * (1.0 + 1e-12));
  for (const Level& level : levels_) {
    const bool last = &level == &levels_.back() || level.query_distance_m >= max_distance_m;
    double d_sq = 0.0;
    std::uint32_t nearest = 0;
    if (Scan(level, q, last ? max_distance_m : level.query_distance_m, &d_sq, &nearest,
             index != nullptr)) {
      if (index) *index = nearest;
      return std::sqrt(d_sq);
    }
    if (last) break;
  }
  return std::numeric_limits<double>::infinity();
}

}  // namespace reefmap
