#include "reefmap/core/navigation/nmpc.h"

#include <ceres/ceres.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "reefmap/core/option_checks.h"

namespace reefmap {

Status NmpcOptions::Validate() const {
  if (horizon_steps < 1 || horizon_steps > 200)
    return Status::Error("horizon_steps must be in [1, 200]");
  REEFMAP_RETURN_IF_ERROR(Positive(step_s, "step_s"));
  REEFMAP_RETURN_IF_ERROR(model.Validate().WithContext("model."));
  if (!state_weights.allFinite() || (state_weights.array() < 0.0).any())
    return Status::Error("state_weights must be finite and >= 0");
  if (!input_weights.allFinite() || (input_weights.array() < 0.0).any())
    return Status::Error("input_weights must be finite and >= 0");
  if (!terminal_weights.allFinite() || (terminal_weights.array() < 0.0).any())
    return Status::Error("terminal_weights must be finite and >= 0");
  if (!(max_roll_rad > 0.0 && max_roll_rad < M_PI / 2))
    return Status::Error("max_roll_rad must be in (0, pi/2)");
  if (!(max_pitch_rad > 0.0 && max_pitch_rad < M_PI / 2))
    return Status::Error("max_pitch_rad must be in (0, pi/2)");
  REEFMAP_RETURN_IF_ERROR(NonNegative(min_thrust_N, "min_thrust_N"));
  if (!(std::isfinite(max_thrust_N) && max_thrust_N > min_thrust_N))
    return Status::Error("max_thrust_N must be finite and > min_thrust_N");
  if (max_iterations < 1) return Status::Error("max_iterations must be >= 1");
  return Status::Ok();
}

// Single-shooting residual: simulates the horizon from x₀ under the 3N inputs.
// Layout per step k: 3 input residuals, then 9 state residuals of x_{k+1} (Q, or P for k+1 = N).
struct NmpcController::Residual {
  const NmpcOptions* options;
  MultirotorState x0;
  NmpcReference reference;
  MultirotorWeights sqrt_q, sqrt_p;
  Eigen::Vector3d sqrt_r;

