#include "reefmap/datasets/noise/camera_noise.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <opencv2/imgproc.hpp>

namespace reefmap {
namespace {

bool FiniteNonNegative(double x) { return std::isfinite(x) && x >= 0.0; }

// Channel of the RGGB filter over pixel (u, v): 0 = R, 1 = G, 2 = B.
int BayerChannel(int u, int v) { return (v & 1) == 0 ? ((u & 1) == 0 ? 0 : 1) : ((u & 1) == 0 ? 1 : 2); }

}  // namespace

CameraNoiseOptions CameraNoiseOptions::None() {
  CameraNoiseOptions o;
  o.vignetting = 0.0;
  o.blur_sigma_px = 0.0;
  o.bayer = false;
  o.full_well_electrons = 0.0;
  o.read_noise_electrons = 0.0;
  return o;
}

bool CameraNoiseOptions::enabled() const {
  return vignetting > 0.0 || blur_sigma_px > 0.0 || bayer || full_well_electrons > 0.0;
}

Status CameraNoiseOptions::Validate() const {
  if (!(vignetting >= 0.0 && vignetting <= 1.0)) {
    return Status::Error("vignetting must lie in [0, 1] (got " + std::to_string(vignetting) + ")");
  }
  if (!FiniteNonNegative(blur_sigma_px) || blur_sigma_px > 20.0) {
    return Status::Error("blur_sigma_px must lie in [0, 20] (got " + std::to_string(blur_sigma_px) + ")");
  }
  if (!FiniteNonNegative(full_well_electrons)) {
    return Status::Error("full_well_electrons must be finite and >= 0 (got " +
                         std::to_string(full_well_electrons) + ")");
  }
  if (full_well_electrons > 0.0 && full_well_electrons < 10.0) {
    return Status::Error("full_well_electrons must be 0 (no noise) or >= 10 (got " +
                         std::to_string(full_well_electrons) + ")");
  }
  if (!FiniteNonNegative(read_noise_electrons)) {
    return Status::Error("read_noise_electrons must be finite and >= 0 (got " +
                         std::to_string(read_noise_electrons) + ")");
  }
  if (read_noise_electrons > 0.0 && full_well_electrons == 0.0) {
    return Status::Error("read_noise_electrons needs full_well_electrons > 0 (electrons per full scale)");
  }
  return Status::Ok();
}

cv::Mat ApplyCameraNoise(const cv::Mat& rgb, const PinholeCamera& camera,
                         const CameraNoiseOptions& o, std::mt19937_64& rng) {
  o.Validate().WithContext("camera_noise.").ThrowIfError();
  if (rgb.type() != CV_8UC3) throw InputError("camera noise: the image must be CV_8UC3 RGB");
  if (rgb.cols != camera.width || rgb.rows != camera.height) {
    throw InputError("camera noise: the image is " + std::to_string(rgb.cols) + "x" +
                     std::to_string(rgb.rows) + " but the camera is " + std::to_string(camera.width) +
                     "x" + std::to_string(camera.height));
  }
  if (!o.enabled()) return rgb.clone();
  // Lens: linear signal in [0, 1], vignetted, blurred.
  cv::Mat signal;
  rgb.convertTo(signal, CV_32FC3, 1.0 / 255.0);
  if (o.vignetting > 0.0) {
    for (int v = 0; v < signal.rows; ++v) {
      const double y = (v - camera.cy) / camera.fy;
      float* px = signal.ptr<float>(v);
      for (int u = 0; u < signal.cols; ++u, px += 3) {
        const double x = (u - camera.cx) / camera.fx;
        const double r2 = 1.0 + x * x + y * y;
        const float gain = static_cast<float>(1.0 - o.vignetting * (1.0 - 1.0 / (r2 * r2)));
        for (int c = 0; c < 3; ++c) px[c] *= gain;
      }
    }
  }
  if (o.blur_sigma_px > 0.0) {
    cv::GaussianBlur(signal, signal, cv::Size(0, 0), o.blur_sigma_px, o.blur_sigma_px,
                     cv::BORDER_REFLECT);
  }
  // Sensor: electrons → noisy digital number of one sample.
  std::normal_distribution<double> gauss(0.0, 1.0);
  const double full_well = o.full_well_electrons;
  const auto sense = [&](float s) {
    double value = std::max(0.0, static_cast<double>(s));
    if (full_well > 0.0) {
      const double electrons = value * full_well;
      const double sigma = std::sqrt(electrons + o.read_noise_electrons * o.read_noise_electrons);
      value = (electrons + sigma * gauss(rng)) / full_well;
    }
    return static_cast<std::uint8_t>(std::clamp(std::lround(value * 255.0), 0L, 255L));
  };
  if (o.bayer) {
    cv::Mat mosaic(signal.size(), CV_8UC1);
    for (int v = 0; v < signal.rows; ++v) {
      const float* px = signal.ptr<float>(v);
      std::uint8_t* m = mosaic.ptr<std::uint8_t>(v);
      for (int u = 0; u < signal.cols; ++u) m[u] = sense(px[3 * u + BayerChannel(u, v)]);
    }
    cv::Mat out;
    cv::cvtColor(mosaic, out, cv::COLOR_BayerRGGB2RGB);  // OpenCV's bilinear demosaicing
    return out;
  }
  cv::Mat out(signal.size(), CV_8UC3);
  for (int v = 0; v < signal.rows; ++v) {
    const float* px = signal.ptr<float>(v);
    std::uint8_t* dst = out.ptr<std::uint8_t>(v);
    for (int k = 0; k < 3 * signal.cols; ++k) dst[k] = sense(px[k]);
  }
  return out;
}

}  // namespace reefmap
