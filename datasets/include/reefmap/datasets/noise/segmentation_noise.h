#pragma once
// Imperfect semantic segmentation made from ground-truth labels: class confusion, boundary
// errors, blob dropouts, and soft per-pixel class probabilities.
//
// Order of application: boundary shifts → boundary displacement → confusion matrix →
// similar-class confusion → blobs. Pixels labelled kUnknownClassId (nothing there) stay unknown
// except where a blob covers them with a class.
//
// A CNN's errors are not independent per pixel or per frame: it confuses similar classes over
// whole regions, misplaces boundaries by a few pixels, and hallucinates blobs that persist while
// the view changes slowly. The similar-class confusion and the boundary displacement are
// thresholds and offsets of smooth Gaussian random fields that evolve from frame to frame
// (AR(1), `temporal_correlation`), and blobs live for several frames and drift; a
// SegmentationNoiseModel carries that state through a sequence.

#include <cstdint>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "reefmap/core/class_list.h"
#include "reefmap/core/status.h"

namespace reefmap {

struct BoundaryShift {
  std::uint16_t class_id = 0;  // class whose region grows or shrinks
  int shift_px = 0;            // > 0 dilates the class over its neighbours, < 0 erodes it
};

struct SegmentationNoiseOptions {
  // confusion_matrix[i][j] = P(predicted class j | true class i), indices in ClassList order;
  // each row sums to 1. Empty = no confusion.
  std::vector<std::vector<double>> confusion_matrix;
  // Confusion is decided per square cell of this many pixels, so errors come in patches
  // (1 = independently per pixel).
  int confusion_cell_px = 1;
  std::vector<BoundaryShift> boundary_shifts;  // applied in order
  int blobs_per_frame = 0;         // discs dropped per frame
  double blob_min_radius_px = 5.0;  // blob radius is uniform in [min, max]
  double blob_max_radius_px = 20.0;
  bool blob_random_class = false;  // blobs take a random class instead of kUnknownClassId
  // Blobs persist: each survives into the next frame with probability 1 − 1/blob_lifetime_frames
  // (a geometric lifetime of that mean, ≥ 1; 1 = fresh blobs every frame) and moves
  // blob_speed_px per frame in its own random direction; dead blobs and blobs that left the
  // image are replaced, so blobs_per_frame are alive in every frame.
  double blob_lifetime_frames = 1.0;
  double blob_speed_px = 0.0;  // ≥ 0

  // Similar-class confusion (off while similar_confusion = 0). Each group of class names is a
  // set of classes confused with each other (a class in several groups is similar to all their
  // members); names that are not in the sequence's class list are skipped, so one list serves
  // rooms and reefs, but at least one group must hold two of the sequence's classes. Where a
  // smooth field (correlation length confusion_scale_px) exceeds its (1 − similar_confusion)
  // quantile, a pixel of a class with similar classes takes one of them, chosen by a second
  // field: contiguous patches cover about similar_confusion of each such class.
  std::vector<std::vector<std::string>> similar_classes;
  double similar_confusion = 0.0;    // in [0, 1)
  double confusion_scale_px = 16.0;  // > 0
  // Boundary displacement (off while boundary_error_px = 0): each pixel takes the label at its
  // position moved by a smooth random vector field of per-axis σ boundary_error_px and
  // correlation length boundary_scale_px, so class boundaries wander by a few pixels.
  double boundary_error_px = 0.0;  // ≥ 0
  double boundary_scale_px = 8.0;  // > 0
  // Frame-to-frame correlation ρ of the confusion and displacement fields, in [0, 1): the white
  // noise under each field is ρ · previous + √(1 − ρ²) · fresh, so a patch lasts about
  // 1 / (1 − ρ) frames while it changes shape. 0 = independent frames.
  double temporal_correlation = 0.0;
  Status Validate() const;
};

struct SegmentationNoiseSummary {
  std::int64_t pixels = 0;            // pixels in the image
  std::int64_t changed_boundary = 0;  // relabelled by boundary shifts
  std::int64_t changed_confusion = 0;  // relabelled by the confusion matrix
  std::int64_t changed_blobs = 0;      // relabelled by blobs
};

// The noise of a whole sequence: frames are passed in order and the random fields and blobs of
// one frame carry over to the next.
class SegmentationNoiseModel {
 public:
  // Throws InputError for invalid options, a confusion matrix whose size differs from
  // `classes`, a boundary-shift class not in `classes`, or similar_classes of which no group
  // names two of `classes`.
  SegmentationNoiseModel(const ClassList& classes, const SegmentationNoiseOptions& options);
  ~SegmentationNoiseModel();
  SegmentationNoiseModel(SegmentationNoiseModel&&) noexcept;

  // The next frame's noisy CV_16UC1 labels. Throws InputError for a label id not in `classes`.
  cv::Mat Apply(const cv::Mat& labels, std::mt19937_64& rng,
                SegmentationNoiseSummary* summary = nullptr);

  // Class indices (ClassList order) each class index is confused with by similar_classes.
  const std::vector<std::vector<int>>& similar_indices() const { return similar_; }

 private:
  struct State;
  ClassList classes_;
  SegmentationNoiseOptions options_;
  std::vector<int> index_;                // class id → index, −1 when not listed
  std::vector<std::vector<int>> similar_;  // per class index
  std::unique_ptr<State> state_;
};

// One frame without history (a fresh SegmentationNoiseModel). Returns noisy CV_16UC1 labels.
// Throws InputError for invalid options, a confusion matrix whose size differs from `classes`,
// or a label/class id not in `classes`.
cv::Mat ApplySegmentationNoise(const cv::Mat& labels, const ClassList& classes,
                               const SegmentationNoiseOptions& options, std::mt19937_64& rng,
                               SegmentationNoiseSummary* summary = nullptr);

// Soft segmentation: logits are confidence_logit for the pixel's label and 0 for the others,
// plus N(0, logit_sigma²) each; p = softmax(logits / temperature). Unknown pixels get the uniform
// distribution.
struct ClassProbabilityOptions {
  double confidence_logit = 3.0;  // logit margin of the labelled class
  double logit_sigma = 0.5;       // Gaussian noise on every logit
  double temperature = 1.0;       // softmax temperature (> 0); larger = flatter
  Status Validate() const;
};

// CV_32FC(n), n = classes.size() (at most CV_CN_MAX), channels in ClassList order.
cv::Mat MakeClassProbabilities(const cv::Mat& labels, const ClassList& classes,
                               const ClassProbabilityOptions& options, std::mt19937_64& rng);

}  // namespace reefmap
