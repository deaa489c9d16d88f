#pragma once
// Closed, outward-facing primitive meshes and heightfields that the procedural scenes are
// assembled from. Every primitive is built in its own frame and carries one class, instance and
// colour; place it with TriangleMesh::Append(primitive, T_W_P).

#include <functional>

#include "reefmap/core/geometry/triangle_mesh.h"

namespace reefmap {

struct SurfaceAttributes {
  std::uint16_t class_id = 0;
  std::uint16_t instance_id = kNoInstanceId;
  Rgb8 color{200, 200, 200};
};

// Axis-aligned box centred at the origin with half extents `half_m`.
TriangleMesh MakeBox(const Eigen::Vector3f& half_m, const SurfaceAttributes& attributes);

// Ellipsoid centred at the origin with semi-axes `radii_m`, `segments` around z (≥ 3) and
// segments / 2 rings from pole to pole.
TriangleMesh MakeEllipsoid(const Eigen::Vector3f& radii_m, int segments,
                           const SurfaceAttributes& attributes);

// Capped cylinder from z = 0 to z = height_m.
TriangleMesh MakeCylinder(float radius_m, float height_m, int segments,
                          const SurfaceAttributes& attributes);

// Capsule around the segment from a to b (a sphere when a = b).
TriangleMesh MakeCapsule(const Eigen::Vector3f& a, const Eigen::Vector3f& b, float radius_m,
                         int segments, const SurfaceAttributes& attributes);

// Surface of revolution around z through the profile points (radius, z), listed from the top
// down; a radius of 0 closes the surface at that end. Faces point away from the axis.
TriangleMesh MakeRevolution(const std::vector<Eigen::Vector2f>& profile, int segments,
                            const SurfaceAttributes& attributes);

// Reverses every triangle's winding (e.g. to look at a box from the inside).
void FlipWinding(TriangleMesh* mesh);

// Upward-facing heightfield z = height(x, y) over [x0, x0 + size_x] × [y0, y0 + size_y] with
// square cells of `cell_m`. `classify` gives each triangle's attributes from its centroid and
// unit normal.
struct HeightfieldGrid {
  float x0_m = 0.0f, y0_m = 0.0f;
  float size_x_m = 10.0f, size_y_m = 10.0f;
  float cell_m = 0.5f;
};
TriangleMesh MakeHeightfield(
    const HeightfieldGrid& grid, const std::function<float(float, float)>& height,
    const std::function<SurfaceAttributes(const Eigen::Vector3f&, const Eigen::Vector3f&)>&
        classify);

}  // namespace reefmap
