#pragma once
// Single-frame segmentation quality (the mapper's input), accumulated over frames, so that the
// gain of fusing many views into the map shows against the same scores of the map.

#include <cstddef>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "reefmap/core/class_list.h"
#include "reefmap/core/frame.h"
#include "reefmap/eval/semantics/confusion_matrix.h"

namespace reefmap {

struct FrameSegmentationResult {
  std::size_t num_frames = 0;
  std::size_t num_pixels = 0;          // scored pixels
  // Pixels left out: ground truth kUnknownClassId (ray missed) or a class not in the list.
  std::size_t num_ignored_pixels = 0;
  ClassificationScores scores;         // per pixel; accuracy is the pixel accuracy
};

// "frame N (rgb path)", for messages.
std::string FrameDescription(const Frame& frame);

// The frame's segmentation input as CV_16UC1 class ids: frame.labels, or the per-pixel argmax of
// frame.probabilities (channels in `classes` order, ties → lowest index). Throws InputError
// naming the frame when it has neither, or probabilities of the wrong type or channel count.
cv::Mat FrameInputLabels(const Frame& frame, const ClassList& classes);

class FrameSegmentationEvaluator {
 public:
  // Throws InputError for an invalid class list.
  explicit FrameSegmentationEvaluator(const ClassList& classes);

  // Adds one frame's predicted labels (CV_16UC1) against its ground truth (CV_16UC1, same size).
  // Predictions that are unknown or not in the list count as "no prediction". Throws InputError
  // naming `frame_name` for a wrong type or size.
  void Add(const cv::Mat& labels, const cv::Mat& gt_labels, const std::string& frame_name);

  // Adds frame.labels, or the per-pixel argmax of frame.probabilities when there are no labels,
  // against frame.gt_labels. Throws InputError naming the frame if either is missing.
  void Add(const Frame& frame);

  FrameSegmentationResult Result() const;

 private:
  void AddIndices(const cv::Mat& predicted_index, const cv::Mat& gt_labels);

  ClassList classes_;
  std::vector<int> index_of_;
  ConfusionMatrix confusion_;
  std::size_t num_frames_ = 0;
  std::size_t num_pixels_ = 0;
  std::size_t num_ignored_ = 0;
};

}  // namespace reefmap
