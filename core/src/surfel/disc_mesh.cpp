#include "reefmap/core/surfel/disc_mesh.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace reefmap {

MapMesh MakeSurfelDiscMesh(const MapCloud& cloud, int segments) {
  segments = std::max(segments, 3);
  std::vector<float> cos_a(segments), sin_a(segments);
  for (int i = 0; i < segments; ++i) {
    const double a = 2.0 * M_PI * i / segments;
    cos_a[i] = static_cast<float>(std::cos(a));
    sin_a[i] = static_cast<float>(std::sin(a));
  }
  MapMesh mesh;
  mesh.vertices_W.reserve(cloud.elements.size() * (segments + 1));
  mesh.triangles.reserve(cloud.elements.size() * segments);
  for (const MapElement& e : cloud.elements) {
    const float n_norm = e.n_W.norm();
    if (!(n_norm > 0.0f) || !e.p_W.allFinite()) continue;
    const Eigen::Vector3f n = e.n_W / n_norm;
    // Tangent basis: any vector orthogonal to n, then b = n × t so (t, b, n) is right-handed.
    const Eigen::Vector3f helper =
        std::abs(n.x()) < 0.9f ? Eigen::Vector3f::UnitX() : Eigen::Vector3f::UnitY();
    const Eigen::Vector3f t = n.cross(helper).normalized();
    const Eigen::Vector3f b = n.cross(t);
    const int centre = static_cast<int>(mesh.vertices_W.size());
    mesh.vertices_W.push_back(e.p_W);
    for (int i = 0; i < segments; ++i) {
      mesh.vertices_W.push_back(e.p_W + e.radius_m * (cos_a[i] * t + sin_a[i] * b));
    }
    for (int i = 0; i < segments; ++i) {
      mesh.triangles.emplace_back(centre, centre + 1 + i, centre + 1 + (i + 1) % segments);
    }
    mesh.vertex_colours.insert(mesh.vertex_colours.end(), segments + 1,
                               Eigen::Matrix<std::uint8_t, 3, 1>(e.r, e.g, e.b));
    mesh.vertex_labels.insert(mesh.vertex_labels.end(), segments + 1, e.label);
  }
  return mesh;
}

}  // namespace reefmap
