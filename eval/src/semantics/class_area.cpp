#include "reefmap/eval/semantics/class_area.h"

#include <cmath>
#include <cstdint>
#include <limits>

#include "reefmap/core/parallelism.h"
#include "reefmap/eval/geometry/geometry_metrics.h"
#include "reefmap/eval/geometry/point_hash_grid.h"
#include "reefmap/eval/semantics/confusion_matrix.h"

namespace reefmap {

Status ClassAreaOptions::Validate() const {
  if (!(coverage_threshold_m > 0.0) || !std::isfinite(coverage_threshold_m)) {
    return Status::Error("coverage_threshold_m must be finite and > 0");
  }
  if (!(max_disc_radius_m >= 0.0) || !std::isfinite(max_disc_radius_m)) {
    return Status::Error("max_disc_radius_m must be finite and >= 0");
  }
  return sampling.Validate().WithContext("sampling.");
}

namespace {

// Adds `area` to the label's class (or to the unlabelled area).
void AddArea(const std::vector<int>& index_of, std::uint16_t label, double area,
             ClassAreaResult* result) {
  const int c = LookupClassIndex(index_of, label);
  if (c < 0) {
    result->map_unlabelled_area_m2 += area;
  } else {
    result->classes[c].map_area_m2 += area;
    result->map_labelled_area_m2 += area;
  }
}

void SumElementAreas(const MapCloud& map, const std::vector<int>& index_of, ClassAreaResult* result) {
  for (const MapElement& e : map.elements) {
    if (!e.p_W.allFinite() || !std::isfinite(e.area_m2)) continue;
    AddArea(index_of, e.label, e.area_m2, result);
  }
}

void MeasureCoverage(const MapCloud& map, const GroundTruthSurface& ground_truth,
                     const ClassAreaOptions& options, const std::vector<int>& index_of,
                     std::mt19937_64& rng, ClassAreaResult* result) {
  const SurfaceSamples samples = SampleObservedSurface(ground_truth, options.sampling, rng);
  if (samples.points.empty()) return;
  const ElementDiscs discs = CollectElementDiscs(map, true, options.max_disc_radius_m);
  const PointHashGrid grid(discs.centres, discs.normals, discs.radii,
                           options.coverage_threshold_m);
  const double sample_area = samples.area_m2 / static_cast<double>(samples.points.size());
  std::vector<std::int64_t> nearest(samples.points.size(), -1);
ParallelFor(0, static_cast<int>(samples.points.size()), 256, 0, [&](int i) {
    std::size_t k = 0;
    if (std::isfinite(grid.NearestDistance(samples.points[i], options.coverage_threshold_m, &k))) {
      nearest[i] = static_cast<std::int64_t>(discs.element[k]);
    }
  });
  for (std::int64_t e : nearest) {
    if (e >= 0) AddArea(index_of, map.elements[e].label, sample_area, result);
  }
}

}  // namespace

ClassAreaResult EvaluateClassArea(const MapCloud& map, const GroundTruthSurface& ground_truth,
                                  const ClassList& classes) {
  ClassAreaOptions options;
  options.method = ClassAreaMethod::kElementSum;
  std::mt19937_64 unused(0);
  return EvaluateClassArea(map, ground_truth, classes, options, unused);
}

ClassAreaResult EvaluateClassArea(const MapCloud& map, const GroundTruthSurface& ground_truth,
                                  const ClassList& classes, const ClassAreaOptions& options,
                                  std::mt19937_64& rng) {
  classes.Validate().WithContext("class area: class list: ").ThrowIfError();
  options.Validate().WithContext("class area options: ").ThrowIfError();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<int> index_of = ClassIndexTable(classes);
  ClassAreaResult result;
  result.classes.resize(classes.size());
  for (std::size_t c = 0; c < classes.size(); ++c) {
    result.classes[c].id = classes[c].id;
    result.classes[c].name = classes[c].name;
  }

  if (options.method == ClassAreaMethod::kElementSum) {
    SumElementAreas(map, index_of, &result);
  } else {
    MeasureCoverage(map, ground_truth, options, index_of, rng, &result);
  }
  const TriangleMesh& mesh = ground_truth.mesh();
  for (std::size_t t = 0; t < mesh.num_triangles(); ++t) {
    if (!ground_truth.IsObserved(t)) continue;
    const int c = LookupClassIndex(index_of, mesh.class_ids[t]);
    if (c < 0) continue;
    result.classes[c].gt_area_m2 += ground_truth.ObservedArea(t);
    result.gt_observed_area_m2 += ground_truth.ObservedArea(t);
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
