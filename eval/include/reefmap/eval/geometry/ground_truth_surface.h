#pragma once
// The ground truth a map is evaluated against: the whole scene mesh (accuracy, precision and the
// class of the surface an element lies on) and the part of it the cameras saw (completeness and
// class area), with the closest-point query over the mesh, built once and shared by the
// geometry, semantic and class-area metrics.
//
// The observed surface is a SurfaceVisibility (datasets/render/surface_visibility.h): per
// triangle, which of its sub-triangles a camera saw, so a large wall seen only in part counts
// only that part.

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "reefmap/core/geometry/triangle_mesh.h"
#include "reefmap/datasets/render/surface_visibility.h"
#include "reefmap/eval/geometry/mesh_distance.h"

namespace reefmap {

class GroundTruthSurface {
 public:
  // `observed` holds one flag per triangle (whole triangles observed or not); empty means every
  // triangle counts as observed. Throws InputError for an empty or invalid mesh or a mask whose
  // size differs from the triangle count.
  GroundTruthSurface(TriangleMesh mesh, std::vector<std::uint8_t> observed);
  // The observed surface at sub-triangle resolution (one entry per triangle of `mesh`).
  GroundTruthSurface(TriangleMesh mesh, SurfaceVisibility observed);

  const TriangleMesh& mesh() const { return mesh_; }
  const MeshDistanceQuery& query() const { return query_; }
  const SurfaceVisibility& visibility() const { return visibility_; }
  // Some part of the triangle was observed.
  bool IsObserved(std::size_t triangle) const { return visibility_.AnyVisible(triangle); }
  // The point p of `triangle` (on it, or its closest point) lies on observed surface.
  bool IsObservedAt(std::size_t triangle, const Eigen::Vector3d& p) const;
  // Closest point to p on the observed surface within max_distance_m (exact: the whole mesh's
  // closest point when that was observed, else the nearest observed sub-triangle of the
  // triangles within reach). Thread-safe.
  ClosestSurfacePoint ClosestObserved(const Eigen::Vector3d& p, double max_distance_m) const;
  const std::vector<float>& triangle_areas_m2() const { return areas_m2_; }
  // Observed area of one triangle: its area times its visible fraction.
  double ObservedArea(std::size_t triangle) const {
    return areas_m2_[triangle] * visibility_.VisibleFraction(triangle);
  }
  double observed_area_m2() const { return observed_area_m2_; }
  std::size_t num_observed_triangles() const { return num_observed_; }

 private:
  TriangleMesh mesh_;
  SurfaceVisibility visibility_;
  MeshDistanceQuery query_;
  std::vector<float> areas_m2_;
  double observed_area_m2_ = 0.0;
  std::size_t num_observed_ = 0;
};

// Barycentric coordinates (s, t) of p's projection onto the plane of (a, b, c):
// p ≈ a + s·(b − a) + t·(c − a). (0, 0) for a degenerate triangle.
Eigen::Vector2d TriangleBarycentric(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                    const Eigen::Vector3d& b, const Eigen::Vector3d& c);

}  // namespace reefmap
