#include "reefmap/core/segmentation/binary_mask.h"
#include "segmentation/class_id_pair.h"

#include <algorithm>
#include <string>

#include "reefmap/core/class_list.h"

namespace reefmap {

Status BinaryMaskOptions::Validate() const {
  if (black_max_value < 0 || black_max_value > 254) {
    return Status::Error("black_max_value: " + std::to_string(black_max_value) +
                         " is outside 0..254");
  }
  return ValidateClassIdPair(object_class_id, background_class_id);
}

Status LabelsFromBinaryMask(const cv::Mat& mask, const BinaryMaskOptions& options,
                            std::size_t frame_index, cv::Mat* labels) {
  REEFMAP_RETURN_IF_ERROR(options.Validate().WithContext("binary_mask."));
  if (mask.empty() || (mask.type() != CV_8UC1 && mask.type() != CV_8UC3)) {
    return Status::Error("frame " + std::to_string(frame_index) +
                         ": binary mask must be a non-empty CV_8UC1 or CV_8UC3 image (has " +
                         "OpenCV type " + std::to_string(mask.type()) + ")");
  }
  const int channels = mask.channels();
  cv::Mat out(mask.size(), CV_16UC1);
  for (int v = 0; v < mask.rows; ++v) {
    const std::uint8_t* px = mask.ptr<std::uint8_t>(v);
    std::uint16_t* dst = out.ptr<std::uint16_t>(v);
    for (int u = 0; u < mask.cols; ++u, px += channels) {
      const int brightest = channels == 1 ? px[0] : std::max({px[0], px[1], px[2]});
      dst[u] = brightest <= options.black_max_value ? options.object_class_id
                                                    : options.background_class_id;
    }
  }
  *labels = out;
  return Status::Ok();
}

}  // namespace reefmap
