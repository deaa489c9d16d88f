#include "reefmap/core/posegraph/pose_graph_optimizer.h"

#include <chrono>
#include <cmath>
#include <vector>

#include <ceres/ceres.h>

namespace reefmap {
namespace {

// r = [ (t̂_ab − t_ab) / σ_t ; 2·vec(q_ab⁻¹ · q̂_ab) / σ_r ] with q̂_ab = q_a⁻¹ q_b and
// t̂_ab = q_a⁻¹ (t_b − t_a): the pose-graph residual of Ceres' slam/pose_graph_3d example.
struct RelativePoseError {
  RelativePoseError(const SE3d& T_a_b, double translation_sigma_m, double rotation_sigma_rad)
      : q_ab(T_a_b.linear()),
        t_ab(T_a_b.translation()),
        inv_sigma_t(1.0 / translation_sigma_m),
        inv_sigma_r(1.0 / rotation_sigma_rad) {
    q_ab.normalize();
  }

  template <typename T>
  bool operator()(const T* q_a_ptr, const T* t_a_ptr, const T* q_b_ptr, const T* t_b_ptr,
                  T* residual_ptr) const {
    const Eigen::Map<const Eigen::Quaternion<T>> q_a(q_a_ptr), q_b(q_b_ptr);
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> t_a(t_a_ptr), t_b(t_b_ptr);
    const Eigen::Quaternion<T> q_a_inv = q_a.conjugate();
    const Eigen::Quaternion<T> q_ab_est = q_a_inv * q_b;
    const Eigen::Matrix<T, 3, 1> t_ab_est = q_a_inv * (t_b - t_a);
    const Eigen::Quaternion<T> dq = q_ab.template cast<T>().conjugate() * q_ab_est;
    Eigen::Map<Eigen::Matrix<T, 6, 1>> r(residual_ptr);
    r.template head<3>() = (t_ab_est - t_ab.template cast<T>()) * T(inv_sigma_t);
    r.template tail<3>() = dq.vec() * T(2.0 * inv_sigma_r);
    return true;
  }

  Eigen::Quaterniond q_ab;
  Eigen::Vector3d t_ab;
  double inv_sigma_t, inv_sigma_r;
};

}  // namespace

Status PoseGraphOptimizerOptions::Validate() const {
  if (max_iterations < 1) return Status::Error("max_iterations must be >= 1");
  if (!(function_tolerance > 0.0 && function_tolerance < 1.0)) {
    return Status::Error("function_tolerance must be in (0, 1)");
  }
  if (!(loop_huber_sigma >= 0.0 && std::isfinite(loop_huber_sigma))) {
    return Status::Error("loop_huber_sigma must be >= 0");
  }
  if (num_threads < 1) return Status::Error("num_threads must be >= 1");
  return Status::Ok();
}

PoseGraphSummary OptimizePoseGraph(const PoseGraphOptimizerOptions& options, KeyframeGraph* graph) {
  PoseGraphSummary summary;
  summary.num_keyframes = graph->size();
  summary.num_edges = graph->edges().size();
  if (graph->size() < 2 || graph->edges().empty()) return summary;
  const auto start = std::chrono::steady_clock::now();

  const std::size_t n = graph->size();
  std::vector<Eigen::Quaterniond> q(n);
  std::vector<Eigen::Vector3d> t(n);
  for (std::size_t k = 0; k < n; ++k) {
    q[k] = Eigen::Quaterniond((*graph)[k].T_W_K.linear()).normalized();
    t[k] = (*graph)[k].T_W_K.translation();
  }

  ceres::Problem problem;
  ceres::Manifold* quaternion_manifold = new ceres::EigenQuaternionManifold;  // owned by problem
  std::vector<std::uint8_t> used(n, 0);
  for (const PoseGraphEdge& e : graph->edges()) {
    auto* cost = new ceres::AutoDiffCostFunction<RelativePoseError, 6, 4, 3, 4, 3>(
        new RelativePoseError(e.T_from_to, e.translation_sigma_m, e.rotation_sigma_rad));
    ceres::LossFunction* loss = nullptr;
    if (e.type == EdgeType::kLoop && options.loop_huber_sigma > 0.0) {
      loss = new ceres::HuberLoss(options.loop_huber_sigma);
    }
    problem.AddResidualBlock(cost, loss, q[e.from].coeffs().data(), t[e.from].data(),
                             q[e.to].coeffs().data(), t[e.to].data());
    used[e.from] = used[e.to] = 1;
  }
  for (std::size_t k = 0; k < n; ++k) {
    if (used[k]) problem.SetManifold(q[k].coeffs().data(), quaternion_manifold);
  }
  if (used[0]) {
    problem.SetParameterBlockConstant(q[0].coeffs().data());
    problem.SetParameterBlockConstant(t[0].data());
  }

  ceres::Solver::Options solver_options;
  solver_options.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  solver_options.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
  solver_options.max_num_iterations = options.max_iterations;
  solver_options.function_tolerance = options.function_tolerance;
  solver_options.num_threads = options.num_threads;
  solver_options.logging_type = ceres::SILENT;
  solver_options.minimizer_progress_to_stdout = false;
  ceres::Solver::Summary ceres_summary;
  ceres::Solve(solver_options, &problem, &ceres_summary);

  summary.solved = ceres_summary.IsSolutionUsable();
  summary.iterations = static_cast<int>(ceres_summary.iterations.size());
  summary.initial_cost = ceres_summary.initial_cost;
  summary.final_cost = ceres_summary.final_cost;
  summary.brief_report = ceres_summary.BriefReport();
  if (summary.solved) {
    for (std::size_t k = 0; k < n; ++k) {
      if (!used[k]) continue;
      (*graph)[k].T_W_K = MakeSE3(q[k].normalized().toRotationMatrix(), t[k]);
    }
  }
  summary.time_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

}  // namespace reefmap
