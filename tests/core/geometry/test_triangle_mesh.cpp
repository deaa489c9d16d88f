#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "reefmap/core/geometry/triangle_mesh.h"

namespace reefmap {
namespace {

// Right triangle with legs 2 (x) and 3 (y): area 3, normal +z.
TriangleMesh OneTriangle(std::uint16_t class_id) {
  TriangleMesh m;
  m.vertices = {{0, 0, 0}, {2, 0, 0}, {0, 3, 0}};
  m.AddTriangle({0, 1, 2}, class_id, 4, {10, 20, 30});
  return m;
}

TEST(TriangleMesh, AreasNormalsAndClassAreas) {
  TriangleMesh m = OneTriangle(1);
  EXPECT_FLOAT_EQ(m.TriangleArea(0), 3.0f);
  EXPECT_TRUE(m.FaceNormal(0).isApprox(Eigen::Vector3f::UnitZ()));
  EXPECT_TRUE(m.FaceNormalScaled(0).isApprox(Eigen::Vector3f(0, 0, 6)));
  m.Append(OneTriangle(2), SE3d(Eigen::Translation3d(0, 0, 1)));
  m.Append(OneTriangle(2));
  EXPECT_DOUBLE_EQ(m.ClassArea(1), 3.0);
  EXPECT_DOUBLE_EQ(m.ClassArea(2), 6.0);
  EXPECT_DOUBLE_EQ(m.ClassArea(7), 0.0);
  EXPECT_EQ(m.TriangleAreas().size(), 3u);
}

TEST(TriangleMesh, AppendTransformsVerticesAndOffsetsIndices) {
  TriangleMesh m = OneTriangle(1);
  SE3d T = SE3d::Identity();
  T.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(10, 0, 0);
  m.Append(OneTriangle(2), T);
  ASSERT_EQ(m.num_vertices(), 6u);
  EXPECT_EQ(m.triangles[1], Eigen::Vector3i(3, 4, 5));
  EXPECT_TRUE(m.vertices[4].isApprox(Eigen::Vector3f(10, 2, 0)));  // (2,0,0) rotated by 90°
  EXPECT_EQ(m.class_ids[1], 2);
  EXPECT_EQ(m.instance_ids[1], 4);
  EXPECT_TRUE(m.FaceNormal(1).isApprox(Eigen::Vector3f::UnitZ()));  // rotation keeps winding
  const Eigen::AlignedBox3f box = m.BoundingBox();
  EXPECT_TRUE(box.min().isApprox(Eigen::Vector3f(0, 0, 0)));
  EXPECT_TRUE(box.max().isApprox(Eigen::Vector3f(10, 3, 0)));
  EXPECT_TRUE(m.Validate().ok());
}

TEST(TriangleMesh, ValidateNamesTheProblem) {
  TriangleMesh m = OneTriangle(1);
  m.class_ids.push_back(3);
  EXPECT_NE(m.Validate().message().find("one entry per triangle"), std::string::npos);
  m = OneTriangle(1);
  m.triangles[0] = Eigen::Vector3i(0, 1, 3);
  EXPECT_NE(m.Validate().message().find("triangle 0"), std::string::npos);
  m = OneTriangle(1);
  m.vertices[2].x() = std::numeric_limits<float>::quiet_NaN();
  EXPECT_NE(m.Validate().message().find("vertex 2"), std::string::npos);
  m = OneTriangle(1);
  m.SetAttributes(9, 0, {1, 2, 3});
  EXPECT_EQ(m.class_ids[0], 9);
  EXPECT_EQ(m.colors[0], (Rgb8{1, 2, 3}));
}

}  // namespace
}  // namespace reefmap
