#pragma once
// Geometric quality of a map against the ground-truth mesh.
//
// Every element stands for a piece of surface, its extent: a disc of its radius about its unit
// normal (surfels; TSDF surface points, with half a voxel), or a ball of its radius where it has
// no normal (OctoMap cells); radii are clipped to max_disc_radius_m.
//
// Completeness at τ: the fraction of the observed ground-truth area (GroundTruthSurface: the
// part the cameras saw) within τ of some element's extent, area-weighted through uniform
// surface samples. Counting only element centres (kCentres) under-reports maps of few large
// elements: a surfel map with 5 cm discs scores low at τ = 1 cm although its discs lie on the
// surface.
//
// Accuracy and precision at τ are measured against the whole mesh (an element on surface no
// camera saw is still geometrically right), on the same extent completeness credits
// (PrecisionElements::kExtent): each element is represented by extent_samples points spread
// uniformly over its disc (area) or ball (volume); accuracy is the distribution of their
// distances to the mesh, and an element's precision is the fraction of its points within τ — a
// surfel whose disc is tilted off the surface or larger than the surface it stands for is
// partly wrong, not all-or-nothing. The map's precision is the mean over elements, so every
// element weighs the same, as with centres. A ball is sampled through its volume: an
// unoriented cell claims the surface lies somewhere inside it, and its precision is the chance
// that a point it allows is within τ — what its resolution costs; a TSDF surface point has a
// normal and a sub-voxel position along it, so it is the disc of its patch, not a ball. With
// kCentres, accuracy and precision use the element centres only (each element a point).
// F-score: the harmonic mean of precision and completeness. Both precision variants are always
// computed; `precision_elements` selects the one GeometryResult::accuracy_m and
// ThresholdScores::precision / fscore report.

#include <cstddef>
#include <random>
#include <vector>

#include "reefmap/core/mapping/mapper.h"
#include "reefmap/core/status.h"
#include "reefmap/eval/geometry/ground_truth_surface.h"
#include "reefmap/eval/geometry/surface_sampling.h"
#include "reefmap/eval/stats/distribution_stats.h"
#include "reefmap/core/enum_names.h"

namespace reefmap {

enum class CompletenessElements {
  kCentres,  // distance from a sample to the nearest element centre
  kDiscs,    // distance to the nearest element disc (default)
};
template <>
struct EnumNames<CompletenessElements> {
  static constexpr const char* kWhat = "completeness_elements";
  static constexpr EnumNameEntry<CompletenessElements> kTable[] = {
      {CompletenessElements::kDiscs, "extent"},
      {CompletenessElements::kCentres, "centres"},
  };
};

enum class PrecisionElements {
  kExtent,   // samples of each element's disc or ball (default)
  kCentres,  // the element centre
};
template <>
struct EnumNames<PrecisionElements> {
  static constexpr const char* kWhat = "precision_elements";
  static constexpr EnumNameEntry<PrecisionElements> kTable[] = {
      {PrecisionElements::kExtent, "extent"},
      {PrecisionElements::kCentres, "centres"},
  };
};

struct GeometryOptions {
  // Thresholds τ of completeness, precision and F-score, metres (strictly increasing).
  std::vector<double> thresholds_m = {0.01, 0.02, 0.05};
  SurfaceSamplingOptions sampling;  // samples of the observed surface for completeness
  CompletenessElements completeness_elements = CompletenessElements::kDiscs;
  double max_disc_radius_m = 0.25;  // larger element radii are clipped to this, metres
  PrecisionElements precision_elements = PrecisionElements::kExtent;
  // Points per element extent for accuracy and precision (kExtent); 1..4096. With 32 the
  // sampling error of a map's precision is far below a percent for maps of thousands of elements.
  int extent_samples = 32;

  Status Validate() const;
};

struct ThresholdScores {
  double threshold_m = 0.0;
  double precision = 0.0;     // of GeometryOptions::precision_elements (NaN for an empty map)
  double completeness = 0.0;  // observed area within τ of the map / observed area (NaN: none observed)
  double fscore = 0.0;        // 2PR / (P + R); 0 when P + R = 0, NaN when either is NaN
  double precision_centres = 0.0;  // element centres within τ / elements
  double precision_extent = 0.0;   // mean over elements of the fraction of the extent within τ
  double fscore_centres = 0.0;
  double fscore_extent = 0.0;
};

struct GeometryResult {
  std::size_t num_elements = 0;          // map elements evaluated
  std::size_t num_invalid_elements = 0;  // non-finite (or beyond 1e6 m) position, left out
  PrecisionElements precision_elements = PrecisionElements::kExtent;  // what accuracy_m measures
  DistributionStats accuracy_m;          // of precision_elements: one of the two below
  DistributionStats accuracy_centres_m;  // element centre → surface distances, metres
  DistributionStats accuracy_extent_m;   // extent sample → surface distances (extent_samples each)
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
};
ElementDiscs CollectElementDiscs(const MapCloud& map, bool as_discs, double max_radius_m);

// `count` points spread uniformly over the extent of element `i` of `discs` (mesh frame): over
// its disc by area (a sunflower spiral), or through its ball by volume (a Halton sequence), or
// the centre `count` times for a zero radius. Deterministic.
std::vector<Eigen::Vector3d> ExtentSamples(const ElementDiscs& discs, std::size_t i, int count);

// Evaluates `map` against `ground_truth`; `rng` draws the completeness samples.
// Throws InputError for invalid options.
GeometryResult EvaluateGeometry(const MapCloud& map, const GroundTruthSurface& ground_truth,
                                const GeometryOptions& options, std::mt19937_64& rng);

}  // namespace reefmap