  template <typename T>
  bool operator()(T const* const* parameters, T* residuals) const {
    const int n = options->horizon_steps;
    const T* u = parameters[0];
    T x[9], next[9];
    for (int i = 0; i < 9; ++i) x[i] = T(x0[i]);
    for (int k = 0; k < n; ++k) {
      const T* uk = u + 3 * k;
      T* r = residuals + 12 * k;
      for (int i = 0; i < 3; ++i) r[i] = T(sqrt_r[i]) * (uk[i] - T(reference.inputs[k][i]));
      MultirotorRk4Step(options->model, x, uk, options->step_s, next);
      const MultirotorWeights& w = k + 1 == n ? sqrt_p : sqrt_q;
      const MultirotorState& ref = reference.states[k + 1];
      for (int i = 0; i < 9; ++i) {
        x[i] = next[i];
        r[3 + i] = T(w[i]) * (x[i] - T(ref[i]));
      }
    }
    return true;
  }
};

NmpcController::NmpcController(const NmpcOptions& options) : options_(options) {}
NmpcController::~NmpcController() = default;

void NmpcController::Reset() { warm_start_.clear(); }

std::unique_ptr<ceres::CostFunction> NmpcController::MakeCostFunction(
    const MultirotorState& x0, const NmpcReference& reference, NmpcJacobian jacobian) const {
  const int n = options_.horizon_steps;
  if (static_cast<int>(reference.states.size()) != n + 1 ||
      static_cast<int>(reference.inputs.size()) != n) {
    throw InputError("NMPC reference must have horizon_steps + 1 = " + std::to_string(n + 1) +
                     " states and " + std::to_string(n) + " inputs (got " +
                     std::to_string(reference.states.size()) + " and " +
                     std::to_string(reference.inputs.size()) + ")");
  }
  auto* residual = new Residual{&options_,
                                x0,
                                reference,
                                options_.state_weights.cwiseSqrt(),
                                options_.terminal_weights.cwiseSqrt(),
                                options_.input_weights.cwiseSqrt()};
  if (jacobian == NmpcJacobian::kAutoDiff) {
    // Stride 10: derivatives are propagated for 10 inputs per pass (6 passes at N = 20).
    auto* cost = new ceres::DynamicAutoDiffCostFunction<Residual, 10>(residual);
    cost->AddParameterBlock(3 * n);
    cost->SetNumResiduals(12 * n);
    return std::unique_ptr<ceres::CostFunction>(cost);
  }
  auto* cost = new ceres::DynamicNumericDiffCostFunction<Residual, ceres::CENTRAL>(residual);
  cost->AddParameterBlock(3 * n);
  cost->SetNumResiduals(12 * n);
  return std::unique_ptr<ceres::CostFunction>(cost);
}

NmpcSolution NmpcController::Solve(const MultirotorState& x0, const NmpcReference& reference) {
  const auto start = std::chrono::steady_clock::now();
  const int n = options_.horizon_steps;
  std::unique_ptr<ceres::CostFunction> cost = MakeCostFunction(x0, reference, options_.jacobian);

  const double lo[3] = {-options_.max_roll_rad, -options_.max_pitch_rad, options_.min_thrust_N};
  const double hi[3] = {options_.max_roll_rad, options_.max_pitch_rad, options_.max_thrust_N};
  std::vector<double> u(3 * n);
  for (int k = 0; k < n; ++k) {
    for (int i = 0; i < 3; ++i) {
      const double guess = warm_start_.empty() ? reference.inputs[k][i] : warm_start_[3 * k + i];
      u[3 * k + i] = std::clamp(guess, lo[i], hi[i]);
    }
  }

  ceres::Problem::Options problem_options;
  problem_options.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  problem.AddResidualBlock(cost.get(), nullptr, u.data());
  for (int k = 0; k < n; ++k) {
    for (int i = 0; i < 3; ++i) {
      problem.SetParameterLowerBound(u.data(), 3 * k + i, lo[i]);
      problem.SetParameterUpperBound(u.data(), 3 * k + i, hi[i]);
    }
  }
  ceres::Solver::Options solver_options;
  solver_options.linear_solver_type = ceres::DENSE_QR;
  solver_options.max_num_iterations = options_.max_iterations;
  solver_options.num_threads = 1;
  solver_options.logging_type = ceres::SILENT;
  solver_options.minimizer_progress_to_stdout = false;
  ceres::Solver::Summary summary;
  ceres::Solve(solver_options, &problem, &summary);

  NmpcSolution solution;
  solution.initial_cost = summary.initial_cost;
  solution.final_cost = summary.final_cost;
  solution.iterations = std::max(0, static_cast<int>(summary.iterations.size()) - 1);
  solution.inputs.resize(n);
  solution.predicted.resize(n + 1);
  solution.predicted[0] = x0;
  for (int k = 0; k < n; ++k) {
    solution.inputs[k] = MultirotorInput(u[3 * k], u[3 * k + 1], u[3 * k + 2]);
    MultirotorRk4Step(options_.model, solution.predicted[k].data(), solution.inputs[k].data(),
                      options_.step_s, solution.predicted[k + 1].data());
  }
  // Warm start of the next step: drop u₀, repeat the last input.
  warm_start_.assign(u.begin() + 3, u.end());
  warm_start_.insert(warm_start_.end(), u.end() - 3, u.end());
  solution.solve_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return solution;
}

Status TerrainFollowingReferenceOptions::Validate() const {
  REEFMAP_RETURN_IF_ERROR(NonNegative(forward_speed_mps, "forward_speed_mps"));
  REEFMAP_RETURN_IF_ERROR(Positive(clearance_m, "clearance_m"));
  if (!std::isfinite(lateral_offset_m)) return Status::Error("lateral_offset_m must be finite");
  return Status::Ok();
}

NmpcReference TerrainFollowingReference(const MultirotorState& x0,
                                        const std::function<double(double, double)>& terrain_height,
                                        const TerrainFollowingReferenceOptions& options,
                                        const NmpcOptions& nmpc) {
  const int n = nmpc.horizon_steps;
  const double dt = nmpc.step_s;
  NmpcReference ref;
  ref.states.resize(n + 1);
  ref.inputs.assign(n, MultirotorInput(0.0, 0.0, nmpc.model.HoverThrustN()));
  std::vector<double> z(n + 1);
  double last_known = std::numeric_limits<double>::quiet_NaN();
  for (int k = 0; k <= n; ++k) {
    const double x = x0[0] + options.forward_speed_mps * dt * k;
    const double h = terrain_height(x, options.lateral_offset_m);
    if (std::isfinite(h)) last_known = h + options.clearance_m;
    z[k] = last_known;
  }
  // Steps before the first known height take the first known one; none known: hold altitude.
  double first = x0[2];
  for (double v : z) {
    if (std::isfinite(v)) {
      first = v;
      break;
    }
  }
  for (double& v : z) {
    if (!std::isfinite(v)) v = first;
  }
  for (int k = 0; k <= n; ++k) {
    MultirotorState& s = ref.states[k];
    s.setZero();
    s[0] = x0[0] + options.forward_speed_mps * dt * k;
    s[1] = options.lateral_offset_m;
    s[2] = z[k];
    s[3] = options.forward_speed_mps;
    const int a = std::max(0, k - 1), b = std::min(n, k + 1);
    s[5] = (z[b] - z[a]) / (dt * (b - a));
    s[8] = x0[8];
  }
  return ref;
}

}  // namespace reefmap
