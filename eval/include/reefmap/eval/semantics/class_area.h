#pragma once
// Surface area per class (e.g. coral cover): the map's area per predicted label against the
// observed ground-truth area per class.

#include <cstdint>
#include <string>
#include <vector>

#include "reefmap/core/class_list.h"
#include "reefmap/core/mapping/mapper.h"
#include "reefmap/eval/geometry/ground_truth_surface.h"

namespace reefmap {

struct ClassAreaEntry {
  std::uint16_t id = 0;
  std::string name;
  double map_area_m2 = 0.0;     // sum of MapElement::area_m2 of elements labelled with the class
  double gt_area_m2 = 0.0;      // sum of the observed ground-truth triangle areas of the class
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

// Throws InputError for an invalid class list.
ClassAreaResult EvaluateClassArea(const MapCloud& map, const GroundTruthSurface& ground_truth,
                                  const ClassList& classes);

}  // namespace reefmap
