#include <random>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "reefmap/core/baselines/internal/octomap_scan_insertion.h"
#include "reefmap/core/parallelism.h"

namespace reefmap {
namespace {

// A scan of points around `origin`: a noisy wall at 2–5 m, some points in one voxel (the
// discretised update keeps one ray for them), some beyond the 4 m range used below.
octomap::Pointcloud Scan(const octomap::point3d& origin, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> angle(-0.6f, 0.6f), range(2.0f, 5.0f), jitter(-0.01f, 0.01f);
  octomap::Pointcloud scan;
  for (int i = 0; i < 2000; ++i) {
    const float a = angle(rng), b = angle(rng), r = range(rng);
    scan.push_back(origin + octomap::point3d(r, r * a, r * b));
  }
  const octomap::point3d cluster = origin + octomap::point3d(2.5f, 0.1f, -0.2f);
  for (int i = 0; i < 50; ++i) scan.push_back(cluster + octomap::point3d(jitter(rng), jitter(rng), 0));
  return scan;
}

// The .ot stream holds every node of the tree with its log-odds: equal streams are equal trees.
std::string Serialised(const octomap::OcTree& tree) {
  std::ostringstream out;
  tree.write(out);
  return out.str();
}

// octomap's own insertPointCloud (its OpenMP path) is the reference: InsertScan must build the
// same tree, node for node, over several scans from different origins, with and without
// discretisation and range limit.
TEST(OctoMapScanInsertion, BuildsTheTreeOctomapsInsertPointCloudBuilds) {
  for (bool discretize : {true, false}) {
    for (double max_range : {4.0, -1.0}) {
      octomap::OcTree expected(0.05), actual(0.05);
      for (unsigned s = 0; s < 3; ++s) {
        const octomap::point3d origin(0.3f * s, -0.2f * s, 0.1f * s);
        const octomap::Pointcloud scan = Scan(origin, 7 + s);
        expected.insertPointCloud(scan, origin, max_range, /*lazy_eval=*/false, discretize);
        octomap_internal::InsertScan(&actual, scan, origin, max_range, discretize);
      }
      ASSERT_GT(expected.getNumLeafNodes(), 1000u);  // the scans reach most of the volume
      EXPECT_EQ(actual.getNumLeafNodes(), expected.getNumLeafNodes())
          << "discretize " << discretize << ", max range " << max_range;
      EXPECT_TRUE(Serialised(actual) == Serialised(expected))
          << "discretize " << discretize << ", max range " << max_range;
    }
  }
}

// The cell sets are merged in chunk order: one thread and two give the same tree.
TEST(OctoMapScanInsertion, SameTreeOnOneThreadAndTwo) {
  std::string trees[2];
  for (int threads : {1, 2}) {
    ConfigureParallelismForThisThread(threads);
    octomap::OcTree tree(0.05);
    for (unsigned s = 0; s < 3; ++s) {
      const octomap::point3d origin(0.0f, 0.1f * s, 0.0f);
      octomap_internal::InsertScan(&tree, Scan(origin, 30 + s), origin, 4.0, true);
    }
    trees[threads - 1] = Serialised(tree);
  }
  ConfigureParallelismForThisThread(0);
  EXPECT_TRUE(trees[0] == trees[1]);
}

}  // namespace
}  // namespace reefmap
