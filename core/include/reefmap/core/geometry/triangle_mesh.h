#pragma once
// A plain indexed triangle mesh with per-triangle semantics, shared by the renderer, the
// ground-truth scene files, evaluation and navigation.
//
// Winding: a triangle (a, b, c) faces the side from which a, b, c appear counter-clockwise, i.e.
// its face normal is (b − a) × (c − a). Closed solids face outwards; a room's walls face inwards.

#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "reefmap/core/geometry/se3.h"
#include "reefmap/core/status.h"

namespace reefmap {

// Instance id of triangles that belong to no object instance (e.g. terrain).
inline constexpr std::uint16_t kNoInstanceId = 0;

using Rgb8 = std::array<std::uint8_t, 3>;

struct TriangleMesh {
  std::vector<Eigen::Vector3f> vertices;     // positions in the mesh frame, metres
  std::vector<Eigen::Vector3i> triangles;    // vertex indices, counter-clockwise seen from outside
  std::vector<std::uint16_t> class_ids;      // per triangle, ClassInfo::id
  std::vector<std::uint16_t> instance_ids;   // per triangle, kNoInstanceId when not an object
  std::vector<Rgb8> colors;                  // per triangle albedo, RGB

  std::size_t num_vertices() const { return vertices.size(); }
  std::size_t num_triangles() const { return triangles.size(); }
  bool empty() const { return triangles.empty(); }

  // Per-triangle arrays match the triangle count, indices are in range, positions are finite.
  Status Validate() const;

  // Adds `triangle` (indices into the current vertex array) with its attributes.
  void AddTriangle(const Eigen::Vector3i& triangle, std::uint16_t class_id,
                   std::uint16_t instance_id, const Rgb8& color);

  // Appends `other`, whose vertices are expressed in frame B, mapped into this mesh's frame A.
  void Append(const TriangleMesh& other, const SE3d& T_A_B = SE3d::Identity());

  // Applies T_A_B to every vertex in place.
  void Transform(const SE3d& T_A_B);

  // Sets the class, instance and colour of every triangle.
  void SetAttributes(std::uint16_t class_id, std::uint16_t instance_id, const Rgb8& color);

  Eigen::AlignedBox3f BoundingBox() const;

  // Unnormalised face normal (b − a) × (c − a); its norm is twice the triangle's area.
  Eigen::Vector3f FaceNormalScaled(std::size_t triangle) const;
  // Unit face normal (zero for a degenerate triangle).
  Eigen::Vector3f FaceNormal(std::size_t triangle) const;
  float TriangleArea(std::size_t triangle) const;
  std::vector<float> TriangleAreas() const;
  // Sum of the areas of the triangles of class `class_id`, m².
  double ClassArea(std::uint16_t class_id) const;
};

}  // namespace reefmap
