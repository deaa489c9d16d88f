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

}  // namespace
}  // namespace reefmap
