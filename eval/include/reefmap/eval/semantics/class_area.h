#pragma once
// Surface area per class (e.g. coral cover): the map's area per predicted label against the
// observed ground-truth area per class.
//
// The map's area per class is measured as coverage by default: the observed ground-truth
// surface is sampled uniformly, each sample within coverage_threshold_m of an element's disc
// takes the label of the nearest one, and a class's area is its samples' share of the observed
// area. Summing each element's own area (kElementSum, Σπr² for surfels) double-counts
// overlapping discs — surfel maps overlap by design — and counts area no ground truth has.

#include <cstdint>
#include <string>
#include <vector>

#include "reefmap/core/class_list.h"
#include "reefmap/core/mapping/mapper.h"
#include <random>

#include "reefmap/eval/geometry/ground_truth_surface.h"
#include "reefmap/eval/geometry/surface_sampling.h"

namespace reefmap {

enum class ClassAreaMethod {
  kCoverage,    // labelled coverage of the observed surface (default)
  kElementSum,  // Σ MapElement::area_m2 per label
};

struct ClassAreaOptions {
  ClassAreaMethod method = ClassAreaMethod::kCoverage;
  double coverage_threshold_m = 0.05;  // a sample within this of an element disc is covered
  double max_disc_radius_m = 0.25;     // element radii are clipped to this, metres
  SurfaceSamplingOptions sampling;     // samples of the observed surface (kCoverage)
  Status Validate() const;
};

struct ClassAreaEntry {
  std::uint16_t id = 0;
  std::string name;
  double map_area_m2 = 0.0;     // map area labelled with the class (see ClassAreaMethod)
  double gt_area_m2 = 0.0;      // observed ground-truth area of the class
  double error_m2 = 0.0;        // map − ground truth (signed)
  double abs_error_m2 = 0.0;    // |map − ground truth|
  double relative_error = 0.0;  // |map − ground truth| / ground truth (NaN when it is 0)
  double map_fraction = 0.0;    // share of the labelled map area (cover), NaN when that is 0
  double gt_fraction = 0.0;     // share of the observed listed ground-truth area, NaN when 0
};

struct ClassAreaResult {
  std::vector<ClassAreaEntry> classes;  // ClassList order
  double map_labelled_area_m2 = 0.0;    // map area with a label in the list
  double map_unlabelled_area_m2 = 0.0;  // map area whose label is unknown or not in the list
  double gt_observed_area_m2 = 0.0;     // observed ground-truth area of listed classes
  double mean_relative_error = 0.0;     // over classes with ground-truth area > 0 (NaN: none)
};

// Throws InputError for an invalid class list or options. `rng` draws the coverage samples.
ClassAreaResult EvaluateClassArea(const MapCloud& map, const GroundTruthSurface& ground_truth,
                                  const ClassList& classes, const ClassAreaOptions& options,
                                  std::mt19937_64& rng);
// kElementSum, which needs no samples.
ClassAreaResult EvaluateClassArea(const MapCloud& map, const GroundTruthSurface& ground_truth,
                                  const ClassList& classes);

}  // namespace reefmap
