#include "reefmap/experiments/score_map.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <random>

#include "reefmap/datasets/mesh_io/ply_mesh.h"
#include "reefmap/eval/geometry/geometry_metrics.h"
#include "reefmap/eval/geometry/ground_truth_surface.h"
#include "reefmap/eval/geometry/mesh_distance.h"
#include "reefmap/eval/semantics/class_area.h"
#include "reefmap/eval/semantics/map_semantics.h"
#include "reefmap/eval/trajectory/trajectory_metrics.h"
#include "reefmap/experiments/evaluation_options.h"
#include "reefmap/experiments/generate/observed_surface.h"

namespace reefmap {
namespace fs = std::filesystem;

namespace {

bool Wants(const ScoringRequest& request, const std::string& group) {
  return std::find(request.metrics.begin(), request.metrics.end(), group) != request.metrics.end();
}

std::string Fixed(double v, int decimals) {
  char text[64];
  std::snprintf(text, sizeof(text), "%.*f", decimals, v);
  return text;
}

// With SE(3) alignment, a trajectory whose scale is off: Sim(3) fits it far better.
void CheckTrajectoryScale(const TrajectoryEstimate& trajectory, const AteOptions& options,
                          const AteResult& ate, std::vector<std::string>* warnings) {
  if (options.alignment != TrajectoryAlignment::kSE3) return;
  AteOptions sim3 = options;
  sim3.alignment = TrajectoryAlignment::kSim3;
  const AteResult fit = ComputeAte(trajectory.ground_truth, trajectory.estimate, sim3);
  const double se3_m = ate.translation_error_m.rmse, sim3_m = fit.translation_error_m.rmse;
  if (se3_m > 1e-3 && sim3_m < 0.5 * se3_m && std::abs(fit.scale - 1.0) > 0.02) {
    warnings->push_back("trajectory: its scale is off — Sim(3) alignment fits it with scale " +
                        Fixed(fit.scale, 4) + " (the estimate is " + Fixed(1.0 / fit.scale, 3) +
                        "× the ground truth's size) and ATE " + Fixed(sim3_m, 4) + " m against " +
                        Fixed(se3_m, 4) + " m with SE(3); a monocular system or other units? "
                        "evaluation.trajectory.alignment: sim3 scores it up to scale");
  }
}

}  // namespace

std::vector<std::string> ScoreMap(const MapCloud& cloud, const TrajectoryEstimate& trajectory,
                                  const fs::path& sequence, const SequenceInfo& info,
                                  const ScoringRequest& request, MetricsReport* report,
                                  const GroundTruthSurface* loaded_truth) {
  std::vector<std::string> warnings;
  const EvaluationOptions scoring =
      ReadEvaluationOptions(request.evaluation, request.evaluation_source);
  if (ScoresTheMap(request, info)) {
    // Accuracy against the whole scene, completeness and class area of the part the cameras saw.
    std::optional<GroundTruthSurface> own_truth;
    if (!loaded_truth) own_truth.emplace(LoadGroundTruthSurface(sequence, info.scene_mesh));
    const GroundTruthSurface& truth = loaded_truth ? *loaded_truth : *own_truth;
    // One generator per metric: class areas must not change when geometry is (not) evaluated.
    if (Wants(request, "geometry")) {
      std::mt19937_64 rng(request.seed);
      report->geometry = EvaluateGeometry(cloud, truth, scoring.geometry, rng);
    }
    if (info.classes.size() >= 2 && Wants(request, "semantics")) {
      report->map_semantics = EvaluateMapSemantics(cloud, truth, info.classes, scoring.semantics);
    }
    if (info.classes.size() >= 2 && Wants(request, "class_area")) {
      std::mt19937_64 rng(request.seed ^ 0xC1A55A4EA0000000ull);
      report->class_area = EvaluateClassArea(cloud, truth, info.classes, scoring.class_area, rng);
    }
  }
  if (Wants(request, "trajectory") && trajectory.estimate.size() >= 3) {
    report->ate = ComputeAte(trajectory.ground_truth, trajectory.estimate, scoring.ate);
    report->rpe = ComputeRpe(trajectory.ground_truth, trajectory.estimate, scoring.rpe);
    CheckTrajectoryScale(trajectory, scoring.ate, *report->ate, &warnings);
  }
  return warnings;
}

bool ScoresTheMap(const ScoringRequest& request, const SequenceInfo& info) {
  return !info.scene_mesh.empty() && (Wants(request, "geometry") || Wants(request, "semantics") ||
                                      Wants(request, "class_area"));
}

MapFrameCheck CheckMapFrame(const MapCloud& cloud, const fs::path& scene_mesh,
                            const std::optional<SE3d>& T_W_C0) {
  const Scene scene = ReadPlyMesh(scene_mesh);
  return CheckMapFrame(cloud, MeshDistanceQuery(scene.mesh), T_W_C0);
}

MapFrameCheck CheckMapFrame(const MapCloud& cloud, const MeshDistanceQuery& query,
                            const std::optional<SE3d>& T_W_C0) {
  std::vector<Eigen::Vector3d> points;
  const std::size_t n = cloud.elements.size();
  const std::size_t wanted = std::min<std::size_t>(n, 2000);
  for (std::size_t k = 0; k < wanted; ++k) {
    const Eigen::Vector3d p = cloud.elements[k * n / wanted].p_W.cast<double>();
    if (p.allFinite()) points.push_back(p);
  }
  const auto median_after = [&](const auto& transform) {
    std::vector<double> d;
    d.reserve(points.size());
    for (const Eigen::Vector3d& p : points) d.push_back(query.Closest(transform(p)).distance_m);
    if (d.empty()) return 0.0;
    std::nth_element(d.begin(), d.begin() + d.size() / 2, d.end());
    return d[d.size() / 2];
  };
  MapFrameCheck check;
  check.median_distance_m = median_after([](const Eigen::Vector3d& p) { return p; });

  struct Candidate {
    bool camera, millimetres, flip_y;
  };
  double best = check.median_distance_m;
  for (int mask = 1; mask < 8; ++mask) {
    const Candidate c{(mask & 1) != 0, (mask & 2) != 0, (mask & 4) != 0};
    if (c.camera && !T_W_C0) continue;
    const double median = median_after([&](const Eigen::Vector3d& p) {
      Eigen::Vector3d q = c.millimetres ? Eigen::Vector3d(p / 1000.0) : p;
      if (c.flip_y) q.y() = -q.y();
      return c.camera ? Eigen::Vector3d(*T_W_C0 * q) : q;
    });
    if (median < best) {
      best = median;
      std::string name;
      const auto add = [&](const char* what) { name += (name.empty() ? "" : " and ") + std::string(what); };
      if (c.millimetres) add("reading it as millimetres (p / 1000)");
      if (c.flip_y) add("flipping y (ICL-NUIM's y axis: y → −y)");
      if (c.camera) add("taking it as the first camera's frame (p_W = T_W_C0 · p)");
      check.better_transform = name;
    }
  }
  // A map this close is in the scene's frame and units: shrinking it a thousandfold towards the
  // origin can only look better by chance (a floor through the origin).
  if (check.median_distance_m > kFrameCheckMinDistance_m && best < 0.25 * check.median_distance_m) {
    check.better_median_distance_m = best;
  } else {
    check.better_transform.clear();
  }
  return check;
}

std::vector<StampedPose> ReadGroundTruthTrajectory(const SequenceInfo& info) {
  if (info.ground_truth_file.empty()) return {};
  return ReadTumTrajectory(info.ground_truth_file);
}

}  // namespace reefmap
