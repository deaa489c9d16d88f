#include "reefmap/eval/geometry/geometry_metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "reefmap/core/parallelism.h"
#include "reefmap/eval/geometry/point_hash_grid.h"

namespace reefmap {

Status GeometryOptions::Validate() const {
  if (thresholds_m.empty()) return Status::Error("thresholds_m must list at least one threshold");
  for (std::size_t i = 0; i < thresholds_m.size(); ++i) {
    const double t = thresholds_m[i];
    if (!(t > 0.0) || !std::isfinite(t)) {
      return Status::Error("thresholds_m[" + std::to_string(i) + "] must be positive, got " +
                           std::to_string(t));
    }
    if (i > 0 && !(t > thresholds_m[i - 1])) {
      return Status::Error("thresholds_m must be strictly increasing (entry " + std::to_string(i) +
                           ")");
    }
  }
  if (!(max_disc_radius_m >= 0.0) || !std::isfinite(max_disc_radius_m)) {
    return Status::Error("max_disc_radius_m must be finite and >= 0");
  }
  if (extent_samples < 1 || extent_samples > 4096) {
    return Status::Error("extent_samples must be in 1..4096, got " + std::to_string(extent_samples));
  }
  return sampling.Validate().WithContext("sampling.");
}

ElementDiscs CollectElementDiscs(const MapCloud& map, bool as_discs, double max_radius_m) {
  ElementDiscs out;
  out.centres.reserve(map.elements.size());
  for (std::size_t i = 0; i < map.elements.size(); ++i) {
    const MapElement& e = map.elements[i];
    // Beyond 1000 km an element is a diverged estimate, not geometry (and would overflow the
    // grid's integer cells).
    if (!e.p_W.allFinite() || e.p_W.cwiseAbs().maxCoeff() > 1e6f) {
      ++out.num_invalid;
      continue;
    }
    const Eigen::Vector3d n = e.n_W.cast<double>();
    const bool oriented = n.allFinite() && n.norm() > 0.5;
    const double r = as_discs && std::isfinite(e.radius_m)
                         ? std::clamp(static_cast<double>(e.radius_m), 0.0, max_radius_m)
                         : 0.0;
    out.centres.push_back(e.p_W.cast<double>());
    out.normals.push_back(oriented ? n.normalized() : Eigen::Vector3d::Zero());
    out.radii.push_back(r);
    out.element.push_back(i);
  }
  return out;
}

namespace {

double RadicalInverse(std::uint32_t k, std::uint32_t base) {
  double inverse = 1.0 / base, value = 0.0, scale = inverse;
  for (; k > 0; k /= base, scale *= inverse) value += (k % base) * scale;
  return value;
}

// Unit patterns of `count` points: the disc's in its (u, v) plane, the ball's in 3-D.
struct ExtentPattern {
  std::vector<Eigen::Vector2d> disc;
  std::vector<Eigen::Vector3d> ball;

  explicit ExtentPattern(int count) {
    const double golden_angle = M_PI * (3.0 - std::sqrt(5.0));
    for (int k = 0; k < count; ++k) {
      const double rho = std::sqrt((k + 0.5) / count);  // equal-area rings
      const double phi = k * golden_angle;
      disc.emplace_back(rho * std::cos(phi), rho * std::sin(phi));
      const std::uint32_t index = static_cast<std::uint32_t>(k) + 1;  // Halton from 1: no zero radius
      const double r = std::cbrt(RadicalInverse(index, 2));            // uniform by volume
      const double z = 1.0 - 2.0 * RadicalInverse(index, 3);
      const double theta = 2.0 * M_PI * RadicalInverse(index, 5);
      const double ring = std::sqrt(std::max(0.0, 1.0 - z * z));
      ball.emplace_back(r * ring * std::cos(theta), r * ring * std::sin(theta), r * z);
    }
  }

