#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "eval_test_util.h"
#include "reefmap/eval/geometry/closest_point_triangle.h"
#include "reefmap/eval/geometry/mesh_distance.h"

namespace reefmap {
namespace {

using Eigen::Vector3d;

Vector3d ClosestOnSegment(const Vector3d& p, const Vector3d& a, const Vector3d& b) {
  const Vector3d d = b - a;
  const double t = std::clamp((p - a).dot(d) / d.squaredNorm(), 0.0, 1.0);
  return a + t * d;
}

// Reference: the plane projection when it falls inside the triangle, else the closest of the
// three edge points; the region it came from is reported for coverage.
enum class Region { kFace, kEdge, kVertex };
double ReferenceDistance(const Vector3d& p, const Vector3d& a, const Vector3d& b,
                         const Vector3d& c, Region* region) {
  const Vector3d n = (b - a).cross(c - a).normalized();
  const Vector3d q = p - n.dot(p - a) * n;
  const auto inside = [&](const Vector3d& u, const Vector3d& v) {
    return (v - u).cross(q - u).dot(n) >= 0.0;
  };
  if (inside(a, b) && inside(b, c) && inside(c, a)) {
    *region = Region::kFace;
    return (q - p).norm();
  }
  double best = 1e300;
  Vector3d best_point = a;
  for (const auto& [u, v] : {std::pair{a, b}, std::pair{b, c}, std::pair{c, a}}) {
    const Vector3d s = ClosestOnSegment(p, u, v);
    if ((s - p).norm() < best) {
      best = (s - p).norm();
      best_point = s;
    }
  }
  const bool at_vertex = (best_point - a).norm() < 1e-12 || (best_point - b).norm() < 1e-12 ||
                         (best_point - c).norm() < 1e-12;
  *region = at_vertex ? Region::kVertex : Region::kEdge;
  return best;
}

TEST(ClosestPointTriangle, MatchesBruteForceReferenceInEveryRegion) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  int counts[3] = {0, 0, 0};
  for (int trial = 0; trial < 20000; ++trial) {
    const Vector3d a(u(rng), u(rng), u(rng)), b(u(rng), u(rng), u(rng)), c(u(rng), u(rng), u(rng));
    if ((b - a).cross(c - a).norm() < 1e-3) continue;  // the reference needs a normal
    const Vector3d p(u(rng), u(rng), u(rng));
    Region region;
    const double expected = ReferenceDistance(p, a, b, c, &region);
    ++counts[static_cast<int>(region)];
    const Vector3d q = ClosestPointOnTriangle(p, a, b, c);
    ASSERT_NEAR((q - p).norm(), expected, 1e-9) << "trial " << trial;
    // The returned point lies on the triangle: its barycentric coordinates are in [0, 1].
    Region unused;
    ASSERT_NEAR(ReferenceDistance(q, a, b, c, &unused), 0.0, 1e-9);
  }
  EXPECT_GT(counts[static_cast<int>(Region::kFace)], 1000);
  EXPECT_GT(counts[static_cast<int>(Region::kEdge)], 1000);
  EXPECT_GT(counts[static_cast<int>(Region::kVertex)], 1000);
}

TEST(ClosestPointTriangle, KnownRegions) {
  const Vector3d a(0, 0, 0), b(1, 0, 0), c(0, 1, 0);
  EXPECT_NEAR(PointTriangleDistance({0.2, 0.2, 0.5}, a, b, c), 0.5, 1e-15);   // face
  EXPECT_NEAR(PointTriangleDistance({0.5, -1.0, 0.0}, a, b, c), 1.0, 1e-15);  // edge ab
  EXPECT_NEAR(PointTriangleDistance({2.0, 0.0, 0.0}, a, b, c), 1.0, 1e-15);   // vertex b
  EXPECT_NEAR(PointTriangleDistance({1.0, 1.0, 0.0}, a, b, c), std::sqrt(0.5), 1e-15);  // edge bc
}

TEST(ClosestPointTriangle, DegenerateTriangleActsAsSegment) {
  const Vector3d a(0, 0, 0), b(1, 0, 0), c(2, 0, 0);
  EXPECT_NEAR(PointTriangleDistance({1.5, 1.0, 0.0}, a, b, c), 1.0, 1e-12);
  EXPECT_NEAR(PointTriangleDistance({3.0, 0.0, 0.0}, a, b, c), 1.0, 1e-12);
}

// A random triangle soup: the Embree query must agree with a loop over every triangle.
TEST(MeshDistanceQuery, MatchesLoopOverAllTriangles) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  TriangleMesh mesh;
  for (int t = 0; t < 300; ++t) {
    const Eigen::Vector3f centre(u(rng), u(rng), u(rng));
    const int base = static_cast<int>(mesh.vertices.size());
    for (int k = 0; k < 3; ++k) {
      mesh.vertices.push_back(centre + 0.1f * Eigen::Vector3f(u(rng), u(rng), u(rng)));
    }
    mesh.AddTriangle({base, base + 1, base + 2}, 0, kNoInstanceId, {0, 0, 0});
  }
  const MeshDistanceQuery query(mesh);
  for (int i = 0; i < 500; ++i) {
    const Vector3d p = 1.5 * Vector3d(u(rng), u(rng), u(rng));
    double best = 1e300;
    for (std::size_t t = 0; t < mesh.num_triangles(); ++t) {
      const auto& tri = mesh.triangles[t];
      best = std::min(best, PointTriangleDistance(p, mesh.vertices[tri[0]].cast<double>(),
                                                  mesh.vertices[tri[1]].cast<double>(),
                                                  mesh.vertices[tri[2]].cast<double>()));
    }
    const ClosestSurfacePoint hit = query.Closest(p);
    ASSERT_TRUE(hit.found);
    ASSERT_NEAR(hit.distance_m, best, 1e-9) << "point " << i;
    ASSERT_NEAR((hit.point - p).norm(), best, 1e-9);
    const auto& tri = mesh.triangles[hit.triangle];
    EXPECT_NEAR(PointTriangleDistance(p, mesh.vertices[tri[0]].cast<double>(),
                                      mesh.vertices[tri[1]].cast<double>(),
                                      mesh.vertices[tri[2]].cast<double>()),
                best, 1e-9);
  }
}

TEST(MeshDistanceQuery, MaxDistanceLimitsTheSearch) {
  TriangleMesh mesh;
  testing::AddSquare(&mesh, 0.0f, 0.0f, 0.0f, 1.0f, 0);
  const MeshDistanceQuery query(mesh);
  EXPECT_FALSE(query.Closest({0.5, 0.5, 0.3}, 0.2).found);
  const ClosestSurfacePoint hit = query.Closest({0.5, 0.5, 0.3}, 0.4);
  ASSERT_TRUE(hit.found);
  EXPECT_NEAR(hit.distance_m, 0.3, 1e-7);
}

TEST(MeshDistanceQuery, EmptyMeshIsAnInputError) {
  EXPECT_THROW(MeshDistanceQuery(TriangleMesh{}), InputError);
}

}  // namespace
}  // namespace reefmap
