#pragma once
// Geometric quality of a map against the ground-truth mesh.
//
// Accuracy: exact distance from every map element to the ground-truth surface (all of it, not
// only the observed part). Completeness at τ: the fraction of the observed ground-truth area
// within τ of some map element (area-weighted through uniform surface samples). An element
// covers what its extent covers: a disc of its radius about its normal (surfels; TSDF surface
// points with half a voxel), a ball of its radius without a normal (OctoMap cells) — counting
// only element centres (kCentres) under-reports maps of few large elements: a surfel map with
// 5 cm discs scores low at τ = 1 cm although its discs lie on the surface. Precision at τ:
// the fraction of map elements within τ of the surface. F-score: their harmonic mean.

#include <cstddef>
#include <random>
#include <vector>

#include "reefmap/core/mapping/mapper.h"
#include "reefmap/core/status.h"
#include "reefmap/eval/geometry/ground_truth_surface.h"
#include "reefmap/eval/geometry/surface_sampling.h"
#include "reefmap/eval/stats/distribution_stats.h"

namespace reefmap {

enum class CompletenessElements {
  kCentres,  // distance from a sample to the nearest element centre
  kDiscs,    // distance to the nearest element disc (default)
};

struct GeometryOptions {
  // Thresholds τ of completeness, precision and F-score, metres (strictly increasing).
  std::vector<double> thresholds_m = {0.01, 0.02, 0.05};
  SurfaceSamplingOptions sampling;  // samples of the observed surface for completeness
  CompletenessElements completeness_elements = CompletenessElements::kDiscs;
  double max_disc_radius_m = 0.25;  // larger element radii are clipped to this, metres

  Status Validate() const;
};

struct ThresholdScores {
  double threshold_m = 0.0;
  double precision = 0.0;     // map elements within τ / map elements (NaN for an empty map)
  double completeness = 0.0;  // observed area within τ of the map / observed area (NaN: none observed)
  double fscore = 0.0;        // 2PR / (P + R); 0 when P + R = 0, NaN when either is NaN
};

struct GeometryResult {
  std::size_t num_elements = 0;          // map elements evaluated
  std::size_t num_invalid_elements = 0;  // non-finite (or beyond 1e6 m) position, left out
  DistributionStats accuracy_m;          // element → surface distances, metres
  std::size_t num_samples = 0;           // surface samples for completeness
  double observed_area_m2 = 0.0;
  double sample_density_per_m2 = 0.0;
  std::vector<ThresholdScores> thresholds;  // one per GeometryOptions::thresholds_m
};

// The map's finite elements as discs for coverage queries (PointHashGrid): normals are zero
// (balls) for elements without a unit normal; radii are clipped to max_radius_m, and zero
// (points) when `as_discs` is false. element[i] is the MapCloud index of entry i.
struct ElementDiscs {
  std::vector<Eigen::Vector3d> centres, normals;
  std::vector<double> radii;
  std::vector<std::size_t> element;
  std::size_t num_invalid = 0;  // non-finite (or beyond 1e6 m) position, left out
  double max_radius_m = 0.0;    // largest radius kept
};
ElementDiscs CollectElementDiscs(const MapCloud& map, bool as_discs, double max_radius_m);

// Evaluates `map` against `ground_truth`; `rng` draws the completeness samples.
// Throws InputError for invalid options.
GeometryResult EvaluateGeometry(const MapCloud& map, const GroundTruthSurface& ground_truth,
                                const GeometryOptions& options, std::mt19937_64& rng);

}  // namespace reefmap
