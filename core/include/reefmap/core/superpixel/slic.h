#pragma once
// SLIC superpixels on intensity and inverse depth (thesis eq. 4.2 with the depth term of
// Wang et al. 2019), followed by a robust plane fit per superpixel.

#include <opencv2/core.hpp>

#include "reefmap/core/geometry/pinhole_camera.h"
#include "reefmap/core/status.h"
#include "reefmap/core/superpixel/superpixel.h"

namespace reefmap {

struct SlicOptions;  // defined in slic_options.h by the superpixel module

class SlicSuperpixels {
 public:
  explicit SlicSuperpixels(const SlicOptions& options);
  ~SlicSuperpixels();
  SlicSuperpixels(const SlicSuperpixels&) = delete;
  SlicSuperpixels& operator=(const SlicSuperpixels&) = delete;

  // rgb: CV_8UC3 (RGB order); depth_m: CV_32FC1 metres (≤0/NaN/inf = missing).
  // Both must match camera.width × camera.height, else InputError (and `result` is untouched).
  SuperpixelImage Compute(const cv::Mat& rgb, const cv::Mat& depth_m,
                          const PinholeCamera& camera) const;
  // The same into a caller-owned result whose buffers are reused: for a frame loop, keep one
  // SuperpixelImage and pass it every frame.
  void Compute(const cv::Mat& rgb, const cv::Mat& depth_m, const PinholeCamera& camera,
               SuperpixelImage* result) const;

 private:
  struct Impl;
  Impl* impl_;
};

}  // namespace reefmap
