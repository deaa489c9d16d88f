#include "reefmap/eval/geometry/surface_sampling.h"

#include <algorithm>
#include <cmath>

namespace reefmap {
namespace {

// 53 random bits → [0, 1), identical on every standard library.
double Uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

}  // namespace

Status SurfaceSamplingOptions::Validate() const {
  if (!(density_per_m2 > 0.0) || !std::isfinite(density_per_m2)) {
    return Status::Error("density_per_m2 must be a positive number, got " +
                         std::to_string(density_per_m2));
  }
  if (max_samples == 0) return Status::Error("max_samples must be at least 1");
  return Status::Ok();
}

SurfaceSamples SampleObservedSurface(const GroundTruthSurface& ground_truth,
                                     const SurfaceSamplingOptions& options,
                                     std::mt19937_64& rng) {
  options.Validate().WithContext("surface sampling: ").ThrowIfError();
  const TriangleMesh& mesh = ground_truth.mesh();

  std::vector<std::uint32_t> candidates;
  std::vector<double> cumulative;  // inclusive prefix sums of the candidates' observed areas
  double total = 0.0;
  for (std::size_t t = 0; t < mesh.num_triangles(); ++t) {
    const double area = ground_truth.ObservedArea(t);
    if (!(area > 0.0)) continue;
    total += area;
    candidates.push_back(static_cast<std::uint32_t>(t));
    cumulative.push_back(total);
  }

  SurfaceSamples samples;
  samples.area_m2 = total;
  if (candidates.empty()) return samples;
  const double wanted = std::round(total * options.density_per_m2);
  const std::size_t n = static_cast<std::size_t>(
      std::clamp(wanted, 1.0, static_cast<double>(options.max_samples)));
  samples.density_per_m2 = static_cast<double>(n) / total;
  samples.points.reserve(n);
  samples.triangles.reserve(n);
  const SurfaceVisibility& visibility = ground_truth.visibility();
  for (std::size_t i = 0; i < n; ++i) {
    const double pick = Uniform01(rng) * total;
    const std::size_t k = std::min<std::size_t>(
        std::upper_bound(cumulative.begin(), cumulative.end(), pick) - cumulative.begin(),
        candidates.size() - 1);
    const std::uint32_t t = candidates[k];
    const Eigen::Vector3i& tri = mesh.triangles[t];
    const Eigen::Vector3d a = mesh.vertices[tri[0]].cast<double>();
    const Eigen::Vector3d b = mesh.vertices[tri[1]].cast<double>();
    const Eigen::Vector3d c = mesh.vertices[tri[2]].cast<double>();
    // Uniform in the triangle: the square-root warp of two uniforms (Osada et al. 2002), drawn
    // again until it falls on an observed sub-triangle (uniform on the observed part; the
    // triangle was picked by its observed area).
    const bool whole = visibility.AllVisible(t);
    double s = 0.0, u = 0.0;
    do {
      const double r1 = std::sqrt(Uniform01(rng));
      const double r2 = Uniform01(rng);
      s = r1 * (1.0 - r2);
      u = r1 * r2;
    } while (!whole && !visibility.IsVisible(t, SubTriangleIndex(s, u, visibility.level(t))));
    samples.points.push_back((1.0 - s - u) * a + s * b + u * c);
    samples.triangles.push_back(t);
  }
  return samples;
}

}  // namespace reefmap
