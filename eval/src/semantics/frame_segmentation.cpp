#include "reefmap/eval/semantics/frame_segmentation.h"

#include "reefmap/core/status.h"

namespace reefmap {
namespace {

std::string SizeText(const cv::Mat& m) {
  return std::to_string(m.cols) + "x" + std::to_string(m.rows);
}

void CheckGroundTruth(const cv::Mat& gt_labels, const cv::Size& size,
                      const std::string& frame_name) {
  if (gt_labels.empty()) throw InputError(frame_name + ": no ground-truth labels to evaluate against");
  if (gt_labels.type() != CV_16UC1) {
    throw InputError(frame_name + ": ground-truth labels must be CV_16UC1");
  }
  if (gt_labels.size() != size) {
    throw InputError(frame_name + ": ground-truth labels are " + SizeText(gt_labels) +
                     " but the prediction is " + std::to_string(size.width) + "x" +
                     std::to_string(size.height));
  }
}

}  // namespace

std::string FrameDescription(const Frame& frame) {
  return "frame " + std::to_string(frame.index) +
         (frame.rgb_path.empty() ? "" : " (" + frame.rgb_path + ")");
}

cv::Mat FrameInputLabels(const Frame& frame, const ClassList& classes) {
  if (!frame.labels.empty()) return frame.labels;
  const std::string name = FrameDescription(frame);
  if (frame.probabilities.empty()) {
    throw InputError(name + ": neither labels nor probabilities to evaluate");
  }
  const cv::Mat& prob = frame.probabilities;
  if (prob.depth() != CV_32F || static_cast<std::size_t>(prob.channels()) != classes.size()) {
    throw InputError(name + ": probabilities must be CV_32F with one channel per class (" +
                     std::to_string(classes.size()) + ")");
  }
  const int k = prob.channels();
  cv::Mat labels(prob.size(), CV_16UC1);
  for (int v = 0; v < prob.rows; ++v) {
    const float* in = prob.ptr<float>(v);
    auto* out = labels.ptr<std::uint16_t>(v);
    for (int u = 0; u < prob.cols; ++u) {
      const float* p = in + static_cast<std::ptrdiff_t>(u) * k;
      int best = 0;
      for (int c = 1; c < k; ++c) best = p[c] > p[best] ? c : best;  // ties → lowest index
      out[u] = classes[static_cast<std::size_t>(best)].id;
    }
  }
  return labels;
}

FrameSegmentationEvaluator::FrameSegmentationEvaluator(const ClassList& classes) : classes_(classes) {
  classes.Validate().WithContext("frame segmentation: class list: ").ThrowIfError();
  index_of_ = ClassIndexTable(classes);
  confusion_ = ConfusionMatrix(classes.size());
}

void FrameSegmentationEvaluator::Add(const cv::Mat& labels, const cv::Mat& gt_labels,
                                     const std::string& frame_name) {
  if (labels.empty() || labels.type() != CV_16UC1) {
    throw InputError(frame_name + ": predicted labels must be a non-empty CV_16UC1 image");
  }
  CheckGroundTruth(gt_labels, labels.size(), frame_name);
  const int none = static_cast<int>(confusion_.no_prediction());
  cv::Mat predicted(labels.size(), CV_32SC1);
  for (int v = 0; v < labels.rows; ++v) {
    const auto* in = labels.ptr<std::uint16_t>(v);
    auto* out = predicted.ptr<int>(v);
    for (int u = 0; u < labels.cols; ++u) {
      const int index = LookupClassIndex(index_of_, in[u]);
      out[u] = index < 0 ? none : index;
    }
  }
  AddIndices(predicted, gt_labels);
}

void FrameSegmentationEvaluator::Add(const Frame& frame) {
  Add(FrameInputLabels(frame, classes_), frame.gt_labels, FrameDescription(frame));
}

void FrameSegmentationEvaluator::AddIndices(const cv::Mat& predicted_index,
                                            const cv::Mat& gt_labels) {
  for (int v = 0; v < gt_labels.rows; ++v) {
    const auto* gt = gt_labels.ptr<std::uint16_t>(v);
    const auto* pred = predicted_index.ptr<int>(v);
    for (int u = 0; u < gt_labels.cols; ++u) {
      const int truth = LookupClassIndex(index_of_, gt[u]);
      if (truth < 0) {
        ++num_ignored_;
        continue;
      }
      confusion_.Add(truth, pred[u]);
      ++num_pixels_;
    }
  }
  ++num_frames_;
}

FrameSegmentationResult FrameSegmentationEvaluator::Result() const {
  FrameSegmentationResult result;
  result.num_frames = num_frames_;
  result.num_pixels = num_pixels_;
  result.num_ignored_pixels = num_ignored_;
  result.scores = ScoreConfusion(confusion_);
  return result;
}

}  // namespace reefmap
