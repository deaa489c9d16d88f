#include "reefmap/eval/semantics/class_area.h"

#include <cmath>
#include <limits>

#include "reefmap/eval/semantics/confusion_matrix.h"

namespace reefmap {

ClassAreaResult EvaluateClassArea(const MapCloud& map, const GroundTruthSurface& ground_truth,
                                  const ClassList& classes) {
  classes.Validate().WithContext("class area: class list: ").ThrowIfError();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<int> index_of = ClassIndexTable(classes);
  ClassAreaResult result;
  result.classes.resize(classes.size());
  for (std::size_t c = 0; c < classes.size(); ++c) {
    result.classes[c].id = classes[c].id;
    result.classes[c].name = classes[c].name;
  }

  for (const MapElement& e : map.elements) {
    if (!e.p_W.allFinite() || !std::isfinite(e.area_m2)) continue;
    const int c = LookupClassIndex(index_of, e.label);
    if (c < 0) {
      result.map_unlabelled_area_m2 += e.area_m2;
    } else {
      result.classes[c].map_area_m2 += e.area_m2;
      result.map_labelled_area_m2 += e.area_m2;
    }
  }
  const TriangleMesh& mesh = ground_truth.mesh();
  for (std::size_t t = 0; t < mesh.num_triangles(); ++t) {
    if (!ground_truth.IsObserved(t)) continue;
    const int c = LookupClassIndex(index_of, mesh.class_ids[t]);
    if (c < 0) continue;
    result.classes[c].gt_area_m2 += ground_truth.triangle_areas_m2()[t];
    result.gt_observed_area_m2 += ground_truth.triangle_areas_m2()[t];
  }

  double relative_sum = 0.0;
  std::size_t relative_count = 0;
  for (ClassAreaEntry& entry : result.classes) {
    entry.error_m2 = entry.map_area_m2 - entry.gt_area_m2;
    entry.abs_error_m2 = std::abs(entry.error_m2);
    entry.relative_error = entry.gt_area_m2 > 0.0 ? entry.abs_error_m2 / entry.gt_area_m2 : nan;
    entry.map_fraction = result.map_labelled_area_m2 > 0.0
                             ? entry.map_area_m2 / result.map_labelled_area_m2
                             : nan;
    entry.gt_fraction =
        result.gt_observed_area_m2 > 0.0 ? entry.gt_area_m2 / result.gt_observed_area_m2 : nan;
    if (entry.gt_area_m2 > 0.0) {
      relative_sum += entry.relative_error;
      ++relative_count;
    }
  }
  result.mean_relative_error = relative_count > 0 ? relative_sum / relative_count : nan;
  return result;
}

}  // namespace reefmap
