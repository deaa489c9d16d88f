#include <cmath>

#include <gtest/gtest.h>

#include "reefmap/datasets/noise/depth_noise.h"
#include "reefmap/datasets/noise/noise_presets.h"
#include "support/expect_error.h"
#include "support/temp_dir.h"

namespace reefmap {
namespace {

PinholeCamera Camera(double f = 300.0) {
  PinholeCamera c;
  c.width = 320;
  c.height = 240;
  c.fx = c.fy = f;
  c.cx = 159.5;
  c.cy = 119.5;
  return c;
}

struct Moments {
  double mean = 0, sigma = 0;
  std::int64_t n = 0;
};

template <class Fn>
Moments Stats(const cv::Mat& noisy, Fn error) {
  double sum = 0, sum2 = 0;
  Moments m;
  for (int v = 0; v < noisy.rows; ++v) {
    for (int u = 0; u < noisy.cols; ++u) {
      const float z = noisy.at<float>(v, u);
      if (z <= 0) continue;
      const double e = error(z);
      sum += e;
      sum2 += e * e;
      ++m.n;
    }
  }
  m.mean = sum / m.n;
  m.sigma = std::sqrt(sum2 / m.n - m.mean * m.mean);
  return m;
}

cv::Mat FrontoParallelNormals(const PinholeCamera& c) {
  return cv::Mat(c.height, c.width, CV_32FC3, cv::Scalar(0, 0, -1));
}

// 76800 samples: the sample σ has a relative standard error of 1/√(2n) ≈ 0.26 %, so a 3 %
// tolerance is > 10 standard errors; the mean's standard error is σ/√n ≈ 0.0036 σ.
TEST(DepthNoise, KinectAxialSigmaMatchesNguyenAtNormalIncidence) {
  const PinholeCamera cam = Camera();
  DepthNoiseOptions o;
  o.model = DepthNoiseModel::kKinect;
  for (double z : {1.0, 2.0, 3.0}) {
    const cv::Mat depth(cam.height, cam.width, CV_32FC1, cv::Scalar(z));
    std::mt19937_64 rng(17);
    const cv::Mat noisy = ApplyDepthNoise(depth, FrontoParallelNormals(cam), cam, o, rng);
    const Moments m = Stats(noisy, [z](float x) { return x - z; });
    const double expected = 0.0012 + 0.0019 * (z - 0.4) * (z - 0.4);
    EXPECT_EQ(m.n, cam.width * cam.height);
    EXPECT_NEAR(m.sigma, expected, 0.03 * expected) << "z = " << z;
    EXPECT_NEAR(m.mean, 0.0, 0.02 * expected) << "z = " << z;
  }
}

TEST(DepthNoise, KinectAngleTermGrowsWithIncidence) {
  // A long focal length makes every ray nearly parallel to the axis, so θ = 45° everywhere.
  const PinholeCamera cam = Camera(1e6);
  DepthNoiseOptions o;
  o.model = DepthNoiseModel::kKinect;
  o.axial_angle_m = 0.01;  // exaggerated so the angle term dominates
  const double z = 2.0, theta = 3.14159265358979 / 4;
  const cv::Mat depth(cam.height, cam.width, CV_32FC1, cv::Scalar(z));
  const cv::Mat normals(cam.height, cam.width, CV_32FC3,
                        cv::Scalar(std::sin(theta), 0, -std::cos(theta)));
  std::mt19937_64 rng(3);
  const Moments m = Stats(ApplyDepthNoise(depth, normals, cam, o, rng), [z](float x) { return x - z; });
  const double g = theta / (3.14159265358979 / 2 - theta);
  const double expected = 0.0012 + 0.0019 * 1.6 * 1.6 + 0.01 / std::sqrt(z) * g * g;
  EXPECT_NEAR(m.sigma, expected, 0.03 * expected);
}

TEST(DepthNoise, StereoDisparityIsQuantisedWithStatedSigma) {
  const PinholeCamera cam = Camera();
  DepthNoiseOptions o;
  o.model = DepthNoiseModel::kStereo;
  o.baseline_m = 0.1;
  o.focal_px = 500.0;
  o.disparity_sigma_px = 0.5;
  o.subpixel_levels = 8;
  const double z = 2.0, fb = 50.0, d_true = fb / z;
  const cv::Mat depth(cam.height, cam.width, CV_32FC1, cv::Scalar(z));
  std::mt19937_64 rng(5);
  const cv::Mat noisy = ApplyDepthNoise(depth, cv::Mat(), cam, o, rng);
  int off_grid = 0;
  const Moments m = Stats(noisy, [&](float x) {
    const double d = fb / x;
    if (std::abs(d * 8 - std::round(d * 8)) > 1e-3) ++off_grid;
    return d - d_true;
  });
  EXPECT_EQ(off_grid, 0);
  // Gaussian σ plus uniform quantisation noise q²/12 (q = 1/8 px).
  const double expected = std::sqrt(0.25 + 1.0 / 64.0 / 12.0);
  EXPECT_NEAR(m.sigma, expected, 0.03 * expected);
  EXPECT_NEAR(m.mean, 0.0, 0.01);
}

TEST(DepthNoise, IclNuimQuantisesToAnEighthPixel) {
  const PinholeCamera cam = Camera();
  DepthNoiseOptions o = LoadDepthNoisePreset("icl_nuim");
  o.focal_px = 480.0;
  const double z = 1.5, fb = 480.0 * 0.075;
  const cv::Mat depth(cam.height, cam.width, CV_32FC1, cv::Scalar(z));
  std::mt19937_64 rng(8);
  const cv::Mat noisy = ApplyDepthNoise(depth, FrontoParallelNormals(cam), cam, o, rng);
  int off_grid = 0;
  const Moments m = Stats(noisy, [&](float x) {
    const double d = fb / x;
    if (std::abs(d * 8 - std::round(d * 8)) > 1e-3) ++off_grid;
    return d - fb / z;
  });
  EXPECT_EQ(off_grid, 0);
  const double expected = std::sqrt(1.0 / 36.0 + 1.0 / 64.0 / 12.0);  // jitter is moot on a constant image
  EXPECT_NEAR(m.sigma, expected, 0.03 * expected);
}

TEST(DepthNoise, DropsOutOfRangeAndGrazingPixels) {
  const PinholeCamera cam = Camera(1e6);  // near-parallel rays: θ is the normal's tilt
  DepthNoiseOptions o;
  o.model = DepthNoiseModel::kNone;
  cv::Mat depth(cam.height, cam.width, CV_32FC1, cv::Scalar(2.0));
  depth.rowRange(0, 10).setTo(0.2);   // too near
  depth.rowRange(10, 20).setTo(9.0);  // too far
  cv::Mat normals = FrontoParallelNormals(cam);
  const double theta = 80.0 * 3.14159265358979 / 180.0;
  normals.rowRange(200, 240).setTo(cv::Scalar(std::sin(theta), 0, -std::cos(theta)));
  std::mt19937_64 rng(1);
  DepthNoiseSummary s;
  const cv::Mat out = ApplyDepthNoise(depth, normals, cam, o, rng, &s);
  EXPECT_EQ(s.dropped_range, 20 * cam.width);
  EXPECT_EQ(s.valid_out, 180 * cam.width);
  EXPECT_EQ(s.dropped_grazing, 40 * cam.width);
  EXPECT_EQ(cv::countNonZero(out.rowRange(0, 20)), 0);
  EXPECT_EQ(out.at<float>(100, 160), 2.0f);  // kNone leaves valid depth untouched
}

TEST(DepthNoise, SameSeedSameBytesOtherSeedDifferent) {
  const PinholeCamera cam = Camera();
  const cv::Mat depth(cam.height, cam.width, CV_32FC1, cv::Scalar(1.7));
  for (const char* preset : {"kinect_v1", "realsense_d435", "zed2_stereo", "icl_nuim"}) {
    const DepthNoiseOptions o = LoadDepthNoisePreset(preset);
    std::mt19937_64 a(99), b(99), c(100);
    const cv::Mat na = ApplyDepthNoise(depth, cv::Mat(), cam, o, a);
    const cv::Mat nb = ApplyDepthNoise(depth, cv::Mat(), cam, o, b);
    const cv::Mat nc = ApplyDepthNoise(depth, cv::Mat(), cam, o, c);
    EXPECT_EQ(cv::norm(na, nb, cv::NORM_INF), 0.0) << preset;
    EXPECT_GT(cv::norm(na, nc, cv::NORM_INF), 0.0) << preset;
  }
}

TEST(NoisePresets, ShippedPresetsLoadAndBadKeysAreNamed) {
  EXPECT_EQ(LoadDepthNoisePreset("kinect_v1").model, DepthNoiseModel::kKinect);
  EXPECT_EQ(LoadDepthNoisePreset("realsense_d435").baseline_m, 0.05);
  EXPECT_EQ(LoadDepthNoisePreset("zed2_stereo").model, DepthNoiseModel::kStereo);
  testing::TempDir dir;
  testing::WriteTextFile(dir / "typo.yaml", "model: kinect\nbaseline_mm: 75\n");
  testing::ExpectInputError([&] { LoadDepthNoisePreset((dir / "typo.yaml").string()); },
                            {"typo.yaml", "baseline_mm"});
  testing::WriteTextFile(dir / "model.yaml", "model: lidar\n");
  testing::ExpectInputError([&] { LoadDepthNoisePreset((dir / "model.yaml").string()); },
                            {"model.yaml:1", "model: unknown depth noise model 'lidar' (valid: none, kinect, stereo, icl_nuim)"});
  testing::WriteTextFile(dir / "range.yaml", "min_depth_m: 5\nmax_depth_m: 1\n");
  testing::ExpectInputError([&] { LoadDepthNoisePreset((dir / "range.yaml").string()); },
                            {"range.yaml", "max_depth_m"});
  testing::ExpectInputError([] { LoadDepthNoisePreset("kinect_v9"); }, {"kinect_v9"});
  DepthNoiseModel model = DepthNoiseModel::kNone;
  EXPECT_TRUE(ParseEnum(EnumName(DepthNoiseModel::kIclNuim), &model).ok());
  EXPECT_EQ(model, DepthNoiseModel::kIclNuim);
  EXPECT_FALSE(ParseEnum("Kinect", &model).ok());
}

}  // namespace
}  // namespace reefmap
