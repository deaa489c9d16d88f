#pragma once
// Semantic quality of a map: each map element is compared with the class of its nearest
// ground-truth triangle, per element and weighted by the area the element stands for.
//
// The nearest point is searched on the observed surface (GroundTruthSurface::ClosestObserved),
// the surface completeness and class area are measured on: an element at the edge of a box top
// whose nearest mesh point is on the unseen side of the box is judged by the top or the floor
// beside it, whichever is nearer, not left out (which would drop exactly the hard cases at
// class boundaries).

#include <cstddef>
#include <vector>

#include "reefmap/core/class_list.h"
#include "reefmap/core/mapping/mapper.h"
#include "reefmap/core/status.h"
#include "reefmap/eval/geometry/ground_truth_surface.h"
#include "reefmap/eval/semantics/confusion_matrix.h"

namespace reefmap {

struct MapSemanticsOptions {
  // An element takes the class of its nearest ground-truth triangle only if that triangle is
  // at most this far away, metres; farther elements are "unmatched" and counted apart.
  double match_distance_m = 0.05;
  // Elements without a normal (voxel cells) add their extent (MapElement::radius_m, clipped to
  // max_radius_m) to the match distance: a 10 cm OctoMap cell's centre sits up to 5 cm off the
  // floor it stands for and would otherwise go unmatched. Oriented elements (surfels, TSDF
  // surface points) lie on the surface by construction; far from it they are outliers and stay
  // unmatched. false: match_distance_m for every element.
  bool add_element_radius = true;
  double max_radius_m = 0.25;

  Status Validate() const;
};

struct MapSemanticsResult {
  std::size_t num_elements = 0;          // elements with a finite position
  std::size_t num_invalid_elements = 0;  // non-finite position, left out
  std::size_t num_matched = 0;           // scored elements
  std::size_t num_unmatched = 0;         // no observed surface within match_distance_m
  double unmatched_area_m2 = 0.0;
  // Of that area, by the element's label (ClassList order; labels not in the list are left
  // out): an element labelled c far from every observed surface is in no class's precision.
  std::vector<double> unmatched_area_m2_by_label;
  // Matched to a triangle whose class is not in the ClassList (left out of the scores).
  std::size_t num_unlisted_truth = 0;
  ClassificationScores per_element;    // each element weighs 1
  ClassificationScores area_weighted;  // each element weighs MapElement::area_m2
};

// Throws InputError for invalid options or an invalid class list.
MapSemanticsResult EvaluateMapSemantics(const MapCloud& map, const GroundTruthSurface& ground_truth,
                                        const ClassList& classes,
                                        const MapSemanticsOptions& options);

}  // namespace reefmap
