#pragma once
// Helpers shared by the eval tests: axis-aligned square meshes and grids of map elements.

#include <cstdint>

#include "reefmap/core/geometry/triangle_mesh.h"
#include "reefmap/core/mapping/mapper.h"

namespace reefmap::testing {

// Appends the square [x0, x0 + size] × [y0, y0 + size] at height z (normal +z) as two triangles
// of class `class_id`.
inline void AddSquare(TriangleMesh* mesh, float x0, float y0, float z, float size,
                      std::uint16_t class_id) {
  const int base = static_cast<int>(mesh->vertices.size());
  mesh->vertices.emplace_back(x0, y0, z);
  mesh->vertices.emplace_back(x0 + size, y0, z);
  mesh->vertices.emplace_back(x0 + size, y0 + size, z);
  mesh->vertices.emplace_back(x0, y0 + size, z);
  mesh->AddTriangle({base, base + 1, base + 2}, class_id, kNoInstanceId, {100, 100, 100});
  mesh->AddTriangle({base, base + 2, base + 3}, class_id, kNoInstanceId, {100, 100, 100});
}

// Appends map elements on a regular grid with `spacing` over the same square, at height z,
// each standing for spacing² of area.
inline void AddElementGrid(MapCloud* cloud, float x0, float y0, float z, float size,
                           float spacing, std::uint16_t label) {
  const int n = static_cast<int>(size / spacing + 0.5f);
  for (int i = 0; i <= n; ++i) {
    for (int j = 0; j <= n; ++j) {
      MapElement e;
      e.p_W = Eigen::Vector3f(x0 + i * spacing, y0 + j * spacing, z);
      e.n_W = Eigen::Vector3f::UnitZ();
      e.area_m2 = spacing * spacing;
      e.label = label;
      cloud->elements.push_back(e);
    }
  }
}

inline MapElement ElementAt(float x, float y, float z, std::uint16_t label, float area_m2 = 1.0f) {
  MapElement e;
  e.p_W = Eigen::Vector3f(x, y, z);
  e.label = label;
  e.area_m2 = area_m2;
  return e;
}

}  // namespace reefmap::testing
