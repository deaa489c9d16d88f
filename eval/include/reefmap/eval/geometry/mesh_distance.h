#pragma once
// Exact closest points on a triangle mesh, accelerated with Embree 3 point queries.
//
// Embree's BVH proposes the triangles whose bounds reach the query sphere; a callback computes
// the exact closest point on each (closest_point_triangle.h, double precision) and shrinks the
// sphere, so a query visits only the triangles near the answer.

#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "reefmap/core/geometry/triangle_mesh.h"

namespace reefmap {

struct ClosestSurfacePoint {
  bool found = false;  // false: no triangle within the query's max distance
  double distance_m = std::numeric_limits<double>::infinity();
  std::uint32_t triangle = 0;                           // index into TriangleMesh::triangles
  Eigen::Vector3d point = Eigen::Vector3d::Zero();      // closest point, mesh frame
};

class MeshDistanceQuery {
 public:
  // Copies the mesh and builds the acceleration structure. Throws InputError for an empty or
  // invalid mesh.
  explicit MeshDistanceQuery(const TriangleMesh& mesh);
  ~MeshDistanceQuery();
  MeshDistanceQuery(const MeshDistanceQuery&) = delete;
  MeshDistanceQuery& operator=(const MeshDistanceQuery&) = delete;
  MeshDistanceQuery(MeshDistanceQuery&&) noexcept;
  MeshDistanceQuery& operator=(MeshDistanceQuery&&) noexcept;

  // Closest point of the mesh to p within max_distance_m (ties: the first triangle Embree
  // visits). Thread-safe: queries may run concurrently.
  ClosestSurfacePoint Closest(const Eigen::Vector3d& p,
                              double max_distance_m = std::numeric_limits<double>::infinity()) const;

  // Replaces *triangles with every triangle within radius_m of p, and possibly a few farther
  // ones (those whose bounding boxes reach the sphere). Thread-safe.
  void TrianglesNear(const Eigen::Vector3d& p, double radius_m,
                     std::vector<std::uint32_t>* triangles) const;
  // Exact distance from p to one triangle.
  double DistanceToTriangle(std::uint32_t triangle, const Eigen::Vector3d& p) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace reefmap
