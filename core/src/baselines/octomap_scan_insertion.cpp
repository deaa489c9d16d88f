#include "reefmap/core/baselines/internal/octomap_scan_insertion.h"

#include <algorithm>
#include <iterator>
#include <vector>

#include "reefmap/core/parallelism.h"

namespace reefmap::octomap_internal {
namespace {

// Points per task, and per block of tasks whose cell sets are merged before the next block
// starts (bounds the memory of the per-task sets).
constexpr int kPointsPerTask = 1024;
constexpr int kPointsPerBlock = 16 * kPointsPerTask;

struct CellSets {
  octomap::KeySet free_cells;
  octomap::KeySet occupied_cells;
};

}  // namespace

void InsertScan(octomap::OcTree* tree, const octomap::Pointcloud& scan,
                const octomap::point3d& origin, double max_range_m, bool discretize) {
  const octomap::Pointcloud* points = &scan;
  octomap::Pointcloud discrete;
  if (discretize) {
    octomap::KeySet endpoints;
    discrete.reserve(scan.size());
    for (std::size_t i = 0; i < scan.size(); ++i) {
      const octomap::OcTreeKey key = tree->coordToKey(scan[i]);
      if (endpoints.insert(key).second) discrete.push_back(tree->keyToCoord(key));
    }
    points = &discrete;
  }

  const octomap::OcTree& reader = *tree;
  const int n = static_cast<int>(points->size());
  CellSets cells;
  // The cells of points [first, last) into `out`.
  const auto trace = [&](int first, int last, octomap::KeyRay* ray, CellSets* out) {
    for (int i = first; i < last; ++i) {
      const octomap::point3d& p = (*points)[i];
      if (max_range_m < 0.0 || (p - origin).norm() <= max_range_m) {
        if (reader.computeRayKeys(origin, p, *ray)) out->free_cells.insert(ray->begin(), ray->end());
        octomap::OcTreeKey key;
        if (reader.coordToKeyChecked(p, key)) out->occupied_cells.insert(key);
      } else {
        const octomap::point3d cut = origin + (p - origin).normalized() * float(max_range_m);
        if (reader.computeRayKeys(origin, cut, *ray)) out->free_cells.insert(ray->begin(), ray->end());
      }
    }
  };
  if (MaxThreadsForThisThread() == 1) {
    // On one thread every ray goes straight into the scan's sets, as in octomap's own update;
    // per-task sets merged afterwards would insert every cell twice.
    thread_local octomap::KeyRay ray;
    trace(0, n, &ray, &cells);
  } else {
    std::vector<CellSets> task_cells;
    for (int block = 0; block < n; block += kPointsPerBlock) {
      const int block_end = std::min(n, block + kPointsPerBlock);
      const int tasks = (block_end - block + kPointsPerTask - 1) / kPointsPerTask;
      task_cells.clear();
      task_cells.resize(tasks);
      ParallelFor(0, tasks, 1, 0, [&](int t) {
        // Scratch only (a KeyRay allocates room for 100000 keys): the result does not depend
        // on which thread runs the task.
        thread_local octomap::KeyRay ray;
        trace(block + t * kPointsPerTask,
              std::min(block_end, block + (t + 1) * kPointsPerTask), &ray, &task_cells[t]);
      });
      for (const CellSets& t : task_cells) {
        cells.free_cells.insert(t.free_cells.begin(), t.free_cells.end());
        cells.occupied_cells.insert(t.occupied_cells.begin(), t.occupied_cells.end());
      }
    }
  }
  for (auto it = cells.free_cells.begin(); it != cells.free_cells.end();) {
    it = cells.occupied_cells.count(*it) != 0 ? cells.free_cells.erase(it) : std::next(it);
  }
  for (const octomap::OcTreeKey& key : cells.free_cells) tree->updateNode(key, false, false);
  for (const octomap::OcTreeKey& key : cells.occupied_cells) tree->updateNode(key, true, false);
}

}  // namespace reefmap::octomap_internal
