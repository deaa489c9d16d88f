#include "reefmap/core/geometry/triangle_mesh.h"

#include <sstream>

namespace reefmap {

Status TriangleMesh::Validate() const {
  const std::size_t n = triangles.size();
  if (class_ids.size() != n || instance_ids.size() != n || colors.size() != n) {
    std::ostringstream msg;
    msg << "mesh: per-triangle arrays must have one entry per triangle (" << n
        << " triangles, " << class_ids.size() << " class_ids, " << instance_ids.size()
        << " instance_ids, " << colors.size() << " colors)";
    return Status::Error(msg.str());
  }
  const int nv = static_cast<int>(vertices.size());
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3i& t = triangles[i];
    if (t.minCoeff() < 0 || t.maxCoeff() >= nv) {
      std::ostringstream msg;
      msg << "mesh: triangle " << i << " has vertex index out of range [0, " << nv << ")";
      return Status::Error(msg.str());
    }
  }
  for (std::size_t i = 0; i < vertices.size(); ++i) {
    if (!vertices[i].allFinite()) {
      return Status::Error("mesh: vertex " + std::to_string(i) + " is not finite");
    }
  }
  return Status::Ok();
}

void TriangleMesh::AddTriangle(const Eigen::Vector3i& triangle, std::uint16_t class_id,
                               std::uint16_t instance_id, const Rgb8& color) {
  triangles.push_back(triangle);
  class_ids.push_back(class_id);
  instance_ids.push_back(instance_id);
  colors.push_back(color);
}

void TriangleMesh::Append(const TriangleMesh& other, const SE3d& T_A_B) {
  // No exact reserve here: scenes append thousands of small parts, and growing to the exact
  // size each time would defeat the vectors' geometric growth.
  const int offset = static_cast<int>(vertices.size());
  const Eigen::Isometry3f T = T_A_B.cast<float>();
  for (const Eigen::Vector3f& v : other.vertices) vertices.push_back(T * v);
  for (const Eigen::Vector3i& t : other.triangles) {
    triangles.push_back(t + Eigen::Vector3i::Constant(offset));
  }
  class_ids.insert(class_ids.end(), other.class_ids.begin(), other.class_ids.end());
  instance_ids.insert(instance_ids.end(), other.instance_ids.begin(), other.instance_ids.end());
  colors.insert(colors.end(), other.colors.begin(), other.colors.end());
}

void TriangleMesh::Transform(const SE3d& T_A_B) {
  const Eigen::Isometry3f T = T_A_B.cast<float>();
  for (Eigen::Vector3f& v : vertices) v = T * v;
}

void TriangleMesh::SetAttributes(std::uint16_t class_id, std::uint16_t instance_id,
                                 const Rgb8& color) {
  class_ids.assign(triangles.size(), class_id);
  instance_ids.assign(triangles.size(), instance_id);
  colors.assign(triangles.size(), color);
}

Eigen::AlignedBox3f TriangleMesh::BoundingBox() const {
  Eigen::AlignedBox3f box;
  for (const Eigen::Vector3f& v : vertices) box.extend(v);
  return box;
}

Eigen::Vector3f TriangleMesh::FaceNormalScaled(std::size_t triangle) const {
  const Eigen::Vector3i& t = triangles[triangle];
  const Eigen::Vector3f& a = vertices[t[0]];
  return (vertices[t[1]] - a).cross(vertices[t[2]] - a);
}

Eigen::Vector3f TriangleMesh::FaceNormal(std::size_t triangle) const {
  const Eigen::Vector3f n = FaceNormalScaled(triangle);
  const float norm = n.norm();
  return norm > 0.0f ? Eigen::Vector3f(n / norm) : Eigen::Vector3f::Zero();
}

float TriangleMesh::TriangleArea(std::size_t triangle) const {
  return 0.5f * FaceNormalScaled(triangle).norm();
}

std::vector<float> TriangleMesh::TriangleAreas() const {
  std::vector<float> areas(triangles.size());
  for (std::size_t i = 0; i < triangles.size(); ++i) areas[i] = TriangleArea(i);
  return areas;
}

double TriangleMesh::ClassArea(std::uint16_t class_id) const {
  double area = 0.0;
  for (std::size_t i = 0; i < triangles.size(); ++i) {
    if (class_ids[i] == class_id) area += TriangleArea(i);
  }
  return area;
}

}  // namespace reefmap
