#pragma once
// Inserting one depth scan into an octomap::OcTree on reefmap's thread pool.
//
// octomap::OccupancyOcTreeBase::insertPointCloud casts its rays in an OpenMP parallel region of
// the octomap library. Two things go wrong there: an exception inside the region (std::bad_alloc
// when the tree outgrows memory) cannot leave it and ends the process with std::terminate, which
// takes a whole sweep down; and OpenMP's spinning barriers make every frame wait for a thread
// that another process has descheduled, so the OctoMap baseline's frame time depends on the load
// of the machine. InsertScan computes the same update with reefmap's pool (see
// reefmap/core/parallelism.h), where exceptions reach the caller and helpers never wait.

#include <octomap/OcTree.h>

namespace reefmap::octomap_internal {

// The update of tree->insertPointCloud(scan, origin, max_range_m, /*lazy_eval=*/false,
// discretize) without a bounding box, leaf for leaf and node for node: with `discretize`, one
// ray per endpoint voxel (to the voxel's centre, in the order the points come); each ray's
// traversed cells are free and its endpoint cell occupied when the point lies within
// `max_range_m` of the origin (< 0: no limit), otherwise the ray is cut at `max_range_m` and only
// marks free cells; a cell both free and occupied in the scan counts as occupied; every cell is
// updated once. The sets are built in chunk order, so the result does not depend on the thread
// count.
void InsertScan(octomap::OcTree* tree, const octomap::Pointcloud& scan,
                const octomap::point3d& origin, double max_range_m, bool discretize);

}  // namespace reefmap::octomap_internal
