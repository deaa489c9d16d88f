#pragma once
// Imperfect semantic segmentation made from ground-truth labels: class confusion, boundary
// errors, blob dropouts, and soft per-pixel class probabilities.
//
// Order of application: boundary shifts → confusion → blobs. Pixels labelled kUnknownClassId
// (nothing there) stay unknown except where a blob covers them with a class.

#include <cstdint>
#include <random>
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
  Status Validate() const;
};

struct SegmentationNoiseSummary {
  std::int64_t pixels = 0;            // pixels in the image
  std::int64_t changed_boundary = 0;  // relabelled by boundary shifts
  std::int64_t changed_confusion = 0;  // relabelled by the confusion matrix
  std::int64_t changed_blobs = 0;      // relabelled by blobs
};

// Returns noisy CV_16UC1 labels. Throws InputError for invalid options, a confusion matrix whose
// size differs from `classes`, or a label/class id not in `classes`.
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
