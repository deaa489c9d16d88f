#pragma once
// All metrics of one run and their JSON form (metrics.json). The JSON serialisation of every
// result struct lives in metrics_report.cpp and nowhere else.
//
// Layout: one object per present metric ("geometry", "map_semantics", "frame_segmentation",
// "fusion" (semantics/fusion_gain.h: /fusion/gain = /fusion/map_miou − /fusion/frame_miou),
// "class_area", "runtime", "ate_input", "ate", "rpe", "navigation"), and "input" for a map scored
// from files (`reefmap evaluate`, external methods): what was read; per-class entries are keyed by class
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

// What was read to score a map made elsewhere (metrics.json "input"): the map file, its
// labels, the trajectory file and the warnings of the frame and scale checks.
struct InputReport {
  std::string map_file;
  std::string map_format;                 // e.g. "PLY binary_little_endian"
  std::string map_kind;                   // points | mesh | octree
  std::size_t num_file_elements = 0;      // points, mesh vertices or occupied leaves
  std::size_t num_faces = 0;              // meshes: triangles (after splitting polygons)
  std::size_t num_elements = 0;           // elements scored (meshes: surface samples)
  double mesh_area_m2 = 0.0;              // meshes
  double mesh_sample_density_per_m2 = 0.0;
  double point_area_m2 = 0.0;             // points without radius or area: the area each got
  std::vector<std::string> fields_found, fields_ignored;
  std::string label_field;                // empty: no labels
  std::string labels_on;                  // elements | vertices | faces | none
  std::string class_map;                  // empty: ids are the sequence's class ids
  std::size_t num_labelled = 0;           // elements with a class after mapping
  std::size_t num_ignored_labels = 0;     // ids the class map maps to ignore
  std::size_t num_unmapped_labels = 0;    // ids left unknown by ignore_unmapped_ids
  double median_distance_m = 0.0;         // element centre → scene mesh (NaN: no mesh)
  std::string trajectory_file;            // empty: none
  std::size_t num_trajectory_poses = 0;
  double trajectory_time_offset_s = 0.0;  // added to the trajectory's stamps
  std::vector<std::string> warnings;      // frame-convention, scale, label notes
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
  std::optional<InputReport> input;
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
