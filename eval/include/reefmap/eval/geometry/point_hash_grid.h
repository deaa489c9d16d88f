#pragma once
// Static uniform hash grid over a point set for "nearest point within r" queries, r no larger than
// the distance given at construction. The points may be discs (centre, unit normal, radius:
// surfels, voxel faces); distances are then to the nearest point of a disc.
//
// Each element is entered in every cell that the box of points within the query distance of it
// overlaps (for a disc: the disc's own axis-aligned extent, r·√(1 − n_k²) along axis k, grown by
// the query distance), so a query reads the one cell it falls in. The cell size follows the
// elements, not the largest of them: one 25 cm surfel among thousands of 1 cm ones enters many
// cells itself instead of making every query scan the neighbourhood of a 30 cm cell. Hash
// collisions only add candidates (true distances are always computed), never wrong answers.
//
// Two such grids are kept: one for a quarter of the query distance and one for all of it. Most
// queries of a scored map lie within millimetres of it, and the fine grid's cells hold far fewer
// candidates; a query it does not answer goes on to the coarse one. Every element within the fine
// distance of q is in q's fine cell, so an answer found there is the answer.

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
  // Points, for queries up to `max_query_distance_m` (≥ 0).
  PointHashGrid(const std::vector<Eigen::Vector3d>& points, double max_query_distance_m);
  // Discs: one normal (zero = a ball) and radius (≥ 0, 0 = a point) per centre.
  PointHashGrid(const std::vector<Eigen::Vector3d>& centres,
                const std::vector<Eigen::Vector3d>& normals, const std::vector<double>& radii,
                double max_query_distance_m);

  // Distance from q to its nearest point (or disc) if that is ≤ max_distance_m (at most the
  // construction's query distance), else infinity. With `index`, the input index of that point
  // (unchanged when none is that close); among discs at the same distance (q inside several),
  // the one with the nearest centre, then the lowest index.
  double NearestDistance(const Eigen::Vector3d& q, double max_distance_m,
                         std::size_t* index = nullptr) const;

  // Of the grid for the whole query distance.
  double cell_size_m() const { return levels_.back().cell_size_m; }
  double max_query_distance_m() const { return max_query_distance_m_; }
  std::size_t size() const { return points_.size(); }
  // Cell entries of the grid for the whole query distance (an element counts once per cell).
  std::size_t num_entries() const { return levels_.back().entries.size(); }

 private:
  // The elements within query_distance_m of any point of a cell, by cell.
  struct Level {
    double query_distance_m = 0.0;
    double cell_size_m = 1.0;
    std::vector<std::uint32_t> entries;     // element indices by cell, ascending within a cell
    std::vector<std::uint32_t> slot_begin;  // a cell's entries: [slot_begin[s], slot_begin[s + 1])
    std::unordered_map<std::uint64_t, std::uint32_t> slot_of;  // cell key -> slot s
  };
  // `extent`: each element's own half extent per axis.
  void BuildLevel(double query_distance_m, const std::vector<Eigen::Vector3d>& extent,
                  double median_radius, Level* level) const;
  // The nearest element within max_distance_m among q's candidates in `level`.
  bool Scan(const Level& level, const Eigen::Vector3d& q, double max_distance_m, double* d_sq,
            std::uint32_t* nearest, bool want_index) const;

  double max_query_distance_m_;
  std::vector<Eigen::Vector3d> points_;   // input order
  std::vector<Eigen::Vector3d> normals_;  // discs only
  std::vector<double> radii_;             // discs only
  std::vector<Level> levels_;             // ascending query distance; the last one's is the maximum
};

}  // namespace reefmap
