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
    out.max_radius_m = std::max(out.max_radius_m, r);
  }
  return out;
}

GeometryResult EvaluateGeometry(const MapCloud& map, const GroundTruthSurface& ground_truth,
                                const GeometryOptions& options, std::mt19937_64& rng) {
  options.Validate().WithContext("geometry options: ").ThrowIfError();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  GeometryResult result;

  const bool discs = options.completeness_elements == CompletenessElements::kDiscs;
  const ElementDiscs elements = CollectElementDiscs(map, discs, options.max_disc_radius_m);
  const std::vector<Eigen::Vector3d>& positions = elements.centres;
  result.num_invalid_elements = elements.num_invalid;
  result.num_elements = positions.size();

  std::vector<double> distances(positions.size());
  const MeshDistanceQuery& query = ground_truth.query();
ParallelFor(0, static_cast<int>(positions.size()), 256, 0, [&](int i) {
    distances[i] = query.Closest(positions[i]).distance_m;
  });

  const SurfaceSamples samples = SampleObservedSurface(ground_truth, options.sampling, rng);
  result.num_samples = samples.points.size();
  result.observed_area_m2 = samples.area_m2;
  result.sample_density_per_m2 = samples.density_per_m2;

  // Distance from each sample to the map, known only up to the largest threshold.
  const double max_threshold = options.thresholds_m.back();
  const PointHashGrid grid(positions, elements.normals, elements.radii,
                           max_threshold + elements.max_radius_m);
  std::vector<double> sample_distances(samples.points.size());
ParallelFor(0, static_cast<int>(samples.points.size()), 256, 0, [&](int i) {
    sample_distances[i] = grid.NearestDistance(samples.points[i], max_threshold);
  });

  for (double tau : options.thresholds_m) {
    ThresholdScores s;
    s.threshold_m = tau;
    std::size_t close_elements = 0, covered_samples = 0;
    for (double d : distances) close_elements += d <= tau;
    for (double d : sample_distances) covered_samples += d <= tau;
    s.precision = distances.empty() ? nan : static_cast<double>(close_elements) / distances.size();
    s.completeness = sample_distances.empty()
                         ? nan
                         : static_cast<double>(covered_samples) / sample_distances.size();
    if (std::isnan(s.precision) || std::isnan(s.completeness)) {
      s.fscore = nan;
    } else {
      const double sum = s.precision + s.completeness;
      s.fscore = sum > 0.0 ? 2.0 * s.precision * s.completeness / sum : 0.0;
    }
    result.thresholds.push_back(s);
  }
  result.accuracy_m = ComputeDistributionStats(std::move(distances));
  return result;
}

}  // namespace reefmap
