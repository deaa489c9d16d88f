#include "reefmap/experiments/evaluation_options.h"

#include "reefmap/core/status.h"
#include "reefmap/experiments/options_binding.h"
#include "options/option_bindings.h"
#include "reefmap/datasets/io/yaml_load.h"

namespace reefmap {
namespace {

void Bind(FieldBinder& b, SurfaceSamplingOptions& o) {
  b.Field("density_per_m2", o.density_per_m2);
  b.Field("max_samples", o.max_samples);
}

void Bind(FieldBinder& b, EvaluationOptions& o) {
  b.Nested("geometry", [&](FieldBinder& g) {
    g.Field("thresholds_m", o.geometry.thresholds_m);
    g.Enum("completeness_elements", o.geometry.completeness_elements);
    g.Field("max_disc_radius_m", o.geometry.max_disc_radius_m);
    g.Enum("precision_elements", o.geometry.precision_elements);
    g.Field("extent_samples", o.geometry.extent_samples);
    g.Nested("sampling", [&](FieldBinder& s) { Bind(s, o.geometry.sampling); });
  });
  b.Nested("semantics", [&](FieldBinder& s) {
    s.Field("match_distance_m", o.semantics.match_distance_m);
    s.Field("add_element_radius", o.semantics.add_element_radius);
    s.Field("max_radius_m", o.semantics.max_radius_m);
  });
  b.Nested("class_area", [&](FieldBinder& c) {
    c.Enum("method", o.class_area.method);
    c.Field("coverage_threshold_m", o.class_area.coverage_threshold_m);
    c.Field("max_disc_radius_m", o.class_area.max_disc_radius_m);
    c.Nested("sampling", [&](FieldBinder& s) { Bind(s, o.class_area.sampling); });
  });
  b.Nested("fusion", [&](FieldBinder& f) {
    f.Field("max_frames", o.fusion.max_frames);
    f.Field("match_distance_m", o.fusion.match_distance_m);
    f.Field("max_disc_radius_m", o.fusion.max_disc_radius_m);
  });
  b.Nested("trajectory", [&](FieldBinder& t) {
    t.Enum("alignment", o.ate.alignment);
    t.Field("max_time_difference_s", o.ate.max_time_difference_s);
    t.Nested("rpe", [&](FieldBinder& r) {
      r.Enum("pairing", o.rpe.pairing);
      r.Field("delta", o.rpe.delta);
      r.Enum("delta_unit", o.rpe.delta_unit);
      r.Field("max_delta_deviation_s", o.rpe.max_delta_deviation_s);
    });
  });
}

}  // namespace

EvaluationOptions ReadEvaluationOptions(const YAML::Node& block, const std::filesystem::path& file,
                                        YAML::Node* resolved) {
  EvaluationOptions o;
  const YAML::Node r = ReadOptions(block, file, "evaluation.", &o,
                                   [](FieldBinder& b, EvaluationOptions& e) { Bind(b, e); });
  const auto sub = [&](const char* key) {
    return block && block.IsMap() ? block[key] : YAML::Node();
  };
  ThrowIfInvalid(o.geometry.Validate(), file, sub("geometry"), "evaluation.geometry.");
  ThrowIfInvalid(o.semantics.Validate(), file, sub("semantics"), "evaluation.semantics.");
  ThrowIfInvalid(o.class_area.Validate(), file, sub("class_area"), "evaluation.class_area.");
  o.rpe.max_time_difference_s = o.ate.max_time_difference_s;
  ThrowIfInvalid(o.ate.Validate(), file, sub("trajectory"), "evaluation.trajectory.");
  ThrowIfInvalid(o.rpe.Validate(), file, sub("trajectory"), "evaluation.trajectory.rpe.");
  ThrowIfInvalid(o.fusion.Validate(), file, sub("fusion"), "evaluation.fusion.");
  if (resolved) *resolved = r;
  return o;
}

}  // namespace reefmap
