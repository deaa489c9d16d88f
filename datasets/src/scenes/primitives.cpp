#include "reefmap/datasets/scenes/primitives.h"

#include <cassert>
#include <cmath>

namespace reefmap {
namespace {

constexpr float kPi = 3.14159265358979323846f;

void AddQuad(TriangleMesh* m, int a, int b, int c, int d, const SurfaceAttributes& s) {
  m->AddTriangle({a, b, c}, s.class_id, s.instance_id, s.color);
  m->AddTriangle({a, c, d}, s.class_id, s.instance_id, s.color);
}

// Profile rings as (radius_x, radius_y, z): a surface of revolution that may be elliptical.
TriangleMesh Revolve(const std::vector<Eigen::Vector3f>& rings, int segments,
                     const SurfaceAttributes& s) {
  assert(segments >= 3 && rings.size() >= 2);
  TriangleMesh m;
  for (const Eigen::Vector3f& ring : rings) {
    for (int j = 0; j < segments; ++j) {
      const float phi = 2.0f * kPi * j / segments;
      m.vertices.emplace_back(ring.x() * std::cos(phi), ring.y() * std::sin(phi), ring.z());
    }
  }
  // Going down the profile (south) and around (east): south × east points outwards.
  for (std::size_t i = 0; i + 1 < rings.size(); ++i) {
    const bool top_closed = rings[i].x() == 0.0f && rings[i].y() == 0.0f;
    const bool bottom_closed = rings[i + 1].x() == 0.0f && rings[i + 1].y() == 0.0f;
    if (top_closed && bottom_closed) continue;
    for (int j = 0; j < segments; ++j) {
      const int jn = (j + 1) % segments;
      const int a = static_cast<int>(i) * segments + j, d = static_cast<int>(i) * segments + jn;
      const int b = a + segments, c = d + segments;
      if (!bottom_closed) m.AddTriangle({a, b, c}, s.class_id, s.instance_id, s.color);
      if (!top_closed) m.AddTriangle({a, c, d}, s.class_id, s.instance_id, s.color);
    }
  }
  return m;
}

}  // namespace

TriangleMesh MakeBox(const Eigen::Vector3f& half_m, const SurfaceAttributes& s) {
  TriangleMesh m;
  // For each face: outward normal n and tangents (a, b) with a × b = n.
  const Eigen::Vector3f axes[3] = {Eigen::Vector3f::UnitX(), Eigen::Vector3f::UnitY(),
                                   Eigen::Vector3f::UnitZ()};
  for (int k = 0; k < 3; ++k) {
    for (float sign : {1.0f, -1.0f}) {
      const Eigen::Vector3f n = sign * axes[k];
      const Eigen::Vector3f a = axes[(k + 1) % 3];
      const Eigen::Vector3f b = n.cross(a);
      const Eigen::Vector3f c = n.cwiseProduct(half_m);
      const Eigen::Vector3f ha = a.cwiseProduct(half_m), hb = b.cwiseProduct(half_m);
      const int base = static_cast<int>(m.vertices.size());
      m.vertices.push_back(c - ha - hb);
      m.vertices.push_back(c + ha - hb);
      m.vertices.push_back(c + ha + hb);
      m.vertices.push_back(c - ha + hb);
      AddQuad(&m, base, base + 1, base + 2, base + 3, s);
    }
  }
  return m;
}

TriangleMesh MakeEllipsoid(const Eigen::Vector3f& radii_m, int segments,
                           const SurfaceAttributes& s) {
  const int rings = std::max(2, segments / 2);
  std::vector<Eigen::Vector3f> profile;
  for (int i = 0; i <= rings; ++i) {
    const float theta = kPi * i / rings;
    const float r = (i == 0 || i == rings) ? 0.0f : std::sin(theta);
    profile.emplace_back(radii_m.x() * r, radii_m.y() * r, radii_m.z() * std::cos(theta));
  }
  return Revolve(profile, segments, s);
}

TriangleMesh MakeCylinder(float radius_m, float height_m, int segments,
                          const SurfaceAttributes& s) {
  return MakeRevolution({{0.0f, height_m}, {radius_m, height_m}, {radius_m, 0.0f}, {0.0f, 0.0f}},
                        segments, s);
}

TriangleMesh MakeCapsule(const Eigen::Vector3f& a, const Eigen::Vector3f& b, float radius_m,
                         int segments, const SurfaceAttributes& s) {
  const float half_length = 0.5f * (b - a).norm();
  const int quarter = std::max(2, segments / 4);
  std::vector<Eigen::Vector3f> profile;
  for (int i = 0; i <= quarter; ++i) {  // upper hemisphere, pole to equator
    const float theta = 0.5f * kPi * i / quarter;
    const float r = i == 0 ? 0.0f : radius_m * std::sin(theta);
    profile.emplace_back(r, r, half_length + radius_m * std::cos(theta));
  }
  for (int i = 0; i <= quarter; ++i) {  // lower hemisphere, equator to pole
    const float theta = 0.5f * kPi + 0.5f * kPi * i / quarter;
    const float r = i == quarter ? 0.0f : radius_m * std::sin(theta);
    profile.emplace_back(r, r, -half_length + radius_m * std::cos(theta));
  }
  TriangleMesh m = Revolve(profile, segments, s);
  const Eigen::Vector3f axis = b - a;
  const Eigen::Quaternionf q = axis.norm() > 0.0f
                                   ? Eigen::Quaternionf::FromTwoVectors(Eigen::Vector3f::UnitZ(), axis)
                                   : Eigen::Quaternionf::Identity();
  SE3d T = SE3d::Identity();
  T.linear() = q.toRotationMatrix().cast<double>();
  T.translation() = (0.5f * (a + b)).cast<double>();
  m.Transform(T);
  return m;
}

TriangleMesh MakeRevolution(const std::vector<Eigen::Vector2f>& profile, int segments,
                            const SurfaceAttributes& s) {
  std::vector<Eigen::Vector3f> rings;
  for (const Eigen::Vector2f& p : profile) rings.emplace_back(p.x(), p.x(), p.y());
  return Revolve(rings, segments, s);
}

void FlipWinding(TriangleMesh* mesh) {
  for (Eigen::Vector3i& t : mesh->triangles) std::swap(t[1], t[2]);
}

TriangleMesh MakeHeightfield(
    const HeightfieldGrid& grid, const std::function<float(float, float)>& height,
    const std::function<SurfaceAttributes(const Eigen::Vector3f&, const Eigen::Vector3f&)>&
        classify) {
  const int nx = std::max(1, static_cast<int>(std::lround(grid.size_x_m / grid.cell_m)));
  const int ny = std::max(1, static_cast<int>(std::lround(grid.size_y_m / grid.cell_m)));
  const float dx = grid.size_x_m / nx, dy = grid.size_y_m / ny;
  TriangleMesh m;
  m.vertices.reserve(static_cast<std::size_t>(nx + 1) * (ny + 1));
  for (int j = 0; j <= ny; ++j) {
    for (int i = 0; i <= nx; ++i) {
      const float x = grid.x0_m + i * dx, y = grid.y0_m + j * dy;
      m.vertices.emplace_back(x, y, height(x, y));
    }
  }
  const std::size_t n = static_cast<std::size_t>(nx) * ny * 2;
  m.triangles.reserve(n);
  m.class_ids.reserve(n);
  m.instance_ids.reserve(n);
  m.colors.reserve(n);
  auto add = [&](int a, int b, int c) {
    const Eigen::Vector3f& pa = m.vertices[a];
    const Eigen::Vector3f centroid = (pa + m.vertices[b] + m.vertices[c]) / 3.0f;
    const Eigen::Vector3f normal = (m.vertices[b] - pa).cross(m.vertices[c] - pa).normalized();
    m.AddTriangle({a, b, c}, 0, kNoInstanceId, {});
    const SurfaceAttributes s = classify(centroid, normal);
    m.class_ids.back() = s.class_id;
    m.instance_ids.back() = s.instance_id;
    m.colors.back() = s.color;
  };
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      const int a = j * (nx + 1) + i, b = a + 1, c = b + nx + 1, d = a + nx + 1;
      add(a, b, c);  // (dx, 0) × (dx, dy) has +z: faces up
      add(a, c, d);
    }
  }
  return m;
}

}  // namespace reefmap
