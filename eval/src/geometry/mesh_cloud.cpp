#include "reefmap/eval/geometry/mesh_cloud.h"

#include <cmath>
#include <random>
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

MeshSurfaceCloud SampleMeshSurface(const MapMesh& mesh,
                                   const std::vector<std::uint16_t>& triangle_labels,
                                   const SurfaceSamplingOptions& options, std::uint64_t seed) {
  options.Validate().WithContext("mesh sampling: ").ThrowIfError();
  const std::size_t nv = mesh.vertices_W.size();
  const std::size_t nt = mesh.triangles.size();
  if (!triangle_labels.empty() && triangle_labels.size() != nt) {
    throw InputError("map mesh: " + std::to_string(triangle_labels.size()) +
                     " triangle labels for " + std::to_string(nt) + " triangles");
  }
  if (!mesh.vertex_labels.empty() && mesh.vertex_labels.size() != nv) {
    throw InputError("map mesh: " + std::to_string(mesh.vertex_labels.size()) +
                     " vertex labels for " + std::to_string(nv) + " vertices");
  }
  if (!mesh.vertex_colours.empty() && mesh.vertex_colours.size() != nv) {
    throw InputError("map mesh: " + std::to_string(mesh.vertex_colours.size()) +
                     " vertex colours for " + std::to_string(nv) + " vertices");
  }
  MeshSurfaceCloud out;
  std::vector<double> areas(nt);
  for (std::size_t t = 0; t < nt; ++t) {
    const Eigen::Vector3i& tri = mesh.triangles[t];
    if (tri.minCoeff() < 0 || static_cast<std::size_t>(tri.maxCoeff()) >= nv) {
      throw InputError("map mesh: triangle " + std::to_string(t) +
                       " has a vertex index out of range [0, " + std::to_string(nv) + ")");
    }
    const Eigen::Vector3d a = mesh.vertices_W[tri[0]].cast<double>();
    areas[t] = 0.5 * (mesh.vertices_W[tri[1]].cast<double>() - a)
                         .cross(mesh.vertices_W[tri[2]].cast<double>() - a)
                         .norm();
    out.area_m2 += areas[t];
  }
  if (!(out.area_m2 > 0.0)) return out;
  out.density_per_m2 =
      std::min(options.density_per_m2, static_cast<double>(options.max_samples) / out.area_m2);
  const double rho = out.density_per_m2;
  const float element_area = static_cast<float>(1.0 / rho);
  const float radius = static_cast<float>(1.0 / std::sqrt(M_PI * rho));
  // 53 random bits → [0, 1), identical on every standard library.
  std::mt19937_64 rng(seed);
  const auto uniform = [&rng] { return static_cast<double>(rng() >> 11) * 0x1.0p-53; };
  for (std::size_t t = 0; t < nt; ++t) {
    const double expected = areas[t] * rho;
    const auto count = static_cast<std::size_t>(std::floor(expected + uniform()));
    if (count == 0) continue;
    const Eigen::Vector3i& tri = mesh.triangles[t];
    const Eigen::Vector3d a = mesh.vertices_W[tri[0]].cast<double>();
    const Eigen::Vector3d b = mesh.vertices_W[tri[1]].cast<double>();
    const Eigen::Vector3d c = mesh.vertices_W[tri[2]].cast<double>();
    const Eigen::Vector3f normal = (b - a).cross(c - a).normalized().cast<float>();
    for (std::size_t k = 0; k < count; ++k) {
      // Uniform in the triangle: the square-root warp of two uniforms (Osada et al. 2002).
      const double r1 = std::sqrt(uniform());
      const double r2 = uniform();
      const double w[3] = {1.0 - r1, r1 * (1.0 - r2), r1 * r2};
      const int nearest = static_cast<int>(std::max_element(w, w + 3) - w);
      MapElement e;
      e.p_W = (w[0] * a + w[1] * b + w[2] * c).cast<float>();
      e.n_W = normal;
      e.radius_m = radius;
      e.area_m2 = element_area;
      const std::size_t corner = static_cast<std::size_t>(tri[nearest]);
      if (!triangle_labels.empty()) {
        e.label = triangle_labels[t];
      } else if (!mesh.vertex_labels.empty()) {
        e.label = mesh.vertex_labels[corner];
      }
      if (e.label != kUnknownClassId) e.confidence = 1.0f;
      if (!mesh.vertex_colours.empty()) {
        e.r = mesh.vertex_colours[corner][0];
        e.g = mesh.vertex_colours[corner][1];
        e.b = mesh.vertex_colours[corner][2];
      }
      out.cloud.elements.push_back(e);
      out.triangle.push_back(static_cast<std::uint32_t>(t));
    }
  }
  return out;
}

}  // namespace reefmap
