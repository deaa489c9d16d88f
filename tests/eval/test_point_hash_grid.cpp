#include <cmath>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include <Eigen/Geometry>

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

// DistanceToDisc against a dense sampling of the disc (the distance to the nearest sample
// converges to the exact one from above).
TEST(PointHashGrid, DiscDistanceMatchesASampledDisc) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::Vector3d c(n(rng), n(rng), n(rng));
    const Eigen::Vector3d normal = Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized();
    const double r = 0.05 + 0.1 * std::abs(n(rng));
    const Eigen::Vector3d q = c + 0.2 * Eigen::Vector3d(n(rng), n(rng), n(rng));
    const Eigen::Vector3d a = normal.unitOrthogonal(), b = normal.cross(a);
    double sampled = std::numeric_limits<double>::infinity();
    for (int i = 0; i <= 200; ++i) {
      for (int k = 0; k < 360; ++k) {
        const double rho = r * i / 200.0, phi = k * M_PI / 180.0;
        const Eigen::Vector3d p = c + rho * (std::cos(phi) * a + std::sin(phi) * b);
        sampled = std::min(sampled, (p - q).norm());
      }
    }
    const double exact = DistanceToDisc(q, c, normal, r);
    EXPECT_LE(exact, sampled + 1e-12);
    EXPECT_NEAR(exact, sampled, 2e-3 * r);
  }
  // No normal: a ball; no radius: the centre point.
  EXPECT_DOUBLE_EQ(DistanceToDisc({1, 2, 2}, {0, 0, 0}, {0, 0, 0}, 0.5), 2.5);
  EXPECT_DOUBLE_EQ(DistanceToDisc({0.1, 0, 0}, {0, 0, 0}, {0, 0, 0}, 0.5), 0.0);
  EXPECT_DOUBLE_EQ(DistanceToDisc({1, 2, 2}, {0, 0, 0}, {0, 0, 1}, 0.0), 3.0);
}

// Discs of random radii against a loop over every disc, with the nearest disc's index.
TEST(PointHashGrid, DiscGridMatchesBruteForce) {
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  std::vector<Eigen::Vector3d> centres(2000), normals(2000);
  std::vector<double> radii(2000);
  for (std::size_t i = 0; i < centres.size(); ++i) {
    centres[i] = Eigen::Vector3d(u(rng), u(rng), 0.1 * u(rng));
    normals[i] = i % 7 == 0 ? Eigen::Vector3d::Zero()
                            : Eigen::Vector3d(u(rng), u(rng), 1.0).normalized();
    radii[i] = 0.04 * (u(rng) + 0.5);
  }
  const double radius = 0.02;
  const PointHashGrid grid(centres, normals, radii, radius + 0.04);
  int found = 0;
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Vector3d q(1.1 * u(rng), 1.1 * u(rng), 0.3 * u(rng));
    double best = std::numeric_limits<double>::infinity();
    std::size_t best_index = 0;
    for (std::size_t k = 0; k < centres.size(); ++k) {
      const double d = DistanceToDisc(q, centres[k], normals[k], radii[k]);
      const bool tie_nearer_centre =
          d == best && (centres[k] - q).norm() < (centres[best_index] - q).norm();
      if (d <= radius && (d < best || tie_nearer_centre)) {
        best = d;
        best_index = k;
      }
    }
    std::size_t index = 99999;
    const double got = grid.NearestDistance(q, radius, &index);
    if (std::isinf(best)) {
      ASSERT_TRUE(std::isinf(got)) << i;
      ASSERT_EQ(index, 99999u);
    } else {
      ASSERT_NEAR(got, best, 1e-12) << i;
      ASSERT_EQ(index, best_index) << i;
      ++found;
    }
  }
  EXPECT_GT(found, 300);
}

}  // namespace
}  // namespace reefmap
