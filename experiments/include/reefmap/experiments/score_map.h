#pragma once
// Scoring one map against one sequence: the single code path of `reefmap run` (a mapper's
// exported cloud and its keyframes), `reefmap evaluate` and external methods (files of another
// system), so that the same map and trajectory get the same numbers however they arrive.
//
// Also the checks a map made elsewhere gets before it is scored (CheckMapFrame): how far it lies
// from the scene, and whether a transform users commonly get wrong brings it much closer.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "reefmap/core/mapping/mapper.h"
#include "reefmap/datasets/io/tum_files.h"
#include "reefmap/datasets/sequence_reader.h"
#include "reefmap/eval/geometry/ground_truth_surface.h"
#include "reefmap/eval/geometry/mesh_distance.h"
#include "reefmap/eval/report/metrics_report.h"

namespace reefmap {

struct ScoringRequest {
  // Metric groups (KnownMetricGroups()); geometry, semantics, class_area and trajectory are
  // scored here, the others (runtime, memory) belong to the mapping.
  std::vector<std::string> metrics;
  YAML::Node evaluation;  // the evaluation block (evaluation_options.h); null = defaults
  std::filesystem::path evaluation_source = "evaluation";  // names the block in errors
  std::uint64_t seed = 1;  // draws the completeness and class-area samples
};

// A method's own trajectory and the ground truth it is compared with (associated by stamp).
struct TrajectoryEstimate {
  std::vector<StampedPose> estimate;      // keyframes after optimisation, another system's poses
  std::vector<StampedPose> ground_truth;
};

// Scores `cloud` (and `trajectory`) against the sequence `sequence` (opened as `info`) into
// `report`: geometry, map_semantics and class_area when the sequence has a scene mesh (the
// semantic ones with at least two classes), ate and rpe when the estimate has at least 3 poses.
// Returns warnings: with SE(3) alignment, a trajectory that Sim(3) fits far better (its scale
// is off: a monocular system or other units). Throws InputError for an invalid evaluation block,
// a missing observed surface or a trajectory without associated poses.
// `truth`: the sequence's ground-truth surface when the caller has loaded it already
// (LoadGroundTruthSurface); null loads it here when a map metric is wanted.
std::vector<std::string> ScoreMap(const MapCloud& cloud, const TrajectoryEstimate& trajectory,
                                  const std::filesystem::path& sequence, const SequenceInfo& info,
                                  const ScoringRequest& request, MetricsReport* report,
                                  const GroundTruthSurface* truth = nullptr);

// Whether ScoreMap scores the map itself for `request` on `info` (a scene mesh and one of the
// geometry, semantics or class_area groups), and so needs the ground-truth surface.
bool ScoresTheMap(const ScoringRequest& request, const SequenceInfo& info);

// Where a map lies relative to the scene (every scene.ply triangle).
inline constexpr double kFrameCheckMinDistance_m = 0.05;
struct MapFrameCheck {
  double median_distance_m = 0.0;  // element centres (up to 2000, spread evenly) → scene
  // The transform (among the common mistakes below) with the smallest median distance, and that
  // distance; empty when none is at least 4× closer than the map as given, or the map as given
  // lies within kFrameCheckMinDistance_m (median) of the scene.
  std::string better_transform;
  double better_median_distance_m = 0.0;
};

// The transforms tried: the map in the camera frame of the first ground-truth pose instead of
// the world frame (p_W = T_W_C0 · p), in millimetres instead of metres (p / 1000), with
// ICL-NUIM's y axis flipped (y → −y), and their combinations. `T_W_C0` absent: the camera-frame
// ones are skipped. Throws InputError when the scene mesh cannot be read.
MapFrameCheck CheckMapFrame(const MapCloud& cloud, const MeshDistanceQuery& scene,
                            const std::optional<SE3d>& T_W_C0);
// The same against the scene mesh file (read here).
MapFrameCheck CheckMapFrame(const MapCloud& cloud, const std::filesystem::path& scene_mesh,
                            const std::optional<SE3d>& T_W_C0);

// The sequence's ground-truth trajectory as its file holds it (TUM's raw poses, what the
// TUM tools associate with), or empty when the sequence has none.
std::vector<StampedPose> ReadGroundTruthTrajectory(const SequenceInfo& info);

}  // namespace reefmap
