#include "reefmap/eval/geometry/ground_truth_surface.h"

#include <string>
#include <utility>

namespace reefmap {
namespace {

const TriangleMesh& CheckedMesh(const TriangleMesh& mesh, const std::vector<std::uint8_t>& observed) {
  if (!observed.empty() && observed.size() != mesh.num_triangles()) {
    throw InputError("ground truth: the observed-triangle mask has " +
                     std::to_string(observed.size()) + " entries but the mesh has " +
                     std::to_string(mesh.num_triangles()) + " triangles");
  }
  return mesh;
}

}  // namespace

GroundTruthSurface::GroundTruthSurface(TriangleMesh mesh, std::vector<std::uint8_t> observed)
    : mesh_(std::move(mesh)),
      observed_(std::move(observed)),
      query_(CheckedMesh(mesh_, observed_)),
      areas_m2_(mesh_.TriangleAreas()) {
  for (std::size_t t = 0; t < mesh_.num_triangles(); ++t) {
    if (!IsObserved(t)) continue;
    observed_area_m2_ += areas_m2_[t];
    ++num_observed_;
  }
}

}  // namespace reefmap
