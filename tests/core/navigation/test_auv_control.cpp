#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "reefmap/core/navigation/auv_model.h"
#include "reefmap/core/navigation/position_controller.h"
#include "reefmap/core/navigation/rk4.h"

namespace reefmap {
namespace {

TEST(Rk4, FourthOrderOnALinearOde) {
  // ẋ = A x with a rotation-plus-decay A; exact solution via the matrix exponential of a 2×2.
  const Eigen::Matrix2d A = (Eigen::Matrix2d() << -0.3, 2.0, -2.0, -0.3).finished();
  auto f = [&](const Eigen::Vector2d& x) { return Eigen::Vector2d(A * x); };
  auto error_with = [&](int steps) {
    Eigen::Vector2d x(1.0, 0.0);
    const double dt = 2.0 / steps;
    for (int i = 0; i < steps; ++i) x = Rk4Step(x, dt, f);
    const double e = std::exp(-0.3 * 2.0);
    const Eigen::Vector2d exact(e * std::cos(4.0), -e * std::sin(4.0));
    return (x - exact).norm();
  };
  const double e20 = error_with(20), e40 = error_with(40);
  EXPECT_LT(e20, 1e-3);
  EXPECT_NEAR(e20 / e40, 16.0, 2.0);  // halving dt divides the error by 2⁴
}

AuvState Tilted() {
  AuvState s;
  s.p_W = Eigen::Vector3d(1.0, 2.0, -3.0);
  s.q_W_B = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()) *
            Eigen::AngleAxisd(-0.2, Eigen::Vector3d::UnitY());
  return s;
}

TEST(AuvModel, ZeroThrustNeutralBuoyancyStaysPut) {
  const AuvModel model(AuvModelOptions{});
  AuvState s = Tilted();
  AuvCommand cmd;
  cmd.R_W_des = s.q_W_B.toRotationMatrix();
  for (int i = 0; i < 400; ++i) s = model.Step(s, cmd, 0.05);
  EXPECT_LT((s.p_W - Eigen::Vector3d(1.0, 2.0, -3.0)).norm(), 1e-12);
  EXPECT_LT(s.v_B.norm(), 1e-12);
  // Positive net buoyancy rises, negative sinks.
  AuvModelOptions light;
  light.net_buoyancy_N = 0.2;
  AuvState up = Tilted();
  for (int i = 0; i < 100; ++i) up = AuvModel(light).Step(up, cmd, 0.05);
  EXPECT_GT(up.p_W.z(), -3.0 + 0.05);
}

TEST(AuvModel, DriftDecaysUnderDampingAndThrustReachesTerminalSpeed) {
  const AuvModelOptions o;
  const AuvModel model(o);
  AuvState s;
  s.v_B = Eigen::Vector3d(0.5, 0.2, -0.1);
  AuvCommand coast;
  for (int i = 0; i < 400; ++i) s = model.Step(s, coast, 0.05);
  EXPECT_LT(s.v_B.norm(), 1e-4);
  AuvCommand push;
  push.thrust_N = 2.0;
  AuvState r;
  for (int i = 0; i < 400; ++i) r = model.Step(r, push, 0.05);
  // 2 = d_l·u + d_q·u² at terminal speed u.
  const double dl = o.linear_damping_Nspm.x(), dq = o.quadratic_damping_Ns2pm2.x();
  const double u = (-dl + std::sqrt(dl * dl + 8.0 * dq)) / (2.0 * dq);
  EXPECT_NEAR(r.v_B.x(), u, 1e-6);
  EXPECT_NEAR(r.p_W.z(), 0.0, 1e-12);  // thrust along body x only
  // Thrust beyond the actuator limit is clamped.
  push.thrust_N = 100.0;
  AuvState c;
  for (int i = 0; i < 400; ++i) c = model.Step(c, push, 0.05);
  const double fmax = o.max_forward_thrust_N;
  EXPECT_NEAR(c.v_B.x(), (-dl + std::sqrt(dl * dl + 4.0 * dq * fmax)) / (2.0 * dq), 1e-6);
}

TEST(AuvModel, AttitudeLoopIsFirstOrder) {
  AuvModelOptions o;
  o.attitude_time_constant_s = 0.4;
  const AuvModel model(o);
  AuvState s;
  AuvCommand cmd;
  cmd.R_W_des = Eigen::AngleAxisd(0.6, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const double dt = 0.01;
  for (int i = 0; i < 40; ++i) s = model.Step(s, cmd, dt);  // t = τ
  const double remaining =
      Eigen::AngleAxisd(s.q_W_B.toRotationMatrix().transpose() * cmd.R_W_des).angle();
  EXPECT_NEAR(remaining, 0.6 * std::exp(-1.0), 1e-4);
}

TEST(PositionController, DesiredAttitudeIsARotationWithTheSignsOfEqs36To39) {
  std::mt19937_64 rng(4);
  std::normal_distribution<double> n(0.0, 1.0);
  for (bool aligned : {true, false}) {
    PositionControllerOptions o;
    o.heading_aligned_roll_reference = aligned;
    o.max_pitch_rad = M_PI / 2;  // no tilt limit: b₁ must equal ±f/‖f‖ exactly
    o.thrust_sign = ThrustSign::kEquation36;  // the sign is sgn(thrust) as given
    for (int i = 0; i < 500; ++i) {
      const Eigen::Vector3d f(n(rng), n(rng), n(rng));
      const double thrust = n(rng);
      const Eigen::Matrix3d R_cur =
          Eigen::AngleAxisd(n(rng), Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized())
              .toRotationMatrix();
      const Eigen::Matrix3d R = DesiredAttitude(f, thrust, R_cur, o);
      ASSERT_LT((R.transpose() * R - Eigen::Matrix3d::Identity()).norm(), 1e-12);
      ASSERT_NEAR(R.determinant(), 1.0, 1e-12);
      const double sign = thrust < 0.0 ? -1.0 : 1.0;
      ASSERT_LT((R.col(0) - sign * f.normalized()).norm(), 1e-12);  // eq. 3.6
      if (aligned) {
        ASSERT_NEAR(R.col(1).z(), 0.0, 1e-12);  // roll 0: b₂ horizontal
        ASSERT_GE(R.col(2).z(), 0.0);           // body z up: downward camera looks down
      } else {
        // Eq. 3.8: b₃ ⟂ world y (b₂,ref), so b₂ = b₃ × b₁ lies in the plane of b₁ and y.
        ASSERT_NEAR(R.col(2).y(), 0.0, 1e-12);
      }
    }
  }
}

TEST(PositionController, HorizontalForceSignBacksOffWithoutTurningRound) {
  // Nose pitched 0.5 rad down, heading +x; f backwards and strongly down: f·b₁ > 0.
  const Eigen::Matrix3d R_cur = Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Eigen::Vector3d f(-1.0, 0.0, -3.0);
  const double thrust = (R_cur.transpose() * f).x();
  ASSERT_GT(thrust, 0.0);
  PositionControllerOptions thesis;
  thesis.thrust_sign = ThrustSign::kEquation36;
  thesis.max_pitch_rad = M_PI / 2;
  PositionControllerOptions horizontal = thesis;
  horizontal.thrust_sign = ThrustSign::kHorizontalForce;
  // Eq. 3.6: b₁ along f, i.e. heading −x (turned round).
  EXPECT_LT(DesiredAttitude(f, thrust, R_cur, thesis).col(0).x(), 0.0);
  // Horizontal sign: f_h·b₁,h < 0, so b₁ = −f/‖f‖: heading still +x, nose up, reverse thrust.
  const Eigen::Matrix3d R = DesiredAttitude(f, thrust, R_cur, horizontal);
  EXPECT_LT((R.col(0) + f.normalized()).norm(), 1e-12);
  EXPECT_NEAR(R.col(1).z(), 0.0, 1e-12);
  // A (nearly) vertical force falls back to eq. 3.6.
  const Eigen::Vector3d vertical(0.01, 0.0, -3.0);
  EXPECT_LT((DesiredAttitude(vertical, (R_cur.transpose() * vertical).x(), R_cur, horizontal) -
             DesiredAttitude(vertical, (R_cur.transpose() * vertical).x(), R_cur, thesis))
                .norm(),
            1e-12);
  ThrustSign parsed;
  EXPECT_TRUE(ParseEnum("equation_3_6", &parsed).ok());
  EXPECT_EQ(parsed, ThrustSign::kEquation36);
  EXPECT_FALSE(ParseEnum("up", &parsed).ok());
}

TEST(PositionController, LiteralEq37AndNegativeThrustFlipB1) {
  PositionControllerOptions literal;
  literal.heading_aligned_roll_reference = false;
  literal.max_pitch_rad = M_PI / 2;
  literal.thrust_sign = ThrustSign::kEquation36;
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  EXPECT_LT((DesiredAttitude(Eigen::Vector3d(2, 0, 0), 1.0, I, literal) - I).norm(), 1e-12);
  // Negative thrust flips b₁ against f; with the literal eq. 3.7 b₃ then points down.
  const Eigen::Matrix3d Rn = DesiredAttitude(Eigen::Vector3d(2, 0, 0), -1.0, I, literal);
  EXPECT_LT((Rn.col(0) - Eigen::Vector3d(-1, 0, 0)).norm(), 1e-12);
  EXPECT_LT((Rn.col(2) - Eigen::Vector3d(0, 0, -1)).norm(), 1e-12);
  // The heading-aligned reference keeps it upright.
  PositionControllerOptions upright;
  upright.thrust_sign = ThrustSign::kEquation36;
  const Eigen::Matrix3d Ra = DesiredAttitude(Eigen::Vector3d(2, 0, 0), -1.0, I, upright);
  EXPECT_LT((Ra.col(0) - Eigen::Vector3d(-1, 0, 0)).norm(), 1e-12);
  EXPECT_LT((Ra.col(2) - Eigen::Vector3d(0, 0, 1)).norm(), 1e-12);
  // Pitch: a force forward and up gives b₁ up, b₃ tilted back, b₂ still along y.
  const Eigen::Matrix3d Rp = DesiredAttitude(Eigen::Vector3d(1, 0, 1), 1.0, I, literal);
  EXPECT_LT((Rp.col(1) - Eigen::Vector3d(0, 1, 0)).norm(), 1e-12);
  EXPECT_LT((Rp.col(2) - Eigen::Vector3d(-1, 0, 1).normalized()).norm(), 1e-12);
}

TEST(PositionController, TiltLimitClampsPitchButKeepsHeading) {
  PositionControllerOptions o;
  o.max_pitch_rad = 0.5;
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  const Eigen::Matrix3d R = DesiredAttitude(Eigen::Vector3d(0.3, 0.4, -5.0), 1.0, I, o);
  EXPECT_NEAR(std::asin(-R.col(0).z()), 0.5, 1e-12);  // nose down by exactly the limit
  EXPECT_NEAR(std::atan2(R.col(0).y(), R.col(0).x()), std::atan2(0.4, 0.3), 1e-12);
  EXPECT_LT((R.transpose() * R - I).norm(), 1e-12);
  // Straight down: heading from the current attitude.
  const Eigen::Matrix3d yawed = Eigen::AngleAxisd(1.0, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Matrix3d Rd = DesiredAttitude(Eigen::Vector3d(0, 0, -2.0), 1.0, yawed, o);
  EXPECT_NEAR(std::atan2(Rd.col(0).y(), Rd.col(0).x()), 1.0, 1e-12);
  EXPECT_NEAR(Rd.col(0).z(), -std::sin(0.5), 1e-12);
  // Within the limit nothing changes.
  const Eigen::Vector3d f(1.0, 0.0, 0.3);
  EXPECT_LT((DesiredAttitude(f, 1.0, I, o).col(0) - f.normalized()).norm(), 1e-12);
}

TEST(PositionController, ThrustIsTheProjectionOfTheForceOnBodyX) {
  PositionControllerOptions o;
  o.kp_Npm = Eigen::Vector3d(2, 2, 2);
  o.kd_Nspm = Eigen::Vector3d(1, 1, 1);
  AuvState s;
  s.q_W_B = Eigen::AngleAxisd(M_PI / 3, Eigen::Vector3d::UnitZ());
  s.v_B = Eigen::Vector3d(0.1, 0, 0);
  const PositionControlOutput out =
      ComputePositionControl(Eigen::Vector3d(1, 0, 0), Eigen::Vector3d::Zero(), s, o);
  const Eigen::Vector3d f = Eigen::Vector3d(2, 0, 0) - s.VelocityWorld();  // eq. 3.4
  EXPECT_LT((out.force_W - f).norm(), 1e-12);
  EXPECT_NEAR(out.thrust_N, f.dot(s.q_W_B * Eigen::Vector3d::UnitX()), 1e-12);  // eq. 3.5
  // Facing away from the target: negative thrust, b₁ keeps facing away (eq. 3.6).
  s.q_W_B = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ());
  s.v_B.setZero();
  const PositionControlOutput back =
      ComputePositionControl(Eigen::Vector3d(1, 0, 0), Eigen::Vector3d::Zero(), s, o);
  EXPECT_LT(back.thrust_N, 0.0);
  EXPECT_LT(back.R_W_des.col(0).x(), -0.99);
}

TEST(PositionController, HoverConvergesToSetpoint) {
  const AuvModel model(AuvModelOptions{});
  const PositionControllerOptions o;
  AuvState s;
  const Eigen::Vector3d target(2.0, 0.5, -1.0);
  for (int i = 0; i < 1200; ++i) {
    const PositionControlOutput c = ComputePositionControl(target, Eigen::Vector3d::Zero(), s, o);
    s = model.Step(s, AuvCommand{c.thrust_N, c.R_W_des}, 0.05);
  }
  EXPECT_LT((s.p_W - target).norm(), 0.05);
}

}  // namespace
}  // namespace reefmap
