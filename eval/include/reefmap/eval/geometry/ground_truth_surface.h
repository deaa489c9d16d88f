#pragma once
// The ground truth a map is evaluated against: the scene mesh, which of its triangles the camera
// observed, and the closest-point query over it, built once and shared by the geometry,
// semantic and class-area metrics.

#include <cstdint>
#include <vector>

#include "reefmap/core/geometry/triangle_mesh.h"
#include "reefmap/eval/geometry/mesh_distance.h"

namespace reefmap {

class GroundTruthSurface {
 public:
  // `observed` holds one flag per triangle (Renderer::SeenTriangles()); empty means every
  // triangle counts as observed. Throws InputError for an empty or invalid mesh or a mask whose
  // size differs from the triangle count.
  GroundTruthSurface(TriangleMesh mesh, std::vector<std::uint8_t> observed);

  const TriangleMesh& mesh() const { return mesh_; }
  const MeshDistanceQuery& query() const { return query_; }
  bool IsObserved(std::size_t triangle) const {
    return observed_.empty() || observed_[triangle] != 0;
  }
  const std::vector<float>& triangle_areas_m2() const { return areas_m2_; }
  double observed_area_m2() const { return observed_area_m2_; }
  std::size_t num_observed_triangles() const { return num_observed_; }

 private:
  TriangleMesh mesh_;
  std::vector<std::uint8_t> observed_;
  MeshDistanceQuery query_;
  std::vector<float> areas_m2_;
  double observed_area_m2_ = 0.0;
  std::size_t num_observed_ = 0;
};

}  // namespace reefmap
