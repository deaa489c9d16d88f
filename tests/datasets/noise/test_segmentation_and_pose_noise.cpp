#include <cmath>

#include <gtest/gtest.h>

#include "reefmap/datasets/noise/pose_drift.h"
#include "reefmap/datasets/noise/segmentation_noise.h"
#include "reefmap/datasets/trajectory/scripted_paths.h"
#include "support/expect_error.h"

namespace reefmap {
namespace {

ClassList ThreeClasses() {
  return ClassList({{0, "sand", 1, 1, 1}, {1, "rock", 2, 2, 2}, {5, "coral", 3, 3, 3}});
}

TEST(SegmentationNoise, ConfusionRatesMatchTheMatrix) {
  const cv::Mat labels(240, 320, CV_16UC1, cv::Scalar(1));  // all "rock"
  SegmentationNoiseOptions o;
  o.confusion_matrix = {{1.0, 0.0, 0.0}, {0.1, 0.7, 0.2}, {0.0, 0.0, 1.0}};
  for (int cell : {1, 8}) {
    o.confusion_cell_px = cell;
    std::mt19937_64 rng(21);
    SegmentationNoiseSummary s;
    const cv::Mat noisy = ApplySegmentationNoise(labels, ThreeClasses(), o, rng, &s);
    const double n = static_cast<double>(labels.total());
    // Per pixel: n = 76800, σ(rate) ≤ 0.0017; per 8×8 cell: 1200 cells, σ ≤ 0.014.
    const double tolerance = cell == 1 ? 0.01 : 0.05;
    EXPECT_NEAR(cv::countNonZero(noisy == 0) / n, 0.1, tolerance) << "cell " << cell;
    EXPECT_NEAR(cv::countNonZero(noisy == 1) / n, 0.7, tolerance) << "cell " << cell;
    EXPECT_NEAR(cv::countNonZero(noisy == 5) / n, 0.2, tolerance) << "cell " << cell;
    EXPECT_EQ(s.changed_confusion, labels.total() - cv::countNonZero(noisy == 1));
  }
}

TEST(SegmentationNoise, BoundaryShiftsMoveTheBorderByKPixels) {
  cv::Mat labels(40, 80, CV_16UC1, cv::Scalar(0));
  labels.colRange(40, 80).setTo(5);
  SegmentationNoiseOptions o;
  o.boundary_shifts = {{5, 3}};
  std::mt19937_64 rng(1);
  cv::Mat grown = ApplySegmentationNoise(labels, ThreeClasses(), o, rng);
  for (int u = 0; u < 80; ++u) EXPECT_EQ(grown.at<std::uint16_t>(20, u), u >= 37 ? 5 : 0) << u;
  o.boundary_shifts = {{5, -3}};
  cv::Mat shrunk = ApplySegmentationNoise(labels, ThreeClasses(), o, rng);
  for (int u = 0; u < 80; ++u) EXPECT_EQ(shrunk.at<std::uint16_t>(20, u), u >= 43 ? 5 : 0) << u;
}

TEST(SegmentationNoise, BlobsDropDiscsAndUnknownStaysUnknown) {
  cv::Mat labels(120, 160, CV_16UC1, cv::Scalar(0));
  labels.row(0).setTo(kUnknownClassId);
  SegmentationNoiseOptions o;
  o.confusion_matrix = {{0.0, 1.0, 0.0}, {0.0, 1.0, 0.0}, {0.0, 0.0, 1.0}};
  o.blobs_per_frame = 3;
  o.blob_min_radius_px = o.blob_max_radius_px = 10.0;
  std::mt19937_64 rng(4);
  SegmentationNoiseSummary s;
  const cv::Mat noisy = ApplySegmentationNoise(labels, ThreeClasses(), o, rng, &s);
  EXPECT_GT(s.changed_blobs, 100);
  EXPECT_LE(s.changed_blobs, 3 * 3.1416 * 11 * 11);
  EXPECT_EQ(cv::countNonZero(noisy == kUnknownClassId), 160 + s.changed_blobs -
                                                            cv::countNonZero(noisy.row(0) != kUnknownClassId));
  EXPECT_EQ(cv::countNonZero(noisy == 0), 0);  // every known pixel was confused to rock
}

TEST(SegmentationNoise, RejectsMismatchedInput) {
  using testing::ExpectInputError;
  const cv::Mat labels(10, 10, CV_16UC1, cv::Scalar(3));
  std::mt19937_64 rng(1);
  ExpectInputError([&] { ApplySegmentationNoise(labels, ThreeClasses(), {}, rng); },
                   {"label 3", "not in the class list"});
  SegmentationNoiseOptions o;
  o.confusion_matrix = {{0.5, 0.4}, {0.0, 1.0}};
  ExpectInputError([&] { ApplySegmentationNoise(labels, ThreeClasses(), o, rng); },
                   {"confusion_matrix row 0", "sums to"});
  o.confusion_matrix = {{1.0}};
  ExpectInputError([&] { ApplySegmentationNoise(cv::Mat(10, 10, CV_16UC1, cv::Scalar(0)), ThreeClasses(), o, rng); },
                   {"1 rows", "3 classes"});
}

TEST(ClassProbabilities, SoftmaxWithTemperature) {
  cv::Mat labels(20, 30, CV_16UC1, cv::Scalar(5));
  labels.at<std::uint16_t>(0, 0) = kUnknownClassId;
  ClassProbabilityOptions o;
  o.logit_sigma = 0.0;
  o.confidence_logit = 2.0;
  std::mt19937_64 rng(1);
  for (double temperature : {0.5, 1.0, 4.0}) {
    o.temperature = temperature;
    const cv::Mat p = MakeClassProbabilities(labels, ThreeClasses(), o, rng);
    ASSERT_EQ(p.type(), CV_32FC3);
    const cv::Vec3f q = p.at<cv::Vec3f>(5, 5);
    const double e = std::exp(2.0 / temperature);
    EXPECT_NEAR(q[2], e / (e + 2.0), 1e-6);
    EXPECT_NEAR(q[0] + q[1] + q[2], 1.0, 1e-6);
    EXPECT_NEAR(p.at<cv::Vec3f>(0, 0)[1], 1.0 / 3.0, 1e-6);
  }
  // With logit noise the labelled class still wins most pixels, more so with a larger margin.
  o.temperature = 1.0;
  o.logit_sigma = 1.0;
  auto win_rate = [&](double margin) {
    o.confidence_logit = margin;
    std::mt19937_64 r(2);
    const cv::Mat p = MakeClassProbabilities(labels, ThreeClasses(), o, r);
    int wins = 0;
    for (int v = 1; v < p.rows; ++v) {
      for (int u = 0; u < p.cols; ++u) {
        const cv::Vec3f q = p.at<cv::Vec3f>(v, u);
        wins += q[2] > q[0] && q[2] > q[1];
      }
    }
    return wins / 570.0;
  };
  EXPECT_LT(win_rate(0.5), win_rate(3.0));
  EXPECT_GT(win_rate(3.0), 0.9);
}

TEST(PoseDrift, TranslationRandomWalkHasStatedSigma) {
  StraightLineOptions line;
  line.start_m = {0, 0, 2};
  line.end_m = {10, 0, 2};
  line.timing.speed_mps = 1.0;
  line.timing.frame_rate_hz = 10.0;
  const Trajectory gt = MakeStraightLine(line);
  PoseDriftOptions o;
  o.translation_sigma_m_per_sqrt_m = 0.05;
  o.yaw_sigma_rad_per_sqrt_m = 0.0;
  // 400 seeds × 3 axes = 1200 end-point errors: σ's relative standard error ≈ 2 %.
  double sum = 0, sum2 = 0;
  int n = 0;
  for (std::uint64_t seed = 0; seed < 400; ++seed) {
    std::mt19937_64 rng(seed);
    const Trajectory odo = ApplyPoseDrift(gt, o, rng);
    ASSERT_EQ(odo.size(), gt.size());
    EXPECT_TRUE(odo.front().T.isApprox(gt.front().T, 0.0));
    EXPECT_EQ(odo.back().stamp, gt.back().stamp);
    const Eigen::Vector3d e = odo.back().T.translation() - gt.back().T.translation();
    for (int k = 0; k < 3; ++k, ++n) {
      sum += e[k];
      sum2 += e[k] * e[k];
    }
  }
  const double expected = 0.05 * std::sqrt(10.0);
  const double mean = sum / n, sigma = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(sigma, expected, 0.08 * expected);
  EXPECT_NEAR(mean, 0.0, 4.0 * expected / std::sqrt(n));
}

TEST(PoseDrift, YawRandomWalkHasStatedSigma) {
  StraightLineOptions line;
  line.start_m = {0, 0, 2};
  line.end_m = {8, 0, 2};
  const Trajectory gt = MakeStraightLine(line);
  PoseDriftOptions o;
  o.translation_sigma_m_per_sqrt_m = 0.0;
  o.yaw_sigma_rad_per_sqrt_m = 0.01;
  double sum2 = 0;
  const int runs = 800;  // σ's relative standard error ≈ 2.5 %
  for (int seed = 0; seed < runs; ++seed) {
    std::mt19937_64 rng(seed);
    const Trajectory odo = ApplyPoseDrift(gt, o, rng);
    const Eigen::Matrix3d dR = odo.back().T.rotation() * gt.back().T.rotation().transpose();
    const double yaw = std::atan2(dR(1, 0), dR(0, 0));
    sum2 += yaw * yaw;
    // Yaw error about world z only: the vertical stays vertical.
    EXPECT_NEAR(dR(2, 2), 1.0, 1e-9);
  }
  const double expected = 0.01 * std::sqrt(8.0);
  EXPECT_NEAR(std::sqrt(sum2 / runs), expected, 0.1 * expected);
}

}  // namespace
}  // namespace reefmap
