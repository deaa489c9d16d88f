#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "reefmap/eval/trajectory/trajectory_metrics.h"
#include "support/expect_error.h"

namespace reefmap {
namespace {

constexpr double kDt = 1.0 / 30.0;

// A winding trajectory with changing orientation, 30 Hz.
std::vector<StampedPose> Winding(std::size_t n) {
  std::vector<StampedPose> poses;
  for (std::size_t i = 0; i < n; ++i) {
    const double t = i * kDt;
    StampedPose p;
    p.stamp = 100.0 + t;
    p.T = MakeSE3(Eigen::AngleAxisd(0.3 * t, Eigen::Vector3d::UnitZ()).toRotationMatrix() *
                      Eigen::AngleAxisd(0.2 * std::sin(t), Eigen::Vector3d::UnitX()).toRotationMatrix(),
                  Eigen::Vector3d(std::cos(0.5 * t), std::sin(0.7 * t), 0.3 * t));
    poses.push_back(p);
  }
  return poses;
}

SE3d SomeRigidMotion() {
  return MakeSE3(Eigen::AngleAxisd(1.1, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix(),
                 Eigen::Vector3d(5.0, -2.0, 0.7));
}

TEST(Ate, RigidlyMovedCopyHasZeroError) {
  const auto gt = Winding(200);
  auto est = gt;
  for (auto& p : est) p.T = SomeRigidMotion() * p.T;
  const AteResult r = ComputeAte(gt, est, AteOptions{});
  EXPECT_EQ(r.num_pairs, 200u);
  EXPECT_LT(r.translation_error_m.rmse, 1e-9);
  EXPECT_NEAR(r.scale, 1.0, 1e-12);
  // The alignment undoes the motion.
  EXPECT_TRUE((r.T_gt_est * SomeRigidMotion()).isApprox(SE3d::Identity(), 1e-9));
}

TEST(Ate, ScaledCopyNeedsSim3) {
  const auto gt = Winding(200);
  auto est = gt;
  const SE3d M = SomeRigidMotion();
  for (auto& p : est) {
    const Eigen::Vector3d t = 2.5 * p.T.translation();
    p.T = M * MakeSE3(p.T.linear(), t);
  }
  AteOptions options;
  EXPECT_GT(ComputeAte(gt, est, options).translation_error_m.rmse, 0.1);
  options.alignment = TrajectoryAlignment::kSim3;
  const AteResult r = ComputeAte(gt, est, options);
  EXPECT_LT(r.translation_error_m.rmse, 1e-9);
  EXPECT_NEAR(r.scale, 1.0 / 2.5, 1e-9);
}

TEST(Ate, NoisyCopyHasTheRmseOfTheNoise) {
  const auto gt = Winding(600);
  auto est = gt;
  std::mt19937_64 rng(2024);
  std::normal_distribution<double> noise(0.0, 0.02);
  double sum_sq = 0.0;
  for (auto& p : est) {
    const Eigen::Vector3d e(noise(rng), noise(rng), noise(rng));
    sum_sq += e.squaredNorm();
    p.T.translation() += e;
  }
  const double noise_rmse = std::sqrt(sum_sq / est.size());

  AteOptions options;
  options.alignment = TrajectoryAlignment::kNone;
  EXPECT_NEAR(ComputeAte(gt, est, options).translation_error_m.rmse, noise_rmse, 1e-12);

  // With alignment (and after a rigid motion) the fit absorbs only a little of the noise:
  // 6 degrees of freedom out of 3 × 600 residuals, about 0.2 %.
  for (auto& p : est) p.T = SomeRigidMotion() * p.T;
  options.alignment = TrajectoryAlignment::kSE3;
  const double aligned = ComputeAte(gt, est, options).translation_error_m.rmse;
  EXPECT_LE(aligned, noise_rmse + 1e-12);
  EXPECT_NEAR(aligned, noise_rmse, 0.01 * noise_rmse);
}

TEST(Ate, AssociatesByStampWithinTheWindow) {
  const auto gt = Winding(100);
  auto est = gt;
  for (auto& p : est) p.stamp += 0.005;  // within the 20 ms window
  est.erase(est.begin() + 10, est.begin() + 20);
  EXPECT_EQ(ComputeAte(gt, est, AteOptions{}).num_pairs, 90u);

  for (auto& p : est) p.stamp += 1000.0;
  testing::ExpectInputError([&] { ComputeAte(gt, est, AteOptions{}); },
                            {"ATE", "0 associated poses", "max_time_difference_s"});
}

TEST(Ate, NonFinitePoseIsAnInputError) {
  const auto gt = Winding(10);
  auto est = gt;
  est[3].T.translation().x() = NAN;
  testing::ExpectInputError([&] { ComputeAte(gt, est, AteOptions{}); },
                            {"estimated", "non-finite"});
}

// est_{i+1} = est_i · (gt_i⁻¹ gt_{i+1}) · E: every one-step relative pose is off by E.
std::vector<StampedPose> WithConstantStepError(const std::vector<StampedPose>& gt, const SE3d& E) {
  std::vector<StampedPose> est = gt;
  for (std::size_t i = 1; i < gt.size(); ++i) {
    est[i].T = est[i - 1].T * (Inverse(gt[i - 1].T) * gt[i].T) * E;
  }
  return est;
}

TEST(Rpe, ConstantPerStepErrorIsRecovered) {
  const auto gt = Winding(120);
  const SE3d E = MakeSE3(Eigen::AngleAxisd(0.01, Eigen::Vector3d(0, 1, 1).normalized()).toRotationMatrix(),
                         Eigen::Vector3d(0.003, -0.004, 0.0));
  const auto est = WithConstantStepError(gt, E);
  const RpeResult r = ComputeRpe(gt, est, RpeOptions{});
  EXPECT_EQ(r.num_pairs, 119u);
  EXPECT_NEAR(r.translation_error_m.rmse, 0.005, 1e-9);
  EXPECT_NEAR(r.translation_error_m.max, 0.005, 1e-9);
  EXPECT_NEAR(r.rotation_error_deg.mean, 0.01 * 180.0 / M_PI, 1e-7);

  // The same pairs selected by time: one frame period.
  RpeOptions seconds;
  seconds.delta_unit = RpeDeltaUnit::kSeconds;
  seconds.delta = kDt;
  const RpeResult by_time = ComputeRpe(gt, est, seconds);
  EXPECT_EQ(by_time.num_pairs, 119u);
  EXPECT_NEAR(by_time.translation_error_m.rmse, 0.005, 1e-9);
}

TEST(Rpe, IsBlindToAGlobalRigidMotion) {
  const auto gt = Winding(60);
  auto est = gt;
  for (auto& p : est) p.T = SomeRigidMotion() * p.T;
  RpeOptions options;
  options.delta = 5;
  const RpeResult r = ComputeRpe(gt, est, options);
  EXPECT_EQ(r.num_pairs, 55u);
  EXPECT_LT(r.translation_error_m.max, 1e-9);
  EXPECT_LT(r.rotation_error_deg.max, 1e-6);
}

TEST(Rpe, InvalidDeltaNamesTheField) {
  const auto gt = Winding(10);
  RpeOptions options;
  options.delta = 1.5;
  testing::ExpectInputError([&] { ComputeRpe(gt, gt, options); }, {"delta", "whole number"});
  options.delta = 50;
  testing::ExpectInputError([&] { ComputeRpe(gt, gt, options); }, {"RPE", "no pose pair"});
}

// Hand-computed: a unit square of four gt positions; the estimate is the square at twice the
// size, moved by 5 m, stamps 10 ms late. The SE(3) fit leaves each corner off by its distance to
// the centre: |2c − c| = |c| = √0.5 m; Sim(3) removes it with scale 1/2.
TEST(Ate, HandComputedSquareWithOffsetAndScale) {
  std::vector<StampedPose> gt, est;
  const Eigen::Vector3d corners[4] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  for (int k = 0; k < 4; ++k) {
    gt.push_back({static_cast<double>(k), MakeSE3(Eigen::Matrix3d::Identity(), corners[k])});
    est.push_back({k + 0.01, MakeSE3(Eigen::Matrix3d::Identity(),
                                     2.0 * corners[k] + Eigen::Vector3d(5, 0, 0))});
  }
  AteOptions options;
  const AteResult se3 = ComputeAte(gt, est, options);
  EXPECT_EQ(se3.num_pairs, 4u);
  EXPECT_NEAR(se3.translation_error_m.rmse, std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(se3.translation_error_m.max, std::sqrt(0.5), 1e-12);
  EXPECT_DOUBLE_EQ(se3.scale, 1.0);
  options.alignment = TrajectoryAlignment::kSim3;
  const AteResult sim3 = ComputeAte(gt, est, options);
  EXPECT_NEAR(sim3.translation_error_m.rmse, 0.0, 1e-12);
  EXPECT_NEAR(sim3.scale, 0.5, 1e-12);
  // associate.py's window is strict: a difference of exactly the window is no match (0.25 s,
  // exact in binary).
  for (std::size_t k = 0; k < est.size(); ++k) est[k].stamp = gt[k].stamp + 0.25;
  options.max_time_difference_s = 0.25;
  testing::ExpectInputError([&] { ComputeAte(gt, est, options); }, {"0 associated poses"});
  options.max_time_difference_s = 0.2500001;
  EXPECT_EQ(ComputeAte(gt, est, options).num_pairs, 4u);
}

// Hand-computed RPE: ground truth Q_k moves 1 m along x per second; the estimate P_k has the
// same positions and turns by θ = 60° per step, P_k = (Rz(kθ), (k, 0, 0)). Per step
// D_Q = (I, e1) and D_P = (Rz(θ), Rz(−kθ) e1):
//   associated pairing, E = D_Q⁻¹ D_P: ‖t‖ = ‖Rz(−kθ) e1 − e1‖ = 2 sin(kθ/2) → 0, 1, √3 for
//     the pairs (0,1), (1,2), (2,3);
//   evaluate_rpe, E = D_P D_Q⁻¹: ‖t‖ = ‖Rz(−kθ) e1 − Rz(θ) e1‖ = 2 sin((k+1)θ/2) → 1, √3, and
//     the pair (2,3) is dropped because it ends on the last pose.
// Both rotate by θ.
TEST(Rpe, HandComputedPairingsOfTheBenchmarkAndOfTheScript) {
  const double theta = M_PI / 3.0;
  std::vector<StampedPose> gt, est;
  for (int k = 0; k < 4; ++k) {
    gt.push_back({static_cast<double>(k), MakeSE3(Eigen::Matrix3d::Identity(), Eigen::Vector3d(k, 0, 0))});
    est.push_back({static_cast<double>(k),
                   MakeSE3(Eigen::AngleAxisd(k * theta, Eigen::Vector3d::UnitZ()).toRotationMatrix(),
                           Eigen::Vector3d(k, 0, 0))});
  }
  const RpeResult associated = ComputeRpe(gt, est, RpeOptions{});
  EXPECT_EQ(associated.num_pairs, 3u);
  EXPECT_NEAR(associated.translation_error_m.rmse, std::sqrt(4.0 / 3.0), 1e-12);
  EXPECT_NEAR(associated.translation_error_m.min, 0.0, 1e-12);
  EXPECT_NEAR(associated.rotation_error_deg.mean, 60.0, 1e-9);

  RpeOptions script;
  script.pairing = RpePairing::kEvaluateRpe;
  const RpeResult tum = ComputeRpe(gt, est, script);
  EXPECT_EQ(tum.num_pairs, 2u);
  EXPECT_NEAR(tum.translation_error_m.rmse, std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(tum.translation_error_m.min, 1.0, 1e-12);
  EXPECT_NEAR(tum.translation_error_m.max, std::sqrt(3.0), 1e-12);
  EXPECT_NEAR(tum.rotation_error_deg.max, 60.0, 1e-9);
  // Seconds select the same pairs here (stamps 1 s apart).
  script.delta_unit = RpeDeltaUnit::kSeconds;
  EXPECT_NEAR(ComputeRpe(gt, est, script).translation_error_m.rmse, std::sqrt(2.0), 1e-12);

  // The script matches each end to the closest ground-truth stamp: a ground truth at 10 Hz
  // gives the same pairs, and one 5 s away (beyond twice its median interval) none.
  std::vector<StampedPose> dense;
  for (int k = 0; k <= 30; ++k) {
    dense.push_back({0.1 * k, MakeSE3(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.1 * k, 0, 0))});
  }
  script.delta_unit = RpeDeltaUnit::kFrames;
  EXPECT_NEAR(ComputeRpe(dense, est, script).translation_error_m.rmse, std::sqrt(2.0), 1e-9);
  std::vector<StampedPose> late = gt;
  for (auto& p : late) p.stamp += 5.0;
  testing::ExpectInputError([&] { ComputeRpe(late, est, script); }, {"RPE"});
}

}  // namespace
}  // namespace reefmap
