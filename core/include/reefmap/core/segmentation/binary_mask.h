#pragma once
// Binary semantic masks in the thesis' convention (§4.4, Fig. 4.2): pixels of the class of
// interest are black, all others white.

#include <cstdint>

#include <opencv2/core.hpp>

#include "reefmap/core/status.h"

namespace reefmap {

struct BinaryMaskOptions {
  // A pixel is "black" (class of interest) when its brightest channel is at most this value;
  // mid-grey splits masks that were resampled or saved lossily.
  int black_max_value = 127;
  std::uint16_t object_class_id = 1;      // label id of black pixels
  std::uint16_t background_class_id = 0;  // label id of all other pixels

  Status Validate() const;
};

// mask: CV_8UC1 or CV_8UC3. Writes a CV_16UC1 label image of the same size. Errors name the
// frame: empty mask, wrong type, invalid options.
Status LabelsFromBinaryMask(const cv::Mat& mask, const BinaryMaskOptions& options,
                            std::size_t frame_index, cv::Mat* labels);

}  // namespace reefmap
