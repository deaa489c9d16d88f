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
  const PointHashGrid grid(centres, normals, radii, radius);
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


// The reference of the grid tests: the nearest element within `radius` by a loop over all of
// them, ties broken by the nearer centre, then the lower index.
struct BruteNearest {
  double distance = std::numeric_limits<double>::infinity();
  std::size_t index = 0;
};
BruteNearest NearestByLoop(const std::vector<Eigen::Vector3d>& centres,
                           const std::vector<Eigen::Vector3d>& normals,
                           const std::vector<double>& radii, const Eigen::Vector3d& q,
                           double radius) {
  BruteNearest best;
  double best_centre = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < centres.size(); ++k) {
    const double d = DistanceToDisc(q, centres[k], normals[k], radii[k]);
    const double centre = (centres[k] - q).norm();
    if (d > radius) continue;
    if (d < best.distance || (d == best.distance && centre < best_centre)) {
      best.distance = d;
      best.index = k;
      best_centre = centre;
    }
  }
  return best;
}

// A few discs of 25 cm among thousands of 1 cm ones (a surfel map's extremes), tilted every
// way, and queries of 1 to 5 cm: every answer and index as the loop's. Large discs must be found
// far from their centre (the query lies inside their rim, many cells away).
TEST(PointHashGrid, FewLargeDiscsAmongManySmallMatchBruteForce) {
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  std::vector<Eigen::Vector3d> centres, normals;
  std::vector<double> radii;
  for (int i = 0; i < 4000; ++i) {
    centres.emplace_back(2.0 * u(rng), 2.0 * u(rng), 0.05 * u(rng));
    normals.push_back(Eigen::Vector3d(0.3 * u(rng), 0.3 * u(rng), 1.0).normalized());
    radii.push_back(i % 400 == 0 ? 0.25 : 0.005 + 0.01 * (u(rng) + 0.5));
  }
  // Two large discs standing upright, and a large ball.
  centres.emplace_back(0.3, 0.2, 0.0);
  normals.emplace_back(1.0, 0.0, 0.0);
  radii.push_back(0.25);
  centres.emplace_back(-0.4, 0.1, 0.1);
  normals.push_back(Eigen::Vector3d(1.0, 1.0, 0.2).normalized());
  radii.push_back(0.25);
  centres.emplace_back(0.0, -0.6, 0.0);
  normals.emplace_back(0.0, 0.0, 0.0);
  radii.push_back(0.2);
  const PointHashGrid grid(centres, normals, radii, 0.05);
  EXPECT_LT(grid.cell_size_m(), 0.1);  // set by the small discs, not the largest
  int found = 0, found_far_from_centre = 0;
  for (int i = 0; i < 4000; ++i) {
    const Eigen::Vector3d q(2.2 * u(rng), 2.2 * u(rng), 0.6 * u(rng));
    const double radius = i % 3 == 0 ? 0.05 : (i % 3 == 1 ? 0.02 : 0.01);
    const BruteNearest best = NearestByLoop(centres, normals, radii, q, radius);
    std::size_t index = 99999;
    const double got = grid.NearestDistance(q, radius, &index);
    if (std::isinf(best.distance)) {
      ASSERT_TRUE(std::isinf(got)) << i;
      continue;
    }
    ASSERT_NEAR(got, best.distance, 1e-12) << i;
    ASSERT_EQ(index, best.index) << i;
    ++found;
    if ((centres[index] - q).norm() > 0.1) ++found_far_from_centre;
  }
  EXPECT_GT(found, 300);
  EXPECT_GT(found_far_from_centre, 20);
}

// Only large discs and a tiny query distance: the cell size grows so that the entries stay
// bounded (at most 64 per element on average), and the answers stay exact.
TEST(PointHashGrid, EntriesStayBoundedWhenEveryDiscIsLarge) {
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  std::vector<Eigen::Vector3d> centres(500), normals(500);
  std::vector<double> radii(500, 0.25);
  for (std::size_t i = 0; i < centres.size(); ++i) {
    centres[i] = Eigen::Vector3d(4.0 * u(rng), 4.0 * u(rng), 4.0 * u(rng));
    normals[i] = i % 5 == 0 ? Eigen::Vector3d::Zero()
                            : Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized();
  }
  const PointHashGrid grid(centres, normals, radii, 0.001);
  EXPECT_LE(grid.num_entries(), 64u * centres.size() + 4096u);
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Vector3d q(4.0 * u(rng), 4.0 * u(rng), 4.0 * u(rng));
    const Eigen::Vector3d near_disc = centres[i % centres.size()] + 0.2 * Eigen::Vector3d(u(rng), u(rng), u(rng));
    for (const Eigen::Vector3d& p : {q, near_disc}) {
      const BruteNearest best = NearestByLoop(centres, normals, radii, p, 0.001);
      std::size_t index = 99999;
      const double got = grid.NearestDistance(p, 0.001, &index);
      if (std::isinf(best.distance)) {
        ASSERT_TRUE(std::isinf(got)) << i;
      } else {
        ASSERT_NEAR(got, best.distance, 1e-12) << i;
        ASSERT_EQ(index, best.index) << i;
      }
    }
  }
}

// Identical discs (a map that stores an element twice): the lowest index answers, wherever the
// query falls.
TEST(PointHashGrid, IdenticalDiscsAnswerWithTheLowestIndex) {
  std::vector<Eigen::Vector3d> centres, normals;
  std::vector<double> radii;
  for (int copy = 0; copy < 3; ++copy) {
    for (int i = 0; i < 10; ++i) {
      centres.emplace_back(0.1 * i, 0.0, 0.0);
      normals.emplace_back(0.0, 0.0, 1.0);
      radii.push_back(0.04);
    }
  }
  const PointHashGrid grid(centres, normals, radii, 0.02);
  for (int i = 0; i < 10; ++i) {
    for (const double dx : {-0.05, -0.01, 0.0, 0.03, 0.055}) {
      std::size_t index = 99999;
      const double got = grid.NearestDistance({0.1 * i + dx, 0.01, 0.005}, 0.02, &index);
      const BruteNearest best =
          NearestByLoop(centres, normals, radii, {0.1 * i + dx, 0.01, 0.005}, 0.02);
      ASSERT_FALSE(std::isinf(got));
      EXPECT_EQ(index, best.index);
      EXPECT_LT(index, 10u);
    }
  }
}

}  // namespace
}  // namespace reefmap
