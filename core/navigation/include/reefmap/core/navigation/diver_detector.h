#pragma once
// Diver detection from the forward camera (thesis §3.5.1–3.5.2, eq. 3.1).
//
// Stands in for the thesis' YOLO v3 detector: the bounding box of the pixels labelled with the
// diver class in a (rendered) label image, with configurable box noise, misses and false
// positives. The position measurement is eq. 3.1: the mean of the 3-D points of all valid depth
// pixels on the box's two centre lines (u = (x_min + x_max)/2 or v = (y_min + y_max)/2, inside
// the box), transformed to the world frame. As published (centre_line_pixels = kAll), the centre
// lines also hit the background behind the diver and those points are averaged in: harmless in
// open water (no return), but with a rendered seabed behind the diver the mean is pulled metres
// towards the terrain. The default kDiverMask keeps only pixels labelled as diver, as a detector
// with an instance mask (e.g. Mask R-CNN) would; with open water behind the diver both agree.
// A simulated false positive has no diver pixels, so its whole box serves as its mask.
//
// Eq. 3.1 measures the diver's visible surface, not its centre: seen from behind, a diver
// ~1.8 m long (fins included) is measured ~0.7 m short of its centre. surface_to_centre_m
// (default 0: eq. 3.1 as published) moves the mean that far along the viewing ray through it.

#include <Eigen/Core>
#include <cstdint>
#include <opencv2/core.hpp>
#include <random>
#include <string>

#include "reefmap/core/geometry/pinhole_camera.h"
#include "reefmap/core/geometry/se3.h"
#include "reefmap/core/status.h"
#include "reefmap/core/enum_names.h"

namespace reefmap {

// Which centre-line pixels eq. 3.1 averages.
enum class CentreLinePixels {
  kAll,        // every valid depth pixel on the centre lines (thesis)
  kDiverMask,  // only those labelled diver_class_id (default)
};
template <>
struct EnumNames<CentreLinePixels> {
  static constexpr const char* kWhat = "centre_line_pixels";
  static constexpr EnumNameEntry<CentreLinePixels> kTable[] = {
      {CentreLinePixels::kAll, "all"},
      {CentreLinePixels::kDiverMask, "diver_mask"},
  };
};

struct DiverDetectorOptions {
  std::uint16_t diver_class_id = 1;         // label id of diver pixels in the label image
  int min_pixels = 30;                      // fewer visible diver pixels than this: no detection
  double box_noise_sigma_px = 0.0;          // Gaussian noise added to each box edge, pixels
  double miss_probability = 0.0;            // probability of dropping a true detection per frame
  double false_positive_probability = 0.0;  // probability per frame of a box without a diver
                                            // (only when the diver is not detected)
  int false_positive_min_size_px = 10;      // false-positive box edge length range, pixels
  int false_positive_max_size_px = 60;
  double max_depth_m = 20.0;         // depth beyond this is treated as missing, metres
  double surface_to_centre_m = 0.0;  // shift of X̄ along the viewing ray, metres (0: eq. 3.1)
  CentreLinePixels centre_line_pixels = CentreLinePixels::kDiverMask;  // kAll: eq. 3.1 as published

  Status Validate() const;
};

struct BoundingBox {
  int x_min = 0, y_min = 0, x_max = -1, y_max = -1;  // inclusive pixel bounds
  bool empty() const { return x_max < x_min || y_max < y_min; }
};

struct DiverDetection {
  bool detected = false;         // a box was reported (true or false positive)
  bool false_positive = false;   // the box is a simulated false positive
  bool has_measurement = false;  // at least one valid depth point on the centre lines
  int diver_pixels = 0;          // visible diver pixels in the label image (ground truth)
  BoundingBox box;               // reported box (after noise)
  int num_points = 0;            // N of eq. 3.1
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();  // X̄ of eq. 3.1, world frame
};

// labels: CV_16UC1, depth_m: CV_32FC1 (z-depth, ≤0/NaN = missing), both camera.width ×
// camera.height. Throws InputError naming the image when types or sizes do not match.
DiverDetection DetectDiver(const cv::Mat& labels, const cv::Mat& depth_m,
                           const PinholeCamera& camera, const SE3d& T_W_C,
                           const DiverDetectorOptions& options, std::mt19937_64* rng);

// Eq. 3.1 alone: mean world point of the valid depth pixels on the box's two centre lines.
// The mean is then moved surface_to_centre_m further along the ray from the camera through it.
// With `mask_labels` (CV_16UC1, or null for every pixel) only pixels labelled `mask_class_id`
// count. Returns the number of points N (0: no measurement, *mean_W untouched).
int CentreLineMean(const cv::Mat& depth_m, const PinholeCamera& camera, const SE3d& T_W_C,
                   const BoundingBox& box, double max_depth_m, double surface_to_centre_m,
                   Eigen::Vector3d* mean_W, const cv::Mat* mask_labels = nullptr,
                   std::uint16_t mask_class_id = 0);

}  // namespace reefmap
