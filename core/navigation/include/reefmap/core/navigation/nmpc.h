#pragma once
// Nonlinear model predictive control of the multirotor (thesis eq. 2.1, after Kamel et al. 2016).
//
// Over a horizon of N steps of length dt the input sequence u₀…u_{N−1} minimises
//   Σ_{k=1}^{N−1} ‖x_k − x_ref,k‖²_Q + Σ_{k=0}^{N−1} ‖u_k − u_ref,k‖²_R + ‖x_N − x_ref,N‖²_P
// subject to x_{k+1} = RK4(x_k, u_k) from the measured x₀ and the input bounds u ∈ 𝕌
// (eq. 2.1, discretised). It is solved by single shooting: the only unknowns are the inputs,
// one Ceres parameter block of 3N values with per-coordinate bounds, and the states are
// obtained by simulating the model inside the residual, differentiated by automatic (default) or
// central numeric differentiation. Every call is warm-started from the previous solution shifted
// by one step and runs a fixed iteration budget, in the spirit of the real-time iteration of the
// ACADO solver the thesis used.

#include <Eigen/Core>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "reefmap/core/navigation/multirotor_model.h"
#include "reefmap/core/status.h"
#include "reefmap/core/enum_names.h"

namespace ceres {
class CostFunction;
}

namespace reefmap {

enum class NmpcJacobian {
  kAutoDiff,     // ceres::DynamicAutoDiffCostFunction (exact derivatives)
  kNumericDiff,  // ceres::DynamicNumericDiffCostFunction, central differences
};
template <>
struct EnumNames<NmpcJacobian> {
  static constexpr const char* kWhat = "NMPC jacobian";
  static constexpr EnumNameEntry<NmpcJacobian> kTable[] = {
      {NmpcJacobian::kAutoDiff, "autodiff"},
      {NmpcJacobian::kNumericDiff, "numeric"},
  };
};

using MultirotorWeights = Eigen::Matrix<double, 9, 1>;

struct NmpcOptions {
  int horizon_steps = 20;        // N of eq. 2.1's discretisation (thesis / Kamel: 20)
  double step_s = 0.1;           // prediction step dt, seconds (horizon T = N·dt = 2 s)
  MultirotorModelOptions model;  // f of eq. 2.2
  // Q_x of eq. 2.1: diagonal weights on (p, v, φ, θ, ψ).
  MultirotorWeights state_weights =
      (MultirotorWeights() << 10, 10, 20, 1, 1, 2, 0.5, 0.5, 0.1).finished();
  // R_u of eq. 2.1: diagonal weights on (φ_cmd, θ_cmd, T_cmd); thrust in N.
  Eigen::Vector3d input_weights{5.0, 5.0, 0.05};
  // P of eq. 2.1: terminal weights.
  MultirotorWeights terminal_weights =
      (MultirotorWeights() << 20, 20, 40, 2, 2, 4, 1, 1, 0.2).finished();
  double max_roll_rad = 0.5;   // |φ_cmd| bound of 𝕌, rad
  double max_pitch_rad = 0.5;  // |θ_cmd| bound of 𝕌, rad
  double min_thrust_N = 2.0;   // T_cmd lower bound of 𝕌, N
  double max_thrust_N = 30.0;  // T_cmd upper bound of 𝕌, N (≈ 2 g for 1.5 kg)
  int max_iterations = 4;      // fixed Gauss–Newton/LM iteration budget per control step
  NmpcJacobian jacobian = NmpcJacobian::kAutoDiff;  // how the residual Jacobians are computed

  Status Validate() const;
};

// Reference over the horizon: states x_ref,0…N (N + 1) and inputs u_ref,0…N−1 (N).
struct NmpcReference {
  std::vector<MultirotorState> states;
  std::vector<MultirotorInput> inputs;
};

struct NmpcSolution {
  std::vector<MultirotorInput> inputs;     // u₀…u_{N−1}; apply inputs[0]
  std::vector<MultirotorState> predicted;  // x₀…x_N under those inputs
  double initial_cost = 0.0;               // ½‖r‖² at the warm start
  double final_cost = 0.0;                 // ½‖r‖² at the solution
  int iterations = 0;                      // Ceres iterations used (≤ max_iterations)
  double solve_time_s = 0.0;               // wall time of the solve
};

class NmpcController {
 public:
  explicit NmpcController(const NmpcOptions& options);  // options must Validate()
  ~NmpcController();
  const NmpcOptions& options() const { return options_; }

  // Solves from x₀ towards the reference (sizes must match the horizon; throws InputError
  // otherwise) and stores the solution shifted by one step as the next warm start.
  NmpcSolution Solve(const MultirotorState& x0, const NmpcReference& reference);

  // Forgets the warm start; the next solve starts from the reference inputs (clamped to 𝕌).
  void Reset();

  // The shooting residual as a Ceres cost function (one parameter block of 3N inputs,
  // 12N residuals) with the requested differentiation, for Jacobian checks. It refers to this
  // controller's options and must not outlive it.
  std::unique_ptr<ceres::CostFunction> MakeCostFunction(const MultirotorState& x0,
                                                        const NmpcReference& reference,
                                                        NmpcJacobian jacobian) const;

 private:
  struct Residual;
  NmpcOptions options_;
  std::vector<double> warm_start_;  // 3N, empty = none
};

// Reference for terrain following at constant forward speed (thesis §2.1–2.3): along +x on the
// line y = lateral_offset_m, starting at x₀'s x and advancing speed·dt per step; altitude =
// terrain height ahead + clearance (terrain_height returns NaN where unknown; the last known height
// ahead is carried on, or x₀'s altitude if none is known), vertical velocity from the altitude
// profile, level attitude and hover thrust.
struct TerrainFollowingReferenceOptions {
  double forward_speed_mps = 2.0;  // speed along the heading, m/s
  double clearance_m = 5.0;        // height above the terrain to keep, metres
  double lateral_offset_m = 0.0;   // reference line: y = lateral_offset_m (heading 0, along +x)

  Status Validate() const;
};

NmpcReference TerrainFollowingReference(const MultirotorState& x0,
                                        const std::function<double(double, double)>& terrain_height,
                                        const TerrainFollowingReferenceOptions& options,
                                        const NmpcOptions& nmpc);

}  // namespace reefmap
