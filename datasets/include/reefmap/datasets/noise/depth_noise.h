#pragma once
// Depth sensor noise applied to a rendered z-depth image.
//
// kKinect: Nguyen, Izadi & Lovell (3DIMPVT 2012), with θ the angle between the surface normal
//   and the viewing ray: axial σz(z, θ) = 0.0012 + 0.0019·(z − 0.4)² + 0.0001/√z · θ²/(π/2 − θ)²
//   metres, lateral σL(θ) = 0.8 + 0.035·θ/(π/2 − θ) pixels (each pixel reads the depth of a
//   neighbour displaced by N(0, σL²) per axis).
// kStereo: disparity d = f·b/z plus N(0, σd²) pixels, quantised to 1/subpixel_levels px, then
//   z = f·b/d.
// kIclNuim: the ICL-NUIM pipeline (Handa et al., ICRA 2014): bilinear resampling at Gaussian
//   pixel offsets (σ = jitter_sigma_px), then the stereo model with 1/8 px quantisation.
// Every model also drops pixels outside [min_depth_m, max_depth_m] and at grazing incidence.

#include <cstdint>
#include <optional>
#include <random>
#include <string>

#include <opencv2/core.hpp>

#include "reefmap/core/geometry/pinhole_camera.h"
#include "reefmap/core/status.h"
#include "reefmap/core/enum_names.h"

namespace reefmap {

enum class DepthNoiseModel { kNone, kKinect, kStereo, kIclNuim };
template <>
struct EnumNames<DepthNoiseModel> {
  static constexpr const char* kWhat = "depth noise model";
  static constexpr EnumNameEntry<DepthNoiseModel> kTable[] = {
      {DepthNoiseModel::kNone, "none"},
      {DepthNoiseModel::kKinect, "kinect"},
      {DepthNoiseModel::kStereo, "stereo"},
      {DepthNoiseModel::kIclNuim, "icl_nuim"},
  };
};


struct DepthNoiseOptions {
  DepthNoiseModel model = DepthNoiseModel::kKinect;  // which model to apply
  double min_depth_m = 0.4;        // nearer surfaces read as missing
  double max_depth_m = 8.0;        // farther surfaces read as missing
  double max_incidence_deg = 75.0;  // surfaces seen at a larger angle from their normal read as missing

  // Kinect axial model σz = axial_base_m + axial_quadratic_m·(z − axial_offset_m)² + angle term.
  double axial_base_m = 0.0012;        // Nguyen 2012
  double axial_quadratic_m = 0.0019;   // Nguyen 2012, per m²
  double axial_offset_m = 0.4;         // Nguyen 2012
  double axial_angle_m = 0.0001;       // Nguyen 2012: coefficient of θ²/(π/2 − θ)² / √z
  double lateral_base_px = 0.8;        // Nguyen 2012: σL at normal incidence, pixels
  double lateral_angle_px = 0.035;     // Nguyen 2012: coefficient of θ/(π/2 − θ)

  // Stereo and ICL-NUIM disparity model.
  double baseline_m = 0.075;           // stereo baseline
  double focal_px = 0.0;               // focal length for disparity; 0 = the camera's |fx|
  double disparity_sigma_px = 1.0 / 6.0;  // Gaussian disparity noise
  int subpixel_levels = 8;             // disparity is quantised to 1/subpixel_levels px (0 = off)
  double jitter_sigma_px = 0.5;        // ICL-NUIM pixel offset σ (kIclNuim only)

  Status Validate() const;
};

struct DepthNoiseSummary {
  std::int64_t valid_in = 0;           // valid pixels in the clean image
  std::int64_t valid_out = 0;          // valid pixels after noise
  std::int64_t dropped_range = 0;      // outside [min_depth_m, max_depth_m]
  std::int64_t dropped_grazing = 0;    // beyond max_incidence_deg
};

// Returns the noisy CV_32FC1 depth (0 = missing). `normals_C` (CV_32FC3 camera-frame normals,
// e.g. RenderedFrame::normals_C) gives the incidence angle; pass an empty Mat to treat every
// surface as fronto-parallel. Pixels are processed in row-major order with `rng`, so the same
// seed gives the same image. Throws InputError for invalid options or mismatched images.
cv::Mat ApplyDepthNoise(const cv::Mat& depth_m, const cv::Mat& normals_C,
                        const PinholeCamera& camera, const DepthNoiseOptions& options,
                        std::mt19937_64& rng, DepthNoiseSummary* summary = nullptr);

}  // namespace reefmap
