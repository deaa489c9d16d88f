#include "reefmap/eval/semantics/map_semantics.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "reefmap/core/parallelism.h"

namespace reefmap {

Status MapSemanticsOptions::Validate() const {
  if (!(match_distance_m > 0.0) || !std::isfinite(match_distance_m)) {
    return Status::Error("match_distance_m must be positive, got " +
                         std::to_string(match_distance_m));
  }
  if (!(max_radius_m >= 0.0) || !std::isfinite(max_radius_m)) {
    return Status::Error("max_radius_m must be finite and >= 0");
  }
  return Status::Ok();
}

MapSemanticsResult EvaluateMapSemantics(const MapCloud& map, const GroundTruthSurface& ground_truth,
                                        const ClassList& classes,
                                        const MapSemanticsOptions& options) {
  options.Validate().WithContext("map semantics options: ").ThrowIfError();
  classes.Validate().WithContext("map semantics: class list: ").ThrowIfError();
  const std::vector<int> index_of = ClassIndexTable(classes);
  const std::size_t n = map.elements.size();

  // Nearest triangle per element (parallel), then the sequential, deterministic tally.
  std::vector<ClosestSurfacePoint> matches(n);
  ParallelFor(0, static_cast<int>(n), 256, 0, [&](int i) {
    const MapElement& e = map.elements[i];
    if (!e.p_W.allFinite()) return;
    const bool unoriented = !(e.n_W.allFinite() && e.n_W.norm() > 0.5f);
    const double extent = options.add_element_radius && unoriented && std::isfinite(e.radius_m)
                              ? std::clamp(static_cast<double>(e.radius_m), 0.0, options.max_radius_m)
                              : 0.0;
    matches[i] = ground_truth.ClosestObserved(e.p_W.cast<double>(), options.match_distance_m + extent);
  });

  MapSemanticsResult result;
  result.unmatched_area_m2_by_label.assign(classes.size(), 0.0);
  ConfusionMatrix per_element(classes.size()), area_weighted(classes.size());
  for (std::size_t i = 0; i < n; ++i) {
    const MapElement& e = map.elements[i];
    if (!e.p_W.allFinite()) {
      ++result.num_invalid_elements;
      continue;
    }
    ++result.num_elements;
    if (!matches[i].found) {
      ++result.num_unmatched;
      if (std::isfinite(e.area_m2)) {
        result.unmatched_area_m2 += e.area_m2;
        const int label = LookupClassIndex(index_of, e.label);
        if (label >= 0) result.unmatched_area_m2_by_label[label] += e.area_m2;
      }
      continue;
    }
    const int truth =
        LookupClassIndex(index_of, ground_truth.mesh().class_ids[matches[i].triangle]);
    if (truth < 0) {
      ++result.num_unlisted_truth;
      continue;
    }
    const int predicted = LookupClassIndex(index_of, e.label);
    const std::size_t column =
        predicted < 0 ? per_element.no_prediction() : static_cast<std::size_t>(predicted);
    per_element.Add(truth, column, 1.0);
    area_weighted.Add(truth, column, std::isfinite(e.area_m2) ? e.area_m2 : 0.0);  // NaN: no weight
    ++result.num_matched;
  }
  result.per_element = ScoreConfusion(per_element);
  result.area_weighted = ScoreConfusion(area_weighted);
  return result;
}

}  // namespace reefmap
