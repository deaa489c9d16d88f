#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "reefmap/core/navigation/diver_detector.h"

namespace reefmap {
namespace {

PinholeCamera SmallCamera() { return PinholeCamera{100.0, 100.0, 79.5, 59.5, 160, 120}; }

// Diver pixels in a rectangle, a sloped depth everywhere (so centre lines hit varied depths).
void MakeImages(int x0, int y0, int x1, int y1, cv::Mat* labels, cv::Mat* depth) {
  *labels = cv::Mat(120, 160, CV_16UC1, cv::Scalar(0));
  *depth = cv::Mat(120, 160, CV_32FC1);
  for (int v = 0; v < 120; ++v)
    for (int u = 0; u < 160; ++u) depth->at<float>(v, u) = 3.0f + 0.01f * u - 0.005f * v;
  (*labels)(cv::Rect(x0, y0, x1 - x0 + 1, y1 - y0 + 1)).setTo(1);
  depth->at<float>(y0 + 3, (x0 + x1) / 2) = 0.0f;  // a hole on the vertical centre line
}

// Eq. 3.1 written out: every pixel of the box with u = uc or v = vc and valid depth.
Eigen::Vector3d ReferenceMean(const cv::Mat& depth, const PinholeCamera& cam, const SE3d& T_W_C,
                              const BoundingBox& b, int* n) {
  const int uc = (b.x_min + b.x_max) / 2, vc = (b.y_min + b.y_max) / 2;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  *n = 0;
  for (int v = b.y_min; v <= b.y_max; ++v)
    for (int u = b.x_min; u <= b.x_max; ++u) {
      if (u != uc && v != vc) continue;
      const float z = depth.at<float>(v, u);
      if (!(z > 0.0f)) continue;
      sum += T_W_C * cam.BackProject(u, v, z);
      ++*n;
    }
  return sum / *n;
}

TEST(DiverDetector, BoxAndCentreLineMeanMatchEquation31) {
  cv::Mat labels, depth;
  MakeImages(40, 30, 81, 70, &labels, &depth);
  const PinholeCamera cam = SmallCamera();
  const SE3d T_W_C =
      MakeSE3(Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix(),
              Eigen::Vector3d(1.0, -2.0, -3.0));
  std::mt19937_64 rng(1);
  const DiverDetection d = DetectDiver(labels, depth, cam, T_W_C, DiverDetectorOptions{}, &rng);
  ASSERT_TRUE(d.detected);
  EXPECT_FALSE(d.false_positive);
  EXPECT_EQ(d.diver_pixels, 42 * 41);
  EXPECT_EQ(d.box.x_min, 40);
  EXPECT_EQ(d.box.x_max, 81);
  EXPECT_EQ(d.box.y_min, 30);
  EXPECT_EQ(d.box.y_max, 70);
  int n = 0;
  const Eigen::Vector3d ref = ReferenceMean(depth, cam, T_W_C, d.box, &n);
  EXPECT_EQ(d.num_points, n);
  EXPECT_EQ(n, 41 + 42 - 1 - 1);  // two lines sharing a pixel, minus the hole
  EXPECT_LT((d.p_W - ref).norm(), 1e-9);
  // The centre offset moves the mean along the viewing ray from the camera centre.
  DiverDetectorOptions shifted;
  shifted.surface_to_centre_m = 0.5;
  const DiverDetection s = DetectDiver(labels, depth, cam, T_W_C, shifted, &rng);
  const Eigen::Vector3d ray = (ref - T_W_C.translation()).normalized();
  EXPECT_LT((s.p_W - (ref + 0.5 * ray)).norm(), 1e-9);
}

TEST(DiverDetector, DiverMaskDropsBackgroundOnTheCentreLinesTheThesisKeepsIt) {
  // An L-shaped diver: its box's centre lines cross background (depth 8 m, e.g. the seabed).
  cv::Mat labels(120, 160, CV_16UC1, cv::Scalar(0));
  cv::Mat depth(120, 160, CV_32FC1, cv::Scalar(8.0f));
  labels(cv::Rect(40, 30, 10, 41)).setTo(1);  // vertical bar, u 40..49, v 30..70
  labels(cv::Rect(40, 61, 41, 10)).setTo(1);  // horizontal bar, u 40..80, v 61..70
  depth.setTo(3.0f, labels == 1);
  const PinholeCamera cam = SmallCamera();
  std::mt19937_64 rng(1);
  DiverDetectorOptions thesis;
  thesis.centre_line_pixels = CentreLinePixels::kAll;
  const DiverDetection all = DetectDiver(labels, depth, cam, SE3d::Identity(), thesis, &rng);
  const DiverDetection mask =
      DetectDiver(labels, depth, cam, SE3d::Identity(), DiverDetectorOptions{}, &rng);
  ASSERT_TRUE(all.has_measurement && mask.has_measurement);
  // Box u 40..80, v 30..70: centre lines u = 60 (diver only on v 61..70) and v = 50 (u 40..49).
  EXPECT_EQ(all.num_points, 41 + 41 - 1);
  EXPECT_EQ(mask.num_points, 10 + 10);
  EXPECT_NEAR(mask.p_W.z(), 3.0, 1e-6);      // only diver depths
  EXPECT_GT(all.p_W.z(), 3.0 + 0.5 * 5.0);   // mostly background: pulled towards 8 m
  CentreLinePixels parsed;
  EXPECT_TRUE(ParseEnum("all", &parsed).ok());
  EXPECT_EQ(parsed, CentreLinePixels::kAll);
  EXPECT_FALSE(ParseEnum("median", &parsed).ok());
}

TEST(DiverDetector, TooFewPixelsIsNoDetection) {
  cv::Mat labels, depth;
  MakeImages(10, 10, 14, 14, &labels, &depth);  // 25 pixels
  std::mt19937_64 rng(1);
  DiverDetectorOptions o;
  o.min_pixels = 26;
  EXPECT_FALSE(DetectDiver(labels, depth, SmallCamera(), SE3d::Identity(), o, &rng).detected);
  o.min_pixels = 25;
  EXPECT_TRUE(DetectDiver(labels, depth, SmallCamera(), SE3d::Identity(), o, &rng).detected);
}

TEST(DiverDetector, MissProbabilityIsHonoured) {
  cv::Mat labels, depth;
  MakeImages(40, 30, 81, 70, &labels, &depth);
  DiverDetectorOptions o;
  o.miss_probability = 0.3;
  std::mt19937_64 rng(5);
  int hits = 0;
  const int trials = 3000;
  for (int i = 0; i < trials; ++i)
    hits += DetectDiver(labels, depth, SmallCamera(), SE3d::Identity(), o, &rng).detected;
  // Binomial σ = √(3000·0.3·0.7) ≈ 25 detections; allow 4σ.
  EXPECT_NEAR(hits, 0.7 * trials, 100);
}

TEST(DiverDetector, FalsePositivesOnlyWithoutDiverAndInsideImage) {
  cv::Mat labels(120, 160, CV_16UC1, cv::Scalar(0)), depth(120, 160, CV_32FC1, cv::Scalar(4.0f));
  DiverDetectorOptions o;
  o.false_positive_probability = 1.0;
  o.false_positive_min_size_px = 10;
  o.false_positive_max_size_px = 30;
  std::mt19937_64 rng(9);
  for (int i = 0; i < 200; ++i) {
    const DiverDetection d = DetectDiver(labels, depth, SmallCamera(), SE3d::Identity(), o, &rng);
    ASSERT_TRUE(d.detected);
    ASSERT_TRUE(d.false_positive);
    ASSERT_TRUE(d.has_measurement);
    const int w = d.box.x_max - d.box.x_min + 1, h = d.box.y_max - d.box.y_min + 1;
    ASSERT_GE(w, 10);
    ASSERT_LE(w, 30);
    ASSERT_GE(h, 10);
    ASSERT_LE(h, 30);
    ASSERT_GE(d.box.x_min, 0);
    ASSERT_LT(d.box.x_max, 160);
    ASSERT_GE(d.box.y_min, 0);
    ASSERT_LT(d.box.y_max, 120);
    ASSERT_NEAR(d.p_W.z(), 4.0, 1e-6);
  }
  // With the diver visible no false positive replaces the true box.
  MakeImages(40, 30, 81, 70, &labels, &depth);
  EXPECT_FALSE(DetectDiver(labels, depth, SmallCamera(), SE3d::Identity(), o, &rng).false_positive);
}

TEST(DiverDetector, BoxNoiseHasTheConfiguredSpread) {
  cv::Mat labels, depth;
  MakeImages(40, 30, 81, 70, &labels, &depth);
  DiverDetectorOptions o;
  o.box_noise_sigma_px = 2.0;
  std::mt19937_64 rng(13);
  double sum = 0.0, sq = 0.0;
  const int trials = 4000;
  for (int i = 0; i < trials; ++i) {
    const double e =
        DetectDiver(labels, depth, SmallCamera(), SE3d::Identity(), o, &rng).box.x_min - 40.0;
    sum += e;
    sq += e * e;
  }
  const double mean = sum / trials, stddev = std::sqrt(sq / trials - mean * mean);
  // Rounding adds 1/12 px² of variance: √(4 + 1/12) = 2.02.
  EXPECT_NEAR(mean, 0.0, 0.15);
  EXPECT_NEAR(stddev, 2.02, 0.1);
}

TEST(DiverDetector, SameSeedSameDetections) {
  cv::Mat labels, depth;
  MakeImages(40, 30, 81, 70, &labels, &depth);
  DiverDetectorOptions o;
  o.box_noise_sigma_px = 3.0;
  o.miss_probability = 0.2;
  std::mt19937_64 a(21), b(21);
  for (int i = 0; i < 50; ++i) {
    const DiverDetection da = DetectDiver(labels, depth, SmallCamera(), SE3d::Identity(), o, &a);
    const DiverDetection db = DetectDiver(labels, depth, SmallCamera(), SE3d::Identity(), o, &b);
    ASSERT_EQ(da.detected, db.detected);
    ASSERT_EQ(da.box.x_min, db.box.x_min);
    ASSERT_EQ(da.p_W, db.p_W);
  }
}

TEST(DiverDetector, WrongImagesThrowNamingTheImage) {
  cv::Mat labels, depth;
  MakeImages(40, 30, 81, 70, &labels, &depth);
  std::mt19937_64 rng(1);
  cv::Mat labels8;
  labels.convertTo(labels8, CV_8U);
  try {
    DetectDiver(labels8, depth, SmallCamera(), SE3d::Identity(), DiverDetectorOptions{}, &rng);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("label image"), std::string::npos);
  }
  PinholeCamera other = SmallCamera();
  other.width = 320;
  EXPECT_THROW(DetectDiver(labels, depth, other, SE3d::Identity(), DiverDetectorOptions{}, &rng),
               InputError);
  DiverDetectorOptions bad;
  bad.miss_probability = 1.5;
  EXPECT_NE(bad.Validate().message().find("miss_probability"), std::string::npos);
}

}  // namespace
}  // namespace reefmap
