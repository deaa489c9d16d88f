#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <random>
#include <vector>

#include "reefmap/core/navigation/diver_path.h"
#include "reefmap/core/navigation/diver_tracker.h"

namespace reefmap {
namespace {

using Matrix6 = Eigen::Matrix<double, 6, 6>;
using Vector6 = Eigen::Matrix<double, 6, 1>;

// Textbook Kalman filter with explicit A, H, Q, R (eqs. 3.2–3.3), no structure exploited.
struct ReferenceKalman {
  Matrix6 A, Q, P;
  Eigen::Matrix<double, 3, 6> H;
  Eigen::Matrix3d R;
  Vector6 x;
  bool init = false;
  DiverTrackerOptions o;

  explicit ReferenceKalman(const DiverTrackerOptions& opt) : o(opt) {
    A = Matrix6::Identity();
    for (int i = 0; i < 3; ++i) A(i, i + 3) = o.dt_s;
    H.setZero();
    for (int i = 0; i < 3; ++i) H(i, i) = 1.0;
    R = o.measurement_variance_m2 * Eigen::Matrix3d::Identity();
    if (o.process_noise == ProcessNoiseModel::kDiagonal) {
      Q = o.process_noise_diagonal * Matrix6::Identity();
    } else {
      const double dt = o.dt_s, q = o.accel_spectral_density_m2ps3;
      Q.setZero();
      for (int i = 0; i < 3; ++i) {
        Q(i, i) = q * dt * dt * dt / 3.0;
        Q(i, i + 3) = Q(i + 3, i) = q * dt * dt / 2.0;
        Q(i + 3, i + 3) = q * dt;
      }
    }
  }
  void Step(const std::optional<Eigen::Vector3d>& z) {
    if (!init) {
      if (!z) return;
      x << *z, 0, 0, 0;
      P.setZero();
      if (!o.zero_initial_covariance) {
        for (int i = 0; i < 3; ++i) {
          P(i, i) = o.measurement_variance_m2;
          P(i + 3, i + 3) = o.initial_velocity_variance_m2ps2;
        }
      }
      init = true;
      return;
    }
    x = A * x;
    P = A * P * A.transpose() + Q;
    if (!z) return;
    const Eigen::Vector3d innov = *z - H * x;
    const Eigen::Matrix3d Z = H * P * H.transpose() + R;
    const Eigen::Matrix<double, 6, 3> K = P * H.transpose() * Z.inverse();
    x = x + K * innov;
    P = P - K * H * P;
  }
};

// Diver on the thesis' 5·sin(0.2x) path; measurements with Gaussian noise, dropped in blind
// windows [20, 23) s and [40, 44) s.
struct Scenario {
  std::vector<Eigen::Vector3d> truth;
  std::vector<std::optional<Eigen::Vector3d>> measurements;
};

Scenario MakeScenario(int steps, double dt, double sigma, std::uint64_t seed) {
  DiverPathOptions po;
  po.speed_mps = 0.25;
  const DiverPath path(po);
  const TerrainHeightFn flat = [](double, double) { return -5.0; };
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0.0, sigma);
  Scenario s;
  for (int k = 0; k < steps; ++k) {
    const double t = k * dt;
    const Eigen::Vector3d p = path.At(t, flat).T_W_D.translation();
    s.truth.push_back(p);
    const Eigen::Vector3d z = p + Eigen::Vector3d(n(rng), n(rng), n(rng));
    const bool blind = (t >= 20.0 && t < 23.0) || (t >= 40.0 && t < 44.0);
    s.measurements.push_back(blind ? std::nullopt : std::optional<Eigen::Vector3d>(z));
  }
  return s;
}

void ExpectSameAsReference(const DiverTrackerOptions& o) {
  DiverTracker tracker(o);
  ReferenceKalman ref(o);
  const Scenario sc = MakeScenario(1200, o.dt_s, 0.2, 3);
  for (std::size_t k = 0; k < sc.measurements.size(); ++k) {
    const auto& z = sc.measurements[k];
    tracker.Step(z ? &*z : nullptr);
    ref.Step(z);
    ASSERT_EQ(tracker.initialized(), ref.init);
    ASSERT_LT((tracker.state() - ref.x).cwiseAbs().maxCoeff(), 1e-9) << "step " << k;
    ASSERT_LT((tracker.covariance() - ref.P).cwiseAbs().maxCoeff(), 1e-12) << "step " << k;
  }
}

TEST(DiverTracker, TunedDefaultEqualsReferenceImplementation) {
  ExpectSameAsReference(DiverTrackerOptions());
}

TEST(DiverTracker, ThesisPresetEqualsReferenceImplementation) {
  ExpectSameAsReference(DiverTrackerOptions::ForPreset(TrackerPreset::kThesis));
}

TEST(DiverTracker, PredictsThroughMissedDetectionsWithConstantVelocity) {
  DiverTracker tracker(DiverTrackerOptions{});
  for (int k = 0; k < 200; ++k) {
    const Eigen::Vector3d z(0.5 * 0.05 * k, 1.0, -3.0);  // 0.5 m/s along x, noise-free
    tracker.Step(&z);
  }
  const Eigen::Vector3d before = tracker.position();
  const double vx = tracker.velocity().x();
  EXPECT_NEAR(vx, 0.5, 0.02);
  for (int k = 0; k < 20; ++k) tracker.Step(nullptr);
  EXPECT_NEAR(tracker.position().x() - before.x(), vx * 1.0, 1e-9);
  EXPECT_GT(tracker.covariance()(0, 0), 0.0);
}

TEST(DiverTracker, ThesisPresetGainStaysNearZero) {
  // 120 s at 20 Hz with a detection every step: the best case for the thesis' filter.
  const DiverTrackerOptions o = DiverTrackerOptions::ForPreset(TrackerPreset::kThesis);
  DiverTracker tracker(o);
  const Scenario sc = MakeScenario(2400, o.dt_s, 0.2, 11);
  double max_gain = 0.0;
  for (const auto& z : sc.measurements) {
    tracker.Step(z ? &*z : nullptr);
    max_gain = std::max(max_gain, tracker.last_gain().norm());
  }
  // ‖K‖ (Frobenius) ≈ √3·(k³dt²/3)·ε at k = 2400: 2.0e-6; it never exceeds 2.5e-6.
  EXPECT_LT(max_gain, 2.5e-6);
  EXPECT_GT(max_gain, 0.0);
  // After 60 s (1200 steps) it is below 1e-6 (√3·1.44e-7 = 2.5e-7).
  DiverTracker half(o);
  for (int k = 0; k < 1200; ++k) {
    const auto& z = sc.measurements[k];
    half.Step(z ? &*z : nullptr);
  }
  EXPECT_LT(half.last_gain().norm(), 1e-6);
  // The estimate stays at the first measurement: the diver moved ~30 m, the estimate < 5 cm.
  const double travelled = (sc.truth.back() - sc.truth.front()).norm();
  EXPECT_GT(travelled, 25.0);
  EXPECT_LT((tracker.position() - *sc.measurements.front()).norm(), 0.05);
  EXPECT_LT(tracker.velocity().norm(), 1e-3);
}

TEST(DiverTracker, TunedDefaultTracksMovingDiverThroughBlindPeriods) {
  const DiverTrackerOptions o;
  DiverTracker tracker(o);
  const Scenario sc = MakeScenario(2400, o.dt_s, 0.2, 11);
  double sq = 0.0, blind_max = 0.0, raw_sq = 0.0;
  int n = 0, raw_n = 0;
  for (std::size_t k = 0; k < sc.measurements.size(); ++k) {
    const auto& z = sc.measurements[k];
    tracker.Step(z ? &*z : nullptr);
    if (k * o.dt_s < 5.0) continue;
    const double e = (tracker.position() - sc.truth[k]).norm();
    sq += e * e;
    ++n;
    if (!z) blind_max = std::max(blind_max, e);
    if (z) {
      raw_sq += (*z - sc.truth[k]).squaredNorm();
      ++raw_n;
    }
  }
  const double rmse = std::sqrt(sq / n);
  const double raw_rmse = std::sqrt(raw_sq / raw_n);  // ≈ 0.2·√3 = 0.35 m
  EXPECT_LT(rmse, 0.2);
  EXPECT_LT(rmse, 0.6 * raw_rmse);  // it smooths, not only follows
  EXPECT_LT(blind_max, 0.5);        // 4 s blind period on a curving path
}

TEST(DiverTracker, PresetNamesRoundTripAndOptionsValidate) {
  TrackerPreset p;
  ASSERT_TRUE(ParseEnum("thesis", &p).ok());
  EXPECT_EQ(p, TrackerPreset::kThesis);
  ASSERT_TRUE(ParseEnum(EnumName(TrackerPreset::kTuned), &p).ok());
  EXPECT_EQ(p, TrackerPreset::kTuned);
  EXPECT_FALSE(ParseEnum("kalman", &p).ok());
  const DiverTrackerOptions thesis = DiverTrackerOptions::ForPreset(TrackerPreset::kThesis);
  EXPECT_EQ(thesis.measurement_variance_m2, 1.0);
  EXPECT_EQ(thesis.process_noise_diagonal, 1e-13);
  EXPECT_TRUE(thesis.zero_initial_covariance);
  DiverTrackerOptions bad;
  bad.dt_s = 0.0;
  EXPECT_NE(bad.Validate().message().find("dt_s"), std::string::npos);
  bad = DiverTrackerOptions();
  bad.measurement_variance_m2 = -1.0;
  EXPECT_NE(bad.Validate().message().find("measurement_variance_m2"), std::string::npos);
}

}  // namespace
}  // namespace reefmap
