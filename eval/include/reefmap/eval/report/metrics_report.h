#pragma once
// All metrics of one run and their JSON form (metrics.json). The JSON serialisation of every
// result struct lives in metrics_report.cpp and nowhere else.
//
// Layout: one object per present metric ("geometry", "map_semantics", "frame_segmentation",
// "fusion" (semantics/fusion_gain.h: /fusion/gain = /fusion/map_miou − /fusion/frame_miou),
// "class_area", "runtime", "ate_input", "ate", "rpe", "navigation"); per-class entries are keyed by class
// name, thresholds by τ in metres ("0.01"), stages by stage name, so that JSON pointers such as
// "/geometry/thresholds/0.02/completeness" or "/map_semantics/area_weighted/mean_iou" name one
// number stably. NaN and infinity are written as null.

#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "reefmap/core/class_list.h"
#include "reefmap/eval/geometry/geometry_metrics.h"
#include "reefmap/eval/navigation/navigation_metrics.h"
#include "reefmap/eval/runtime/runtime_metrics.h"
#include "reefmap/eval/semantics/class_area.h"
#include "reefmap/eval/semantics/frame_segmentation.h"
#include "reefmap/eval/semantics/fusion_gain.h"
#include "reefmap/eval/semantics/map_semantics.h"
#include "reefmap/eval/trajectory/trajectory_metrics.h"

namespace reefmap {

struct NavigationMetrics {
  std::optional<TrackingErrorResult> altitude;            // terrain following
  std::optional<TrackingErrorResult> following_distance;  // diver following
  std::optional<double> diver_in_view_fraction;
};

struct MetricsReport {
  ClassList classes;  // names the per-class entries of the semantic metrics
  std::optional<GeometryResult> geometry;
  std::optional<MapSemanticsResult> map_semantics;
  std::optional<FrameSegmentationResult> frame_segmentation;
  std::optional<FusionGainResult> fusion;
  std::optional<ClassAreaResult> class_area;
  std::optional<RuntimeResult> runtime;
  // ATE of the poses the mapper was given (its input trajectory, every integrated frame).
  std::optional<AteResult> ate_input;
  // ATE and RPE of a pose-graph mapper's keyframes after its last optimisation; absent for
  // mappers without keyframes (they map with the input poses, whose error is ate_input).
  std::optional<AteResult> ate;
  std::optional<RpeResult> rpe;
  std::optional<NavigationMetrics> navigation;
};

// The report as JSON text (2-space indent, trailing newline).
std::string MetricsToJson(const MetricsReport& report);

// Writes MetricsToJson atomically; throws InputError naming the file when it cannot be written.
void WriteMetricsJson(const std::filesystem::path& file, const MetricsReport& report);

// Every number of a metrics JSON text as (JSON pointer, value), in pointer order; null leaves
// become NaN, strings are skipped. What a table column picks its values from. Throws
// InputError naming `source` when the text is not valid JSON.
std::vector<std::pair<std::string, double>> FlattenMetricsJson(const std::string& json_text,
                                                               const std::string& source);

}  // namespace reefmap
