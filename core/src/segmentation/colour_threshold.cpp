#include "reefmap/core/segmentation/colour_threshold.h"
#include "segmentation/class_id_pair.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "reefmap/core/class_list.h"

namespace reefmap {
namespace {

bool InUnitRange(float x) { return x >= 0.0f && x <= 1.0f; }

}  // namespace

Status ColourThresholdOptions::Validate() const {
  if (!(hue_min_deg >= 0.0f && hue_min_deg <= 360.0f)) {
    return Status::Error("hue_min_deg: " + std::to_string(hue_min_deg) + " is outside [0, 360]");
  }
  if (!(hue_max_deg >= 0.0f && hue_max_deg <= 360.0f)) {
    return Status::Error("hue_max_deg: " + std::to_string(hue_max_deg) + " is outside [0, 360]");
  }
  if (!InUnitRange(saturation_min) || !InUnitRange(saturation_max) ||
      saturation_min > saturation_max) {
    return Status::Error("saturation_min/saturation_max: " + std::to_string(saturation_min) +
                         ".." + std::to_string(saturation_max) + " is not a range within [0, 1]");
  }
  if (!InUnitRange(value_min) || !InUnitRange(value_max) || value_min > value_max) {
    return Status::Error("value_min/value_max: " + std::to_string(value_min) + ".." +
                         std::to_string(value_max) + " is not a range within [0, 1]");
  }
  return ValidateClassIdPair(object_class_id, background_class_id);
}

Status SegmentByColourThreshold(const cv::Mat& rgb, const ColourThresholdOptions& options,
                                std::size_t frame_index, cv::Mat* labels) {
  REEFMAP_RETURN_IF_ERROR(options.Validate().WithContext("colour_threshold."));
  if (rgb.empty() || rgb.type() != CV_8UC3) {
    return Status::Error("frame " + std::to_string(frame_index) +
                         ": colour threshold needs a non-empty CV_8UC3 RGB image (has OpenCV " +
                         "type " + std::to_string(rgb.type()) + ")");
  }
  const bool wraps = options.hue_min_deg > options.hue_max_deg;
  cv::Mat out(rgb.size(), CV_16UC1);
  for (int v = 0; v < rgb.rows; ++v) {
    const std::uint8_t* px = rgb.ptr<std::uint8_t>(v);
    std::uint16_t* dst = out.ptr<std::uint16_t>(v);
    for (int u = 0; u < rgb.cols; ++u, px += 3) {
      const float r = px[0], g = px[1], b = px[2];
      const float max = std::max({r, g, b});
      const float chroma = max - std::min({r, g, b});
      const float value = max / 255.0f;
      const float saturation = max > 0.0f ? chroma / max : 0.0f;
      // Hexcone hue in degrees; greys (chroma 0) get hue 0 and fail the saturation test.
      float hue = 0.0f;
      if (chroma > 0.0f) {
        if (max == r) {
          hue = 60.0f * (g - b) / chroma;
        } else if (max == g) {
          hue = 60.0f * ((b - r) / chroma + 2.0f);
        } else {
          hue = 60.0f * ((r - g) / chroma + 4.0f);
        }
        if (hue < 0.0f) hue += 360.0f;
      }
      const bool hue_ok = wraps ? (hue >= options.hue_min_deg || hue <= options.hue_max_deg)
                                : (hue >= options.hue_min_deg && hue <= options.hue_max_deg);
      const bool inside = hue_ok && saturation >= options.saturation_min &&
                          saturation <= options.saturation_max && value >= options.value_min &&
                          value <= options.value_max;
      dst[u] = inside ? options.object_class_id : options.background_class_id;
    }
  }
  *labels = out;
  return Status::Ok();
}

}  // namespace reefmap
