#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "reefmap/eval/geometry/mesh_cloud.h"
#include "support/expect_error.h"

namespace reefmap {
namespace {

// A unit square as two triangles: vertices 0 and 2 touch both (area 1/3 · 1/2 · 2), 1 and 3 one.
MapMesh UnitSquareMesh() {
  MapMesh mesh;
  mesh.vertices_W = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  mesh.triangles = {{0, 1, 2}, {0, 2, 3}};
  mesh.vertex_labels = {1, 1, 2, 2};
  return mesh;
}

TEST(MapCloudFromMesh, VerticesCarryAThirdOfTheirTrianglesArea) {
  const MapCloud cloud = MapCloudFromMesh(UnitSquareMesh());
  ASSERT_EQ(cloud.elements.size(), 4u);
  EXPECT_FLOAT_EQ(cloud.elements[0].area_m2, 1.0f / 3.0f);
  EXPECT_FLOAT_EQ(cloud.elements[1].area_m2, 1.0f / 6.0f);
  float total = 0.0f;
  for (const MapElement& e : cloud.elements) total += e.area_m2;
  EXPECT_FLOAT_EQ(total, 1.0f);
  EXPECT_TRUE(cloud.elements[3].n_W.isApprox(Eigen::Vector3f::UnitZ()));
  EXPECT_EQ(cloud.elements[2].label, 2);
}

TEST(MapCloudFromMesh, BadIndicesAndArraySizesAreInputErrors) {
  MapMesh mesh = UnitSquareMesh();
  mesh.triangles.push_back({0, 1, 9});
  testing::ExpectInputError([&] { MapCloudFromMesh(mesh); }, {"triangle 2", "out of range"});
  mesh = UnitSquareMesh();
  mesh.vertex_labels.pop_back();
  testing::ExpectInputError([&] { MapCloudFromMesh(mesh); }, {"vertex_labels", "3 entries"});
}

// A 2 m × 1 m rectangle in z = 0 as two triangles split along its diagonal (0,0)-(2,1), wound
// counter-clockwise seen from +z.
MapMesh Rectangle() {
  MapMesh mesh;
  mesh.vertices_W = {{0, 0, 0}, {2, 0, 0}, {2, 1, 0}, {0, 1, 0}};
  mesh.triangles = {{0, 1, 2}, {0, 2, 3}};
  return mesh;
}

TEST(SampleMeshSurface, SamplesStandForEqualAreasSpreadUniformly) {
  SurfaceSamplingOptions options;
  options.density_per_m2 = 1e4;
  const MeshSurfaceCloud s = SampleMeshSurface(Rectangle(), {}, options, 7);
  EXPECT_DOUBLE_EQ(s.area_m2, 2.0);
  const std::size_t n = s.cloud.elements.size();
  // ⌊A·ρ + u⌋ per triangle: within one sample of A·ρ for each of the two triangles.
  EXPECT_LE(std::abs(static_cast<double>(n) - 2e4), 2.0);
  ASSERT_EQ(s.triangle.size(), n);
  std::size_t left = 0, below_diagonal = 0;
  double area = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const MapElement& e = s.cloud.elements[i];
    ASSERT_TRUE(e.p_W.z() == 0.0f && e.p_W.x() >= 0 && e.p_W.x() <= 2 && e.p_W.y() >= 0 && e.p_W.y() <= 1);
    EXPECT_EQ(e.n_W, Eigen::Vector3f::UnitZ());
    EXPECT_FLOAT_EQ(e.area_m2, 1e-4f);
    EXPECT_FLOAT_EQ(e.radius_m, static_cast<float>(std::sqrt(1e-4 / M_PI)));
    EXPECT_EQ(e.label, kUnknownClassId);
    area += e.area_m2;
    left += e.p_W.x() < 1.0f;
    // Triangle 0 holds the points below the diagonal y = x / 2.
    below_diagonal += e.p_W.y() < 0.5f * e.p_W.x();
    EXPECT_EQ(s.triangle[i], e.p_W.y() < 0.5f * e.p_W.x() ? 0u : 1u);
  }
  EXPECT_NEAR(area, 2.0, 2e-4);
  // Uniform over the area: half left of x = 1, half below the diagonal (4 standard deviations).
  const double sigma = std::sqrt(0.25 / n);
  EXPECT_NEAR(static_cast<double>(left) / n, 0.5, 4 * sigma);
  EXPECT_NEAR(static_cast<double>(below_diagonal) / n, 0.5, 4 * sigma);

  // Deterministic for a seed, different for another.
  const MeshSurfaceCloud again = SampleMeshSurface(Rectangle(), {}, options, 7);
  ASSERT_EQ(again.cloud.elements.size(), n);
  EXPECT_EQ(again.cloud.elements[100].p_W, s.cloud.elements[100].p_W);
  EXPECT_NE(SampleMeshSurface(Rectangle(), {}, options, 8).cloud.elements[100].p_W,
            s.cloud.elements[100].p_W);
  // The density is lowered to fit max_samples.
  options.max_samples = 100;
  const MeshSurfaceCloud capped = SampleMeshSurface(Rectangle(), {}, options, 7);
  EXPECT_DOUBLE_EQ(capped.density_per_m2, 50.0);
  EXPECT_LE(std::abs(static_cast<double>(capped.cloud.elements.size()) - 100.0), 2.0);
}

TEST(SampleMeshSurface, LabelsPerFaceOrFromTheNearestCorner) {
  SurfaceSamplingOptions options;
  options.density_per_m2 = 2e3;
  const MeshSurfaceCloud faces = SampleMeshSurface(Rectangle(), {3, 4}, options, 1);
  for (std::size_t i = 0; i < faces.cloud.elements.size(); ++i) {
    EXPECT_EQ(faces.cloud.elements[i].label, faces.triangle[i] == 0 ? 3 : 4);
    EXPECT_EQ(faces.cloud.elements[i].confidence, 1.0f);
  }
  MapMesh mesh = Rectangle();
  mesh.vertex_labels = {10, 11, 12, 13};
  const MeshSurfaceCloud corners = SampleMeshSurface(mesh, {}, options, 1);
  ASSERT_GT(corners.cloud.elements.size(), 1000u);
  for (std::size_t i = 0; i < corners.cloud.elements.size(); ++i) {
    // Barycentric weights by sub-triangle areas (the weight of a corner is the area of the
    // triangle the point forms with the other two corners).
    const Eigen::Vector3i& t = mesh.triangles[corners.triangle[i]];
    const Eigen::Vector2d p = corners.cloud.elements[i].p_W.head<2>().cast<double>();
    const auto area2 = [](Eigen::Vector2d a, Eigen::Vector2d b, Eigen::Vector2d c) {
      return std::abs((b - a).x() * (c - a).y() - (b - a).y() * (c - a).x());
    };
    Eigen::Vector2d v[3];
    for (int k = 0; k < 3; ++k) v[k] = mesh.vertices_W[t[k]].head<2>().cast<double>();
    const double w[3] = {area2(p, v[1], v[2]), area2(p, v[0], v[2]), area2(p, v[0], v[1])};
    const int nearest = static_cast<int>(std::max_element(w, w + 3) - w);
    EXPECT_EQ(corners.cloud.elements[i].label, mesh.vertex_labels[t[nearest]]);
  }
  testing::ExpectInputError([&] { SampleMeshSurface(Rectangle(), {1}, options, 1); },
                            {"1 triangle labels for 2 triangles"});
}

}  // namespace
}  // namespace reefmap
