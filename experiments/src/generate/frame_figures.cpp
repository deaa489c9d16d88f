#include "reefmap/experiments/generate/frame_figures.h"

#include <opencv2/imgproc.hpp>

#include "reefmap/core/status.h"
#include "reefmap/core/superpixel/slic.h"
#include "reefmap/experiments/generate/contact_sheet.h"

namespace reefmap {

FramePanel ParseFramePanel(const std::string& name) {
  if (name == "rgb") return FramePanel::kRgb;
  if (name == "superpixels") return FramePanel::kSuperpixels;
  if (name == "mask") return FramePanel::kMask;
  if (name == "segmented") return FramePanel::kSegmented;
  throw InputError("panel '" + name + "': expected rgb, superpixels, mask or segmented");
}

cv::Mat SuperpixelBoundaries(const std::vector<std::int32_t>& assignment, int width, int height,
                             int scale) {
  cv::Mat out(height * scale, width * scale, CV_8UC1, cv::Scalar(0));
  // An output pixel is on a boundary when the frame pixel under it differs from the frame pixel
  // under its right or lower output neighbour: one output pixel wide at any scale.
  const auto at = [&](int u, int v) { return assignment[static_cast<std::size_t>(v) * width + u]; };
  for (int y = 0; y < out.rows; ++y) {
    std::uint8_t* row = out.ptr<std::uint8_t>(y);
    const int v = y / scale, v_down = std::min(height - 1, (y + 1) / scale);
    for (int x = 0; x < out.cols; ++x) {
      const int u = x / scale, u_right = std::min(width - 1, (x + 1) / scale);
      const std::int32_t id = at(u, v);
      if (id != at(u_right, v) || id != at(u, v_down)) row[x] = 255;
    }
  }
  return out;
}

cv::Mat MakeFramePanel(const Frame& frame, const PinholeCamera& camera, const ClassList& classes,
                       FramePanel panel, const FramePanelOptions& options) {
  const std::string where = "frame " + std::to_string(frame.index);
  if (options.scale < 1 || options.scale > 8) {
    throw InputError("scale must be in [1, 8], got " + std::to_string(options.scale));
  }
  if (frame.rgb.empty()) throw InputError(where + " has no rgb image");
  cv::Mat rgb;
  cv::resize(frame.rgb, rgb, cv::Size(), options.scale, options.scale, cv::INTER_NEAREST);
  if (panel == FramePanel::kRgb) return rgb;

  if (panel == FramePanel::kSuperpixels) {
    if (frame.depth_m.empty()) throw InputError(where + " has no depth image (SLIC needs it)");
    options.slic.Validate().WithContext("superpixels: ").ThrowIfError();
    const SlicSuperpixels slic(options.slic);
    const SuperpixelImage sp = slic.Compute(frame.rgb, frame.depth_m, camera);
    const cv::Mat boundary = SuperpixelBoundaries(sp.assignment, sp.width, sp.height, options.scale);
    rgb.setTo(options.boundary_rgb, boundary);
    return rgb;
  }

  Frame segmented = frame;
  segmented.labels = frame.labels.clone();
  ApplySegmentationSource(options.segmentation, &segmented).WithContext(where + ": ").ThrowIfError();
  if (segmented.labels.empty()) {
    throw InputError(where + ": the segmentation source '" + ToString(options.segmentation.source) +
                     "' gives no labels");
  }
  cv::Mat labels;
  cv::resize(segmented.labels, labels, cv::Size(), options.scale, options.scale, cv::INTER_NEAREST);
  if (panel == FramePanel::kSegmented) return ColourLabels(labels, classes);

  const std::optional<std::size_t> index = classes.IndexOfName(options.mask_class);
  if (!index) {
    throw InputError("mask class '" + options.mask_class + "' is not a class of the sequence");
  }
  cv::Mat mask(labels.size(), CV_8UC3, cv::Scalar(255, 255, 255));
  mask.setTo(cv::Scalar(0, 0, 0), labels == classes[*index].id);
  return mask;
}

}  // namespace reefmap
