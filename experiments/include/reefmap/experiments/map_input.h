#pragma once
// Maps and trajectories made by other systems, made ready for scoring against a sequence
// (`reefmap evaluate`, external methods in experiment configs): the files are read, the labels
// mapped onto the sequence's classes, meshes turned into surface samples, and the map checked
// against the scene; InputReport (metrics.json "input") records what was read.
//
// Elements (how each kind meets the metrics, geometry_metrics.h):
//   points    one element each, a disc of its radius about its normal, a ball of its radius
//             without one, or a bare point without a radius. A point with neither radius nor
//             area stands for d² of surface, d the cloud's median nearest-neighbour spacing
//             (so area-weighted semantics weigh every point alike and class_area's element_sum
//             adds up to about the area of an evenly spaced cloud).
//   meshes    their surface, sampled at the evaluation's surface density
//             (evaluation.geometry.sampling; mesh_cloud.h SampleMeshSurface): every sample a
//             disc of area 1/ρ on its face, so precision is the fraction of the mesh's area
//             within τ of the scene, completeness the scene within τ of the mesh, accuracy the
//             distribution of distances over the mesh's area; labels per face, else per vertex
//             (the nearest corner of each sample).
//   octrees   one element per occupied leaf, a ball of half its edge (as the OctoMap mapper's
//             cells), area its face.
//
// Labels: with a class map (the segmentation class_map format, {7: sand, 12: rock, 0: ignore}),
// each id the file holds is translated to the sequence class it names, `ignore` to unknown; an
// id the class map does not name is an error naming the element, unless ignore_unmapped_ids
// (then unknown). Without a class map the ids must be the sequence's class ids (or 65535,
// unknown), with the same rule. On a sequence without classes labels are read but not used.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "reefmap/core/class_list.h"
#include "reefmap/core/mapping/mapper.h"
#include "reefmap/datasets/io/tum_files.h"
#include "reefmap/datasets/sequence_reader.h"
#include "reefmap/eval/report/metrics_report.h"
#include "reefmap/experiments/evaluation_options.h"
#include "reefmap/experiments/score_map.h"

namespace reefmap {

struct MapInputOptions {
  std::string label_field;              // map_file.h; empty: the default names
  std::filesystem::path class_map;      // empty: the file's ids are the sequence's class ids
  bool ignore_unmapped_ids = false;
  // A map whose element centres lie farther than this from the scene (median) is an error
  // naming the file ("wrong frame or units?"); ≤ 0 or infinity: no limit.
  double max_median_distance_m = 0.5;
  std::uint64_t seed = 1;               // mesh surface samples
};

struct MapInput {
  MapCloud cloud;
  InputReport report;  // fields of the map part; warnings of the frame check
};

// Reads `file` for scoring on the sequence `info`. Throws InputError naming the file for every
// problem of map_file.h, a bad class map or label, and (when the sequence has a scene mesh) a
// map whose median distance to the scene exceeds options.max_median_distance_m — with the
// transform that would bring it closer, when one of CheckMapFrame's does. A transform that
// brings a map within the limit 4× closer is a warning.
// `truth`: the sequence's ground-truth surface when the caller has it (the frame check then
// uses its mesh query instead of reading scene.ply again).
MapInput LoadMapInput(const std::filesystem::path& file, const SequenceInfo& info,
                      const EvaluationOptions& scoring, const MapInputOptions& options,
                      const GroundTruthSurface* truth = nullptr);

// Reads a TUM trajectory of another system (T_W_C per line, as groundtruth.txt; a SLAM
// system's keyframe trajectory is one too) and pairs it with the sequence's ground truth as
// its file holds it: `time_offset_s` is added to its stamps (evaluate_ate.py's --offset).
// Throws InputError naming the file when it cannot be read, has fewer than 3 poses, the
// sequence has no ground-truth trajectory, or fewer than 3 of its stamps lie within
// evaluation.trajectory.max_time_difference_s of a ground-truth stamp ("no overlapping stamps").
TrajectoryEstimate LoadTrajectoryInput(const std::filesystem::path& file, const SequenceInfo& info,
                                       const EvaluationOptions& scoring, double time_offset_s);

// The files of one map (and trajectory) of another system.
struct MapFiles {
  std::filesystem::path map;
  std::filesystem::path trajectory;  // empty: none
  double time_offset_s = 0.0;        // added to the trajectory's stamps
  MapInputOptions options;           // its seed is ScoringRequest::seed's
};

// Everything `reefmap evaluate` and an external method's run do with the files: reads them
// (LoadMapInput, LoadTrajectoryInput), scores them with ScoreMap, and records what was read
// and every warning in report.input. `cloud` is the map as scored (meshes: their samples). A
// file without a label field on a sequence with classes is not scored for semantics and
// class_area (a warning says so) rather than scored as all unknown.
struct FileScoring {
  MetricsReport report;
  MapCloud cloud;
  TrajectoryEstimate trajectory;
};
FileScoring ScoreMapFiles(const MapFiles& files, const std::filesystem::path& sequence,
                          const SequenceInfo& info, const ScoringRequest& request);

}  // namespace reefmap
