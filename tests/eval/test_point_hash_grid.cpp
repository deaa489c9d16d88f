#include <cmath>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "reefmap/eval/geometry/point_hash_grid.h"

namespace reefmap {
namespace {

// Against a loop over every point, with points and queries on both sides of the origin (negative
// cell indices) and radii below and at the cell size.
TEST(PointHashGrid, MatchesBruteForceNearestWithinRadius) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  std::vector<Eigen::Vector3d> points(3000);
  for (auto& p : points) p = Eigen::Vector3d(u(rng), u(rng), 0.2 * u(rng));
  const double cell = 0.05;
  const PointHashGrid grid(points, cell);
  int found = 0, missed = 0;
  for (int i = 0; i < 3000; ++i) {
    const Eigen::Vector3d q(1.1 * u(rng), 1.1 * u(rng), 0.4 * u(rng));
    const double radius = (i % 2 == 0) ? cell : 0.02;
    double best = std::numeric_limits<double>::infinity();
    for (const auto& p : points) {
      const double d = (p - q).norm();
      if (d <= radius) best = std::min(best, d);
    }
    const double got = grid.NearestDistance(q, radius);
    if (std::isinf(best)) {
      EXPECT_TRUE(std::isinf(got)) << "query " << i;
      ++missed;
    } else {
      EXPECT_NEAR(got, best, 1e-12) << "query " << i;
      ++found;
    }
  }
  EXPECT_GT(found, 500);   // both outcomes exercised
  EXPECT_GT(missed, 500);
}

}  // namespace
}  // namespace reefmap
