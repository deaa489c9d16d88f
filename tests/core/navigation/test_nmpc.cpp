#include <ceres/ceres.h>
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "reefmap/core/navigation/analytic_sensors.h"
#include "reefmap/core/navigation/multirotor_model.h"
#include "reefmap/core/navigation/nmpc.h"
#include "reefmap/core/navigation/terrain_following_mission.h"

namespace reefmap {
namespace {

TEST(MultirotorModel, DynamicsMatchRotationMatrixForm) {
  const MultirotorModelOptions o;
  MultirotorState x;
  x << 1, 2, 3, 0.4, -0.3, 0.2, 0.15, -0.25, 0.7;
  const MultirotorInput u(0.1, 0.2, 16.0);
  double dx[9];
  MultirotorDerivative(o, x.data(), u.data(), dx);
  // Eq. 2.2 written with Eigen: v̇ = (R·[0, 0, T] − D v)/m − g e_z.
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(x[8], Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(x[7], Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(x[6], Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
  const Eigen::Vector3d v = x.segment<3>(3);
  const Eigen::Vector3d a =
      (R * Eigen::Vector3d(0, 0, u[2]) - o.drag_Nspm.cwiseProduct(v)) / o.mass_kg -
      Eigen::Vector3d(0, 0, o.gravity_mps2);
  EXPECT_LT((Eigen::Map<Eigen::Vector3d>(dx + 3) - a).norm(), 1e-12);
  EXPECT_LT((Eigen::Map<Eigen::Vector3d>(dx) - v).norm(), 1e-15);
  EXPECT_NEAR(dx[6], (0.1 - 0.15) / 0.2, 1e-12);
  EXPECT_NEAR(dx[7], (0.2 + 0.25) / 0.2, 1e-12);
  EXPECT_EQ(dx[8], 0.0);
  // Hover: level attitude and thrust m·g keep the state fixed.
  MultirotorState hover = MultirotorState::Zero();
  hover[2] = 4.0;
  const MultirotorState after =
      SimulateMultirotor(o, hover, MultirotorInput(0, 0, o.HoverThrustN()), 5.0);
  EXPECT_LT((after - hover).norm(), 1e-12);
}

NmpcReference FlatReference(const MultirotorState& x0, const NmpcOptions& o, double clearance) {
  TerrainFollowingReferenceOptions r;
  r.clearance_m = clearance;
  return TerrainFollowingReference(
      x0, [](double, double) { return 0.0; }, r, o);
}

TEST(Nmpc, AutomaticAndNumericJacobiansAgree) {
  const NmpcOptions o;
  const NmpcController nmpc(o);
  MultirotorState x0;
  x0 << 0, 0.5, 3.0, 1.0, -0.2, 0.3, 0.05, -0.1, 0.2;
  TerrainFollowingReferenceOptions r;
  const NmpcReference ref = TerrainFollowingReference(
      x0, [](double x, double y) { return 0.5 * std::sin(0.3 * x) + 0.1 * y; }, r, o);
  const auto autodiff = nmpc.MakeCostFunction(x0, ref, NmpcJacobian::kAutoDiff);
  const auto numeric = nmpc.MakeCostFunction(x0, ref, NmpcJacobian::kNumericDiff);
  const int n = 3 * o.horizon_steps, m = 12 * o.horizon_steps;
  ASSERT_EQ(autodiff->num_residuals(), m);
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> angle(-0.4, 0.4), thrust(8.0, 25.0);
  std::vector<double> u(n);
  for (int k = 0; k < o.horizon_steps; ++k) {
    u[3 * k] = angle(rng);
    u[3 * k + 1] = angle(rng);
    u[3 * k + 2] = thrust(rng);
  }
  const double* params[] = {u.data()};
  std::vector<double> ra(m), rn(m), ja(m * n), jn(m * n);
  double* jac_a[] = {ja.data()};
  double* jac_n[] = {jn.data()};
  ASSERT_TRUE(autodiff->Evaluate(params, ra.data(), jac_a));
  ASSERT_TRUE(numeric->Evaluate(params, rn.data(), jac_n));
  double max_entry = 0.0, max_diff = 0.0;
  for (int i = 0; i < m; ++i) ASSERT_NEAR(ra[i], rn[i], 1e-12 * (1.0 + std::abs(ra[i])));
  for (int i = 0; i < m * n; ++i) {
    max_entry = std::max(max_entry, std::abs(ja[i]));
    max_diff = std::max(max_diff, std::abs(ja[i] - jn[i]));
  }
  EXPECT_GT(max_entry, 1.0);
  EXPECT_LT(max_diff, 1e-6 * max_entry) << "max |J_auto − J_numeric| = " << max_diff;
  // Causality of single shooting: input k does not affect the state residuals before step k.
  const int k = 10;
  for (int row = 0; row < 12 * k; ++row)
    for (int col = 3 * k; col < 3 * k + 3; ++col) ASSERT_EQ(ja[row * n + col], 0.0);
}

TEST(Nmpc, FlatTerrainConvergesToTheSetAltitude) {
  NmpcOptions o;
  NmpcController nmpc(o);
  MultirotorState x = MultirotorState::Zero();
  x[2] = 2.0;
  for (int k = 0; k < 150; ++k) {  // 15 s
    const NmpcSolution sol = nmpc.Solve(x, FlatReference(x, o, 5.0));
    ASSERT_LE(sol.iterations, o.max_iterations);
    ASSERT_LE(sol.final_cost, sol.initial_cost);
    x = SimulateMultirotor(o.model, x, sol.inputs[0], o.step_s);
  }
  EXPECT_NEAR(x[2], 5.0, 0.05);
  EXPECT_NEAR(x[5], 0.0, 0.05);
  EXPECT_NEAR(x[3], 2.0, 0.05);  // the constant forward speed of the reference
  EXPECT_NEAR(x[1], 0.0, 0.05);
}

TEST(Nmpc, InputBoundsHoldWhenTheReferenceDemandsMore) {
  NmpcOptions o;
  o.max_thrust_N = 20.0;
  NmpcController nmpc(o);
  MultirotorState x = MultirotorState::Zero();
  x[2] = 1.0;
  TerrainFollowingReferenceOptions r;
  r.clearance_m = 30.0;       // far above: maximum thrust wanted
  r.lateral_offset_m = 25.0;  // far to the side: maximum roll wanted
  bool thrust_at_bound = false, roll_at_bound = false;
  for (int k = 0; k < 30; ++k) {
    const NmpcReference ref = TerrainFollowingReference(
        x, [](double, double) { return 0.0; }, r, o);
    const NmpcSolution sol = nmpc.Solve(x, ref);
    for (const MultirotorInput& u : sol.inputs) {
      ASSERT_LE(std::abs(u[0]), o.max_roll_rad + 1e-12);
      ASSERT_LE(std::abs(u[1]), o.max_pitch_rad + 1e-12);
      ASSERT_GE(u[2], o.min_thrust_N - 1e-12);
      ASSERT_LE(u[2], o.max_thrust_N + 1e-12);
    }
    thrust_at_bound |= sol.inputs[0][2] > o.max_thrust_N - 1e-6;
    roll_at_bound |= std::abs(sol.inputs[0][0]) > o.max_roll_rad - 1e-6;
    x = SimulateMultirotor(o.model, x, sol.inputs[0], o.step_s);
  }
  EXPECT_TRUE(thrust_at_bound);
  EXPECT_TRUE(roll_at_bound);
}

TEST(Nmpc, WarmStartBeginsCloserToTheOptimum) {
  NmpcOptions o;
  NmpcController warm(o), cold(o);
  MultirotorState x = MultirotorState::Zero();
  x[2] = 2.0;
  for (int k = 0; k < 5; ++k) {
    const NmpcSolution sol = warm.Solve(x, FlatReference(x, o, 5.0));
    x = SimulateMultirotor(o.model, x, sol.inputs[0], o.step_s);
  }
  const NmpcSolution w = warm.Solve(x, FlatReference(x, o, 5.0));
  const NmpcSolution c = cold.Solve(x, FlatReference(x, o, 5.0));
  EXPECT_LT(w.initial_cost, 0.5 * c.initial_cost);
}

TEST(Nmpc, BadOptionsAndReferencesAreReported) {
  NmpcOptions o;
  o.horizon_steps = 0;
  EXPECT_NE(o.Validate().message().find("horizon_steps"), std::string::npos);
  o = NmpcOptions();
  o.max_thrust_N = 1.0;
  EXPECT_NE(o.Validate().message().find("max_thrust_N"), std::string::npos);
  o = NmpcOptions();
  o.model.mass_kg = 0.0;
  EXPECT_NE(o.Validate().message().find("model.mass_kg"), std::string::npos);
  NmpcController nmpc{NmpcOptions()};
  NmpcReference short_ref = FlatReference(MultirotorState::Zero(), NmpcOptions(), 5.0);
  short_ref.states.pop_back();
  EXPECT_THROW(nmpc.Solve(MultirotorState::Zero(), short_ref), InputError);
  NmpcJacobian j;
  EXPECT_TRUE(ParseEnum("numeric", &j).ok());
  EXPECT_EQ(j, NmpcJacobian::kNumericDiff);
  EXPECT_FALSE(ParseEnum("finite", &j).ok());
  TerrainFollowingMissionOptions m;
  m.control_period_s = 0.05;
  EXPECT_NE(m.Validate().message().find("nmpc.step_s"), std::string::npos);
}

TEST(TerrainFollowingMission, ClimbsAFaultScarpWithTheElevationMap) {
  // Bishop-like scarp: 20 m climb, steepest slope 0.83.
  const TerrainHeightFn scarp = [](double x, double) {
    return 10.0 * (1.0 + std::tanh((x - 40.0) / 12.0));
  };
  AnalyticSensorsOptions so;
  so.max_range_m = 30.0;
  so.downward_stride_px = 16;
  // Depth camera tilted 0.5 rad forward from nadir so the map covers the terrain ahead.
  so.rig.T_B_Cd = MakeSE3(
      Eigen::AngleAxisd(-0.5, Eigen::Vector3d::UnitY()).toRotationMatrix() * so.rig.T_B_Cd.linear(),
      Eigen::Vector3d::Zero());
  AnalyticSensors sensors(so, scarp, 4);
  TerrainFollowingMissionOptions o;
  o.duration_s = 50.0;
  const TerrainFollowingResult r = RunTerrainFollowingMission(o, scarp, &sensors);
  EXPECT_LT(r.metrics.clearance_rmse_m, 0.5);
  EXPECT_GT(r.samples.back().x[2], 24.0);  // it climbed the scarp
  EXPECT_GT(r.samples.back().x[0], 80.0);
  for (const TerrainFollowingSample& s : r.samples) {
    ASSERT_LE(s.u[2], o.nmpc.max_thrust_N + 1e-12);
    ASSERT_GE(s.u[2], o.nmpc.min_thrust_N - 1e-12);
  }
  // Start below the terrain is an error naming the field.
  o.start_W.z() = -1.0;
  EXPECT_THROW(RunTerrainFollowingMission(o, scarp, &sensors), InputError);
}

}  // namespace
}  // namespace reefmap
