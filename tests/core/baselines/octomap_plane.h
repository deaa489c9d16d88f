#pragma once
// An OctoMapMapper of the tilted plane scene (plane_scene.h) and the occupied voxels of a tree,
// shared by the mapper's tests and the .ot/.bt file tests (tests/datasets/map_io).

#include <set>
#include <tuple>

#include <gtest/gtest.h>

#include "core/baselines/plane_scene.h"
#include "reefmap/core/baselines/octomap_mapper.h"
#include "support/fixtures.h"

namespace reefmap::testing {

using KeyTuple = std::tuple<int, int, int>;

inline OctoMapMapperOptions PlaneOptions() {
  OctoMapMapperOptions o;
  o.resolution_m = 0.05;
  return o;
}

inline OctoMapMapper PlaneMap(int frames = 4) {
  const PinholeCamera camera = PlaneCamera();
  OctoMapMapper mapper(camera, TwoClasses(), PlaneOptions());
  for (int i = 0; i < frames; ++i) {
    const IntegrateResult r = mapper.Integrate(PlaneFrame(camera, i));
    EXPECT_TRUE(r.status.ok()) << r.status.message();
  }
  return mapper;
}

// Keys of the occupied full-resolution voxels (pruned leaves expanded).
inline std::set<KeyTuple> OccupiedKeys(const octomap::OcTree& tree) {
  std::set<KeyTuple> keys;
  const unsigned depth = tree.getTreeDepth();
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    if (!tree.isNodeOccupied(*it)) continue;
    const unsigned shift = depth - it.getDepth();
    const octomap::OcTreeKey k = it.getKey();
    const int n = 1 << shift;
    for (int z = 0; z < n; ++z)
      for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x)
          keys.emplace(((k[0] >> shift) << shift) + x, ((k[1] >> shift) << shift) + y,
                       ((k[2] >> shift) << shift) + z);
  }
  return keys;
}

}  // namespace reefmap::testing
