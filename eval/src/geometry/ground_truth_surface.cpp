#include "reefmap/eval/geometry/ground_truth_surface.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "reefmap/eval/geometry/closest_point_triangle.h"

namespace reefmap {
namespace {

SurfaceVisibility CheckedFlags(const TriangleMesh& mesh, const std::vector<std::uint8_t>& observed) {
  if (!observed.empty() && observed.size() != mesh.num_triangles()) {
    throw InputError("ground truth: the observed-triangle mask has " +
                     std::to_string(observed.size()) + " entries but the mesh has " +
                     std::to_string(mesh.num_triangles()) + " triangles");
  }
  return SurfaceVisibility::FromTriangleFlags(
      observed.empty() ? std::vector<std::uint8_t>(mesh.num_triangles(), 1) : observed);
}

const TriangleMesh& CheckedMesh(const TriangleMesh& mesh, const SurfaceVisibility& visibility) {
  if (visibility.num_triangles() != mesh.num_triangles()) {
    throw InputError("ground truth: the observed surface covers " +
                     std::to_string(visibility.num_triangles()) + " triangles but the mesh has " +
                     std::to_string(mesh.num_triangles()));
  }
  return mesh;
}

}  // namespace

GroundTruthSurface::GroundTruthSurface(TriangleMesh mesh, std::vector<std::uint8_t> observed)
    : GroundTruthSurface(mesh, CheckedFlags(mesh, observed)) {}

GroundTruthSurface::GroundTruthSurface(TriangleMesh mesh, SurfaceVisibility observed)
    : mesh_(std::move(mesh)),
      visibility_(std::move(observed)),
      query_(CheckedMesh(mesh_, visibility_)),
      areas_m2_(mesh_.TriangleAreas()) {
  for (std::size_t t = 0; t < mesh_.num_triangles(); ++t) {
    if (!IsObserved(t)) continue;
    observed_area_m2_ += ObservedArea(t);
    ++num_observed_;
  }
}

Eigen::Vector2d TriangleBarycentric(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                    const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d e1 = b - a, e2 = c - a, d = p - a;
  const double d11 = e1.dot(e1), d12 = e1.dot(e2), d22 = e2.dot(e2);
  const double det = d11 * d22 - d12 * d12;
  if (!(det > 0.0)) return Eigen::Vector2d::Zero();
  const double r1 = d.dot(e1), r2 = d.dot(e2);
  return Eigen::Vector2d((d22 * r1 - d12 * r2) / det, (d11 * r2 - d12 * r1) / det);
}

bool GroundTruthSurface::IsObservedAt(std::size_t triangle, const Eigen::Vector3d& p) const {
  if (!visibility_.AnyVisible(triangle)) return false;
  if (visibility_.AllVisible(triangle)) return true;
  const Eigen::Vector3i& tri = mesh_.triangles[triangle];
  const Eigen::Vector2d st =
      TriangleBarycentric(p, mesh_.vertices[tri[0]].cast<double>(), mesh_.vertices[tri[1]].cast<double>(),
                          mesh_.vertices[tri[2]].cast<double>());
  return visibility_.IsVisible(triangle, SubTriangleIndex(st.x(), st.y(), visibility_.level(triangle)));
}

namespace {

// Closest point to p on the observed sub-triangles of a partly observed triangle (a, b, c) of
// level n, searching only the grid cells within `reach` of p. found = false when none is closer
// than best_m.
bool ClosestObservedSubTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                                const SurfaceVisibility& visibility, std::size_t triangle,
                                double reach, double* best_m, Eigen::Vector3d* best_point) {
  const std::uint32_t n = visibility.level(triangle);
  const Eigen::Vector3d e1 = b - a, e2 = c - a;
  const double g11 = e1.dot(e1), g12 = e1.dot(e2), g22 = e2.dot(e2);
  const double det = g11 * g22 - g12 * g12;
  if (!(det > 0.0)) return false;
  // s, t of a point q are (q − a)·d1, (q − a)·d2 with the dual basis d1, d2 of the plane; a
  // point within `reach` of p moves them by at most reach·|d1|, reach·|d2|.
  const Eigen::Vector3d d1 = (g22 * e1 - g12 * e2) / det, d2 = (g11 * e2 - g12 * e1) / det;
  const double s0 = (p - a).dot(d1), t0 = (p - a).dot(d2);
  const double ds = reach * d1.norm(), dt = reach * d2.norm();
  const auto cell = [n](double x) {
    return static_cast<std::int64_t>(std::floor(std::clamp(x, -1.0, 2.0) * n));
  };
  const std::int64_t last = static_cast<std::int64_t>(n) - 1;
  const std::int64_t i0 = std::max<std::int64_t>(0, cell(s0 - ds) - 1);
  const std::int64_t i1 = std::min<std::int64_t>(last, cell(s0 + ds) + 1);
  const std::int64_t j0 = std::max<std::int64_t>(0, cell(t0 - dt) - 1);
  const std::int64_t j1 = std::min<std::int64_t>(last, cell(t0 + dt) + 1);
  const std::int64_t N = n;
  const Eigen::Vector3d u = e1 / n, v = e2 / n;
  bool found = false;
  for (std::int64_t i = i0; i <= i1; ++i) {
    for (std::int64_t j = j0; j <= std::min(j1, last - i); ++j) {
      const std::uint64_t up = static_cast<std::uint64_t>(2 * N * i - i * i + 2 * j);
      const Eigen::Vector3d corner = a + static_cast<double>(i) * u + static_cast<double>(j) * v;
      for (int down = 0; down <= (i + j <= last - 1 ? 1 : 0); ++down) {
        if (!visibility.IsVisible(triangle, up + down)) continue;
        const Eigen::Vector3d q = down ? ClosestPointOnTriangle(p, corner + u, corner + u + v, corner + v)
                                       : ClosestPointOnTriangle(p, corner, corner + u, corner + v);
        const double d = (q - p).norm();
        if (d < *best_m) {
          *best_m = d;
          *best_point = q;
          found = true;
        }
      }
    }
  }
  return found;
}

}  // namespace

