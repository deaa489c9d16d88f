#pragma once
// Fusion gain: how much better the map labels the views than the segmentation it was fused from.
//
// The map's own mIoU (map_semantics: map elements weighted by area) and the single-frame mIoU
// (frame_segmentation: pixels) do not measure the same thing: a surface seen in many frames, or
// close to the camera, fills more pixels than it has map area, and the two can hold different
// class sets. Their difference is not the gain of fusion. So both sides are scored here on the
// same pixels with the same weights, the way SemanticFusion (McCormac et al., ICRA 2017) scores
// its map against its CNN: on a subset of the input frames, each pixel with a depth measurement
// and a listed ground-truth class is back-projected (from the frame's ground-truth pose, the
// frame the map is scored in, else its input pose) to the surface point it sees, and the map's
// label for that point is the label of the nearest element disc within match_distance_m — the
// query the class-area coverage makes (class_area.h). On the pixels where the map has such an
// element, the map's label and the frame's input label are each scored against the ground
// truth, one pixel one unit of weight. Same pixels give the same support and hence the same
// class set (classes with support > 0). The gain is map mIoU − frame mIoU on those pixels;
// `coverage` (the share of the depth-measured ground-truth pixels the map labels) is reported
// beside it, because pixels the map misses count for neither side.
//
// A binary map (binary log-odds: a class of interest against the rest) can only say "interest"
// or "rest", so for it every label — ground truth, frame input and map — is folded onto the two
// classes {rest, interest} before scoring, and its mIoU is the mean of those two IoUs.

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "reefmap/core/class_list.h"
#include "reefmap/core/frame.h"
#include "reefmap/core/geometry/pinhole_camera.h"
#include "reefmap/core/geometry/se3.h"
#include "reefmap/core/mapping/mapper.h"
#include "reefmap/core/status.h"
#include "reefmap/eval/semantics/confusion_matrix.h"

namespace reefmap {

struct FusionGainOptions {
  // Frames the map is rendered into, spread evenly over the sequence (every ⌈n / max_frames⌉-th
  // frame from the first), ≥ 1.
  std::size_t max_frames = 20;
  // A pixel's surface point takes the label of the nearest element disc at most this far away
  // (as ClassAreaOptions::coverage_threshold_m); radii are clipped to max_disc_radius_m.
  double match_distance_m = 0.05;
  double max_disc_radius_m = 0.25;

  Status Validate() const;
};

struct FusionGainResult {
  std::size_t num_frames = 0;         // frames scored
  std::size_t num_pixels = 0;         // pixels scored (the map labels their surface point)
  std::size_t num_truth_pixels = 0;   // pixels with depth and a listed ground-truth class
  double coverage = 0.0;              // num_pixels / num_truth_pixels (NaN when 0)
  std::vector<std::string> class_names;  // the scored classes (folded for a binary map)
  ClassificationScores frame;         // the input labels on the scored pixels
  ClassificationScores map;           // the map's rendered labels on the same pixels
  double gain = 0.0;                  // map.mean_iou − frame.mean_iou (NaN when either is)
};

class FusionGainEvaluator {
 public:
  // `num_frames`: how many frames Add will see (decides which are kept). `binary_class`: the
  // class of interest of a binary map (folds every label onto {rest, interest}); nullopt scores
  // the classes as they are. Throws InputError for invalid options, an invalid class list or a
  // binary class id that is not in it.
  FusionGainEvaluator(const ClassList& classes, const PinholeCamera& camera, std::size_t num_frames,
                      std::optional<std::uint16_t> binary_class, const FusionGainOptions& options);

  // Offered every input frame in order; keeps the input labels, ground truth, depth and pose of
  // the chosen ones. Throws InputError naming the frame when a kept frame lacks ground truth,
  // input labels (or probabilities), depth or a pose, or its images have the wrong size.
  void Add(const Frame& frame);

  std::size_t num_kept() const { return kept_.size(); }

  // Labels the kept frames' surface points from `map` and scores both sides (see the header
  // comment).
  FusionGainResult Evaluate(const MapCloud& map) const;

 private:
  struct Kept {
    cv::Mat input_labels;  // CV_16UC1 class ids
    cv::Mat gt_labels;     // CV_16UC1 class ids
    cv::Mat depth_m;       // CV_32FC1
    SE3d T_W_C;
  };
  // Scored class index of a label id, −1 when the id is unknown or not listed.
  int Scored(std::uint16_t id) const;

  ClassList classes_;
  PinholeCamera camera_;
  FusionGainOptions options_;
  std::vector<int> index_of_;      // class id → ClassList index
  std::vector<int> scored_of_;     // ClassList index → scored class index
  std::vector<std::string> scored_names_;
  std::size_t stride_ = 1;
  std::size_t offered_ = 0;
  std::vector<Kept> kept_;
};

}  // namespace reefmap
