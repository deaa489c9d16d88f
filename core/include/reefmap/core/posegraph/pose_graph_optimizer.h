#pragma once
// Pose-graph optimisation of the keyframe poses with Ceres: SE(3) relative-pose residuals
// (translation and quaternion error, each scaled by its edge's σ), quaternions on Ceres'
// EigenQuaternionManifold, sparse Cholesky through SuiteSparse. The first keyframe is held fixed
// (it anchors the gauge freedom).

#include <cstddef>
#include <string>

#include "reefmap/core/posegraph/keyframe_graph.h"
#include "reefmap/core/status.h"

namespace reefmap {

struct PoseGraphOptimizerOptions {
  int max_iterations = 50;           // Levenberg–Marquardt iterations
  double function_tolerance = 1e-9;  // relative cost change that stops the solver
  // Huber threshold (in σ units) on loop edges so that a wrong loop cannot wreck the graph;
  // 0 disables the robust loss.
  double loop_huber_sigma = 3.0;
  int num_threads = 1;  // Ceres threads

  Status Validate() const;
};

struct PoseGraphSummary {
  bool solved = false;  // Ceres reported a usable solution
  int iterations = 0;
  double initial_cost = 0.0;  // ½ Σ squared whitened residuals
  double final_cost = 0.0;
  double time_ms = 0.0;
  std::size_t num_keyframes = 0;
  std::size_t num_edges = 0;
  std::string brief_report;  // ceres::Solver::Summary::BriefReport()
};

// Optimises graph->keyframes()[*].T_W_K in place from its edges. Keyframes without edges keep
// their poses. A graph with fewer than two keyframes or no edges is left unchanged.
PoseGraphSummary OptimizePoseGraph(const PoseGraphOptimizerOptions& options, KeyframeGraph* graph);

}  // namespace reefmap