  void Place(const ElementDiscs& discs, std::size_t i, Eigen::Vector3d* out) const {
    const Eigen::Vector3d& c = discs.centres[i];
    const Eigen::Vector3d& n = discs.normals[i];
    const double r = discs.radii[i];
    const std::size_t count = disc.size();
    if (!(r > 0.0)) {
      for (std::size_t k = 0; k < count; ++k) out[k] = c;
    } else if (n.squaredNorm() == 0.0) {
      for (std::size_t k = 0; k < count; ++k) out[k] = c + r * ball[k];
    } else {
      // Tangent basis from the axis least aligned with the normal.
      int axis = 0;
      n.cwiseAbs().minCoeff(&axis);
      const Eigen::Vector3d u = n.cross(Eigen::Vector3d::Unit(axis)).normalized();
      const Eigen::Vector3d v = n.cross(u);
      for (std::size_t k = 0; k < count; ++k) out[k] = c + r * (disc[k].x() * u + disc[k].y() * v);
    }
  }
};

double FScore(double precision, double completeness) {
  if (std::isnan(precision) || std::isnan(completeness)) return std::numeric_limits<double>::quiet_NaN();
  const double sum = precision + completeness;
  return sum > 0.0 ? 2.0 * precision * completeness / sum : 0.0;
}

}  // namespace

std::vector<Eigen::Vector3d> ExtentSamples(const ElementDiscs& discs, std::size_t i, int count) {
  const ExtentPattern pattern(count);
  std::vector<Eigen::Vector3d> out(static_cast<std::size_t>(count));
  pattern.Place(discs, i, out.data());
  return out;
}

GeometryResult EvaluateGeometry(const MapCloud& map, const GroundTruthSurface& ground_truth,
                                const GeometryOptions& options, std::mt19937_64& rng) {
  options.Validate().WithContext("geometry options: ").ThrowIfError();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  GeometryResult result;
  result.precision_elements = options.precision_elements;

  // Extents with their radii for precision; completeness uses them, or points (kCentres).
  const ElementDiscs elements = CollectElementDiscs(map, true, options.max_disc_radius_m);
  const std::vector<Eigen::Vector3d>& positions = elements.centres;
  result.num_invalid_elements = elements.num_invalid;
  result.num_elements = positions.size();

  // Centre and extent-sample distances to the whole mesh. An extent sample s lies within the
  // radius r of the centre c, so its closest point lies within d(c) + 2r of c: the triangles
  // near c, collected once per element, hold every sample's answer. Elements among many
  // triangles ask the BVH per sample instead, bounded by d(c) + r.
  constexpr std::size_t kMaxCandidates = 64;
  const std::size_t K = static_cast<std::size_t>(options.extent_samples);
  const ExtentPattern pattern(options.extent_samples);
  std::vector<double> distances(positions.size());
  std::vector<double> extent_distances(positions.size() * K);
  const MeshDistanceQuery& query = ground_truth.query();
  ParallelForChunks(0, static_cast<int>(positions.size()), 64, 0, [&](int first, int last) {
    std::vector<Eigen::Vector3d> points(K);  // this chunk's extent samples
    std::vector<std::uint32_t> near;
    for (std::ptrdiff_t i = first; i < last; ++i) {
      const double d = query.Closest(positions[i]).distance_m;
      distances[i] = d;
      double* out = extent_distances.data() + i * K;
      const double r = elements.radii[i];
      if (!(r > 0.0)) {
        std::fill(out, out + K, d);
        continue;
      }
      pattern.Place(elements, static_cast<std::size_t>(i), points.data());
      query.TrianglesNear(positions[i], d + 2.0 * r, &near);
      if (!near.empty() && near.size() <= kMaxCandidates) {
        for (std::size_t k = 0; k < K; ++k) {
          double best = std::numeric_limits<double>::infinity();
          for (std::uint32_t t : near) best = std::min(best, query.DistanceToTriangle(t, points[k]));
          out[k] = best;
        }
        continue;
      }
      const double bound = (d + r) * (1.0 + 1e-9) + 1e-12;
      for (std::size_t k = 0; k < K; ++k) {
        const ClosestSurfacePoint c = query.Closest(points[k], bound);
        out[k] = c.found ? c.distance_m : query.Closest(points[k]).distance_m;
      }
    }
  });

  const SurfaceSamples samples = SampleObservedSurface(ground_truth, options.sampling, rng);
  result.num_samples = samples.points.size();
  result.observed_area_m2 = samples.area_m2;
  result.sample_density_per_m2 = samples.density_per_m2;

  // Distance from each sample to the map, known only up to the largest threshold.
  const bool discs = options.completeness_elements == CompletenessElements::kDiscs;
  const std::vector<double> point_radii(discs ? 0 : positions.size(), 0.0);
  const std::vector<double>& radii = discs ? elements.radii : point_radii;
  const double max_threshold = options.thresholds_m.back();
  const PointHashGrid grid(positions, elements.normals, radii, max_threshold);
  std::vector<double> sample_distances(samples.points.size());
  ParallelFor(0, static_cast<int>(samples.points.size()), 256, 0, [&](int i) {
    sample_distances[i] = grid.NearestDistance(samples.points[i], max_threshold);
  });

  const bool extent = options.precision_elements == PrecisionElements::kExtent;
  for (double tau : options.thresholds_m) {
    ThresholdScores s;
    s.threshold_m = tau;
    std::size_t close_elements = 0, close_extent = 0, covered_samples = 0;
    for (double d : distances) close_elements += d <= tau;
    for (double d : extent_distances) close_extent += d <= tau;
    for (double d : sample_distances) covered_samples += d <= tau;
    // Every element has K extent samples: the fraction of all of them is the mean over
    // elements of each one's fraction.
    s.precision_centres =
        distances.empty() ? nan : static_cast<double>(close_elements) / distances.size();
    s.precision_extent =
        extent_distances.empty() ? nan : static_cast<double>(close_extent) / extent_distances.size();
    s.completeness = sample_distances.empty()
                         ? nan
                         : static_cast<double>(covered_samples) / sample_distances.size();
    s.fscore_centres = FScore(s.precision_centres, s.completeness);
    s.fscore_extent = FScore(s.precision_extent, s.completeness);
    s.precision = extent ? s.precision_extent : s.precision_centres;
    s.fscore = extent ? s.fscore_extent : s.fscore_centres;
    result.thresholds.push_back(s);
  }
  result.accuracy_centres_m = ComputeDistributionStats(std::move(distances));
  result.accuracy_extent_m = ComputeDistributionStats(std::move(extent_distances));
  result.accuracy_m = extent ? result.accuracy_extent_m : result.accuracy_centres_m;
  return result;
}

}  // namespace reefmap
