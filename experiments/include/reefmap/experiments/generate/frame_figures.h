#pragma once
// Single-frame figures of the thesis' chapter 4, drawn from any sequence frame:
//   superpixels  Fig. 4.1 (and Fig. 4.4 bottom left): the rgb image with the boundaries of the
//                surfel mapper's SLIC superpixels drawn over it
//   mask         Fig. 4.2: the binary semantic mask of one class in the thesis' convention
//                (§4.4): pixels of the class black, all others white
//   segmented    Fig. 4.4 top right: the segmentation the mapper receives, in class colours
//   rgb          the frame's colour image (Fig. 4.4 top left)
// The labels of mask and segmented come from a segmentation source (segmentation_source.h):
// the thesis' colour threshold on the rgb image, the sequence's labels or the ground truth.

#include <string>

#include <opencv2/core.hpp>

#include "reefmap/core/class_list.h"
#include "reefmap/core/frame.h"
#include "reefmap/core/geometry/pinhole_camera.h"
#include "reefmap/core/superpixel/slic_options.h"
#include "reefmap/experiments/segmentation_source.h"

namespace reefmap {

enum class FramePanel { kRgb, kSuperpixels, kMask, kSegmented };
// "rgb" | "superpixels" | "mask" | "segmented"; throws InputError naming the choices otherwise.
FramePanel ParseFramePanel(const std::string& name);

struct FramePanelOptions {
  SlicOptions slic;              // superpixels: the surfel mapper's defaults unless changed
  SegmentationSourceOptions segmentation;  // mask, segmented: where the labels come from
  std::string mask_class;        // mask: the class drawn black
  int scale = 1;                 // output pixels per frame pixel (nearest neighbour), 1..8
  cv::Vec3b boundary_rgb{255, 255, 0};  // superpixels: boundary colour
};

// CV_8UC3 in RGB order, `scale` times the frame's size. Throws InputError naming the frame for
// a frame without rgb (or depth, for superpixels), a mask class that is not in `classes`, a
// segmentation that fails, or an invalid scale.
cv::Mat MakeFramePanel(const Frame& frame, const PinholeCamera& camera, const ClassList& classes,
                       FramePanel panel, const FramePanelOptions& options);

// The pixels whose right or lower neighbour belongs to another superpixel (CV_8UC1, 255 on a
// boundary) of a row-major assignment image, at `scale` output pixels per input pixel.
cv::Mat SuperpixelBoundaries(const std::vector<std::int32_t>& assignment, int width, int height,
                             int scale);

}  // namespace reefmap
