#pragma once
// Colour-camera image formation applied to a rendered 8-bit RGB image, so that pixel colours
// err as they do on a real camera: the renderer's values are the linear signal reaching the
// sensor (fraction of full scale, no tone curve), then, in the physical order,
//   lens:   natural vignetting, gain 1 − vignetting · (1 − cos⁴θ) at field angle θ
//           (cos θ = 1 / √(1 + x² + y²), x = (u − cx)/fx, y = (v − cy)/fy);
//           Gaussian optical blur (defocus) of blur_sigma_px;
//   sensor: an RGGB Bayer colour filter (one channel per pixel: R at even row and column, B at
//           odd row and column, G elsewhere) when `bayer`;
//           photon shot noise, Poisson in the e = signal · full_well_electrons photo-electrons
//           (drawn as N(e, e), exact in mean and variance), plus N(0, read_noise_electrons²);
//           8-bit quantisation (round, clip to [0, 255]);
//   ISP:    bilinear demosaicing of the mosaic (OpenCV's; colour fringes at edges) when `bayer`.
// Zero values switch a stage off; the defaults model a consumer RGB-D colour camera (Kinect-class
// 1/4" sensor indoors at moderate gain: about 2000 e⁻ at full scale, 5 e⁻ read noise, SNR ≈ 32
// at mid grey) and `CameraNoiseOptions::None()` reproduces the rendered image exactly.

#include <random>

#include <opencv2/core.hpp>

#include "reefmap/core/geometry/pinhole_camera.h"
#include "reefmap/core/status.h"

namespace reefmap {

struct CameraNoiseOptions {
  double vignetting = 0.5;              // in [0, 1]: share of the cos⁴ fall-off the lens shows
  double blur_sigma_px = 0.0;           // ≥ 0, Gaussian σ of the optical blur; 0 = sharp
  bool bayer = true;                    // RGGB mosaic + bilinear demosaicing
  double full_well_electrons = 2000.0;  // ≥ 0, photo-electrons at full scale; 0 = no shot or read noise
  double read_noise_electrons = 5.0;    // ≥ 0, σ of the read noise in electrons

  // Every stage off: the image passes through unchanged.
  static CameraNoiseOptions None();
  bool enabled() const;
  Status Validate() const;
};

// Returns the camera's CV_8UC3 RGB image of `rgb` (CV_8UC3 RGB, the camera's size). Throws
// InputError for invalid options, a wrong type or a size that differs from the camera's.
cv::Mat ApplyCameraNoise(const cv::Mat& rgb, const PinholeCamera& camera,
                         const CameraNoiseOptions& options, std::mt19937_64& rng);

}  // namespace reefmap
