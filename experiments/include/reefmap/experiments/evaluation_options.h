#pragma once
// The `evaluation:` block of an experiment config: how maps are scored. Every key is optional;
// the defaults are eval's.
//
//   evaluation:
//     geometry: {thresholds_m: [0.01, 0.02, 0.05], completeness_elements: extent,   # or centres
//                precision_elements: extent, extent_samples: 32,                  # or centres
//                max_disc_radius_m: 0.25, sampling: {density_per_m2: 5e4, max_samples: 4000000}}
//     semantics: {match_distance_m: 0.05, add_element_radius: true, max_radius_m: 0.25}
//     class_area: {method: coverage, coverage_threshold_m: 0.05, max_disc_radius_m: 0.25}  # or element_sum
//     fusion: {max_frames: 20, match_distance_m: 0.05, max_disc_radius_m: 0.25}  # fusion gain
//     trajectory: {alignment: se3, max_time_difference_s: 0.02,                          # or sim3, none
//                  rpe: {pairing: associated, delta: 1, delta_unit: frames,               # or evaluate_rpe; seconds
//                        max_delta_deviation_s: 0.05}}
//   (trajectory: how ATE and RPE are computed, eval/trajectory/trajectory_metrics.h)
//
// A non-empty block enters each run's resolved config (and hash): changing how runs are scored
// re-runs them rather than mixing scores.

#include <filesystem>
#include <string>

#include <yaml-cpp/yaml.h>

#include "reefmap/eval/geometry/geometry_metrics.h"
#include "reefmap/eval/semantics/class_area.h"
#include "reefmap/eval/semantics/fusion_gain.h"
#include "reefmap/eval/semantics/map_semantics.h"
#include "reefmap/eval/trajectory/trajectory_metrics.h"

namespace reefmap {

struct EvaluationOptions {
  GeometryOptions geometry;
  MapSemanticsOptions semantics;
  ClassAreaOptions class_area;
  AteOptions ate;  // evaluation.trajectory
  RpeOptions rpe;  // evaluation.trajectory.rpe (its max_time_difference_s is the ATE's)
  FusionGainOptions fusion;
};

// Reads (null = defaults) and validates the block; errors name the file, key and line.
// `resolved` (optional) receives every field.
EvaluationOptions ReadEvaluationOptions(const YAML::Node& block, const std::filesystem::path& file,
                                        YAML::Node* resolved = nullptr);

}  // namespace reefmap
