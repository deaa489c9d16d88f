#include "reefmap/eval/geometry/mesh_cloud.h"

#include <string>
#include <vector>

namespace reefmap {

MapCloud MapCloudFromMesh(const MapMesh& mesh) {
  const std::size_t n = mesh.vertices_W.size();
  const auto check_size = [n](std::size_t size, const char* what) {
    if (size != 0 && size != n) {
      throw InputError("map mesh: " + std::string(what) + " has " + std::to_string(size) +
                       " entries for " + std::to_string(n) + " vertices");
    }
  };
  check_size(mesh.vertex_labels.size(), "vertex_labels");
  check_size(mesh.vertex_colours.size(), "vertex_colours");

  MapCloud cloud;
  cloud.elements.resize(n);
  std::vector<Eigen::Vector3f> normal_sum(n, Eigen::Vector3f::Zero());
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const Eigen::Vector3i& tri = mesh.triangles[t];
    if (tri.minCoeff() < 0 || static_cast<std::size_t>(tri.maxCoeff()) >= n) {
      throw InputError("map mesh: triangle " + std::to_string(t) +
                       " has a vertex index out of range [0, " + std::to_string(n) + ")");
    }
    const Eigen::Vector3f& a = mesh.vertices_W[tri[0]];
    const Eigen::Vector3f scaled_normal =
        (mesh.vertices_W[tri[1]] - a).cross(mesh.vertices_W[tri[2]] - a);  // norm = 2 · area
    for (int k = 0; k < 3; ++k) {
      cloud.elements[tri[k]].area_m2 += scaled_normal.norm() / 6.0f;
      normal_sum[tri[k]] += scaled_normal;
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    MapElement& e = cloud.elements[i];
    e.p_W = mesh.vertices_W[i];
    const float norm = normal_sum[i].norm();
    e.n_W = norm > 0.0f ? Eigen::Vector3f(normal_sum[i] / norm) : Eigen::Vector3f::Zero();
    if (!mesh.vertex_labels.empty()) {
      e.label = mesh.vertex_labels[i];
      e.confidence = 1.0f;
    }
    if (!mesh.vertex_colours.empty()) {
      e.r = mesh.vertex_colours[i][0];
      e.g = mesh.vertex_colours[i][1];
      e.b = mesh.vertex_colours[i][2];
    }
  }
  return cloud;
}

}  // namespace reefmap
