#pragma once
// Colour-threshold segmentation of the thesis' experiment (§4.5): pixels whose HSV colour falls
// in a hue band with enough saturation and brightness ("blue objects") become one class, all
// other pixels another.

#include <cstdint>

#include <opencv2/core.hpp>

#include "reefmap/core/status.h"

namespace reefmap {

struct ColourThresholdOptions {
  // Hue band in degrees on [0, 360). Blue sits around 240°; 200–260° takes sky-blue to pure blue
  // and leaves cyan (180°) and violet (270°+) out. hue_min_deg > hue_max_deg wraps through 0°
  // (e.g. 340..20 for red).
  float hue_min_deg = 200.0f;
  float hue_max_deg = 260.0f;
  // Saturation (chroma / value) in [0, 1]: greys and whites have none, so their hue is noise.
  float saturation_min = 0.4f;
  float saturation_max = 1.0f;
  // Value (largest RGB channel / 255) in [0, 1]: very dark pixels have an unreliable hue.
  float value_min = 0.15f;
  float value_max = 1.0f;
  std::uint16_t object_class_id = 1;      // label id written for pixels inside the thresholds
  std::uint16_t background_class_id = 0;  // label id written for all other pixels

  Status Validate() const;
};

// rgb: CV_8UC3 in RGB order. Writes a CV_16UC1 label image of the same size. Errors name the
// frame: empty image or wrong type, invalid options.
Status SegmentByColourThreshold(const cv::Mat& rgb, const ColourThresholdOptions& options,
                                std::size_t frame_index, cv::Mat* labels);

}  // namespace reefmap
