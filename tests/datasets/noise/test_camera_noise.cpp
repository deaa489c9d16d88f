#include <cmath>

#include <gtest/gtest.h>

#include "reefmap/datasets/noise/camera_noise.h"
#include "support/expect_error.h"

namespace reefmap {
namespace {

PinholeCamera Camera(int w = 160, int h = 120) {
  return {100.0, 100.0, 0.5 * (w - 1), 0.5 * (h - 1), w, h};
}

cv::Mat Solid(const PinholeCamera& c, const cv::Vec3b& rgb) {
  return cv::Mat(c.height, c.width, CV_8UC3, cv::Scalar(rgb[0], rgb[1], rgb[2]));
}

TEST(CameraNoise, NonePassesTheImageThroughExactly) {
  const PinholeCamera cam = Camera();
  cv::Mat rgb(cam.height, cam.width, CV_8UC3);
  cv::randu(rgb, 0, 256);
  std::mt19937_64 rng(1);
  const cv::Mat out = ApplyCameraNoise(rgb, cam, CameraNoiseOptions::None(), rng);
  EXPECT_EQ(cv::norm(out, rgb, cv::NORM_INF), 0.0);
}

TEST(CameraNoise, ShotAndReadNoiseHaveThePhotonStatistics) {
  // Poisson photo-electrons plus Gaussian read noise, in digital numbers of full scale 255:
  // variance = (s·N + r²) / N² · 255², independently of the implementation's constants.
  const PinholeCamera cam = Camera(200, 200);
  CameraNoiseOptions o = CameraNoiseOptions::None();
  o.full_well_electrons = 1000.0;
  o.read_noise_electrons = 8.0;
  for (int level : {20, 128, 230}) {
    std::mt19937_64 rng(level);
    const cv::Mat out = ApplyCameraNoise(Solid(cam, {static_cast<std::uint8_t>(level), 0, 0}), cam, o, rng);
    cv::Mat red;
    cv::extractChannel(out, red, 0);
    cv::Scalar mean, stddev;
    cv::meanStdDev(red, mean, stddev);
    const double s = level / 255.0;
    const double expected_sigma = std::sqrt(s * 1000.0 + 64.0) / 1000.0 * 255.0;
    EXPECT_NEAR(mean[0], level, 0.1) << level;
    // 40k samples: the sample σ is within ~1 % of the truth; quantisation adds 1/12 DN².
    EXPECT_NEAR(stddev[0], std::sqrt(expected_sigma * expected_sigma + 1.0 / 12.0),
                0.04 * expected_sigma) << level;
  }
  // Brighter pixels are noisier in DN but cleaner relative to their signal (shot noise ∝ √s).
}

TEST(CameraNoise, BayerDemosaicingKeepsFlatColoursAndFringesEdges) {
  const PinholeCamera cam = Camera(64, 48);
  CameraNoiseOptions o = CameraNoiseOptions::None();
  o.bayer = true;
  std::mt19937_64 rng(2);
  const cv::Vec3b colour(30, 60, 230);
  const cv::Mat flat = ApplyCameraNoise(Solid(cam, colour), cam, o, rng);
  for (int v = 2; v < cam.height - 2; ++v) {
    for (int u = 2; u < cam.width - 2; ++u) {
      ASSERT_EQ(flat.at<cv::Vec3b>(v, u), colour) << u << ", " << v;
    }
  }
  // A vertical edge between pure red and pure blue: channels interpolated across it take
  // values from the other side, so the pixels next to the edge show colours neither side has.
  cv::Mat edge = Solid(cam, {255, 0, 0});
  edge.colRange(32, 64).setTo(cv::Scalar(0, 0, 255));
  const cv::Mat out = ApplyCameraNoise(edge, cam, o, rng);
  int mixed = 0;
  for (int v = 2; v < cam.height - 2; ++v) {
    for (int u = 30; u < 34; ++u) {
      const cv::Vec3b p = out.at<cv::Vec3b>(v, u);
      if (p != cv::Vec3b(255, 0, 0) && p != cv::Vec3b(0, 0, 255)) ++mixed;
    }
    EXPECT_EQ(out.at<cv::Vec3b>(v, 10), cv::Vec3b(255, 0, 0));
    EXPECT_EQ(out.at<cv::Vec3b>(v, 50), cv::Vec3b(0, 0, 255));
  }
  EXPECT_GT(mixed, cam.height);
}

TEST(CameraNoise, VignettingFollowsTheCosineFourthLaw) {
  const PinholeCamera cam = Camera(161, 121);
  CameraNoiseOptions o = CameraNoiseOptions::None();
  o.vignetting = 0.6;
  std::mt19937_64 rng(3);
  const cv::Mat out = ApplyCameraNoise(Solid(cam, {200, 200, 200}), cam, o, rng);
  EXPECT_EQ(out.at<cv::Vec3b>(60, 80)[1], 200);  // the principal point sees the full signal
  // The corner's field angle from the focal length: tan θ = √(80² + 60²) / 100.
  const double theta = std::atan(std::hypot(80.0, 60.0) / 100.0);
  const double gain = 1.0 - 0.6 * (1.0 - std::pow(std::cos(theta), 4));
  EXPECT_NEAR(out.at<cv::Vec3b>(0, 0)[1], 200.0 * gain, 0.51);
  EXPECT_NEAR(out.at<cv::Vec3b>(120, 160)[2], 200.0 * gain, 0.51);
}

TEST(CameraNoise, BlurSpreadsAnEdge) {
  const PinholeCamera cam = Camera(64, 16);
  CameraNoiseOptions o = CameraNoiseOptions::None();
  o.blur_sigma_px = 2.0;
  cv::Mat edge = Solid(cam, {0, 0, 0});
  edge.colRange(32, 64).setTo(cv::Scalar(255, 255, 255));
  std::mt19937_64 rng(4);
  const cv::Mat out = ApplyCameraNoise(edge, cam, o, rng);
  // A Gaussian edge: Φ(0.5/σ) of full scale one pixel right of the edge, Φ(−1.5/σ) two left.
  const auto phi = [](double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); };
  EXPECT_NEAR(out.at<cv::Vec3b>(8, 32)[0], 255.0 * phi(0.5 / 2.0), 3.0);
  EXPECT_NEAR(out.at<cv::Vec3b>(8, 30)[0], 255.0 * phi(-1.5 / 2.0), 3.0);
  EXPECT_EQ(out.at<cv::Vec3b>(8, 2)[0], 0);
}

TEST(CameraNoise, InvalidOptionsAndImagesNameTheField) {
  using testing::ExpectInputError;
  const PinholeCamera cam = Camera();
  const cv::Mat rgb = Solid(cam, {10, 20, 30});
  std::mt19937_64 rng(5);
  CameraNoiseOptions o;
  o.vignetting = 1.5;
  ExpectInputError([&] { ApplyCameraNoise(rgb, cam, o, rng); }, {"camera_noise.vignetting"});
  o = CameraNoiseOptions();
  o.blur_sigma_px = -1.0;
  ExpectInputError([&] { ApplyCameraNoise(rgb, cam, o, rng); }, {"camera_noise.blur_sigma_px"});
  o = CameraNoiseOptions();
  o.full_well_electrons = 5.0;
  ExpectInputError([&] { ApplyCameraNoise(rgb, cam, o, rng); }, {"camera_noise.full_well_electrons"});
  o = CameraNoiseOptions::None();
  o.read_noise_electrons = 3.0;
  ExpectInputError([&] { ApplyCameraNoise(rgb, cam, o, rng); }, {"read_noise_electrons", "full_well"});
  o = CameraNoiseOptions();
  o.read_noise_electrons = std::nan("");
  ExpectInputError([&] { ApplyCameraNoise(rgb, cam, o, rng); }, {"camera_noise.read_noise_electrons"});
  ExpectInputError([&] { ApplyCameraNoise(rgb, Camera(80, 60), CameraNoiseOptions(), rng); },
                   {"160x120", "80x60"});
  ExpectInputError([&] { ApplyCameraNoise(cv::Mat(120, 160, CV_8UC1), cam, CameraNoiseOptions(), rng); },
                   {"CV_8UC3"});
}

}  // namespace
}  // namespace reefmap