ClosestSurfacePoint GroundTruthSurface::ClosestObserved(const Eigen::Vector3d& p,
                                                        double max_distance_m) const {
  ClosestSurfacePoint nearest = query_.Closest(p, max_distance_m);
  if (!nearest.found || IsObservedAt(nearest.triangle, nearest.point)) return nearest;
  ClosestSurfacePoint best;
  best.distance_m = max_distance_m;
  std::vector<std::uint32_t> near;
  query_.TrianglesNear(p, max_distance_m, &near);
  std::sort(near.begin(), near.end());  // ties: the lowest triangle index, whatever Embree's order
  for (std::uint32_t t : near) {
    if (!visibility_.AnyVisible(t)) continue;
    const Eigen::Vector3i& tri = mesh_.triangles[t];
    const Eigen::Vector3d a = mesh_.vertices[tri[0]].cast<double>();
    const Eigen::Vector3d b = mesh_.vertices[tri[1]].cast<double>();
    const Eigen::Vector3d c = mesh_.vertices[tri[2]].cast<double>();
    double d = best.distance_m;
    Eigen::Vector3d q;
    bool closer = false;
    if (visibility_.AllVisible(t)) {
      q = ClosestPointOnTriangle(p, a, b, c);
      d = (q - p).norm();
      closer = d <= best.distance_m && (!best.found || d < best.distance_m);
    } else {
      closer = ClosestObservedSubTriangle(p, a, b, c, visibility_, t, best.distance_m, &d, &q);
    }
    if (!closer) continue;
    best.found = true;
    best.distance_m = d;
    best.triangle = t;
    best.point = q;
  }
  if (!best.found) best.distance_m = std::numeric_limits<double>::infinity();
  return best;
}

}  // namespace reefmap
