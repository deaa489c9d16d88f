#pragma once
// A contact sheet of one frame, so a user can look at a sequence:
//   rgb | depth colour map (turbo, with its range) | labels (class colours) | noisy labels
// where the third panel shows the ground-truth labels when the frame has them and the fourth the
// segmentation input with the pixels that differ from the ground truth in white. A legend of the
// classes runs along the bottom.

#include <opencv2/core.hpp>

#include "reefmap/core/class_list.h"
#include "reefmap/core/frame.h"
#include "reefmap/core/status.h"

namespace reefmap {

struct ContactSheetOptions {
  double min_depth_m = 0.0;  // depth mapped to the first colour; min = max = 0 → the frame's range
  double max_depth_m = 0.0;  // depth mapped to the last colour
  int caption_px = 18;       // height of the caption strip above each panel
  int legend_row_px = 18;    // height of one legend row under the panels
  Status Validate() const;
};

// CV_8UC3 in RGB order. Panels whose image the frame lacks are left out (rgb and depth are
// required). Throws InputError for invalid options or a frame without rgb or depth.
cv::Mat MakeContactSheet(const Frame& frame, const ClassList& classes,
                         const ContactSheetOptions& options = {});

// Class colours of a CV_16UC1 label image: unknown pixels black, ids outside `classes` grey.
cv::Mat ColourLabels(const cv::Mat& labels, const ClassList& classes);

}  // namespace reefmap
