#pragma once
// Per-superpixel semantic measurements of one frame: the histogram of a
// superpixel's pixel labels, or the mean of its pixels' class probabilities.

#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "reefmap/core/class_list.h"
#include "reefmap/core/status.h"
#include "reefmap/core/superpixel/superpixel.h"

namespace reefmap {

enum class MeasurementKind {
  kLabelHistogram,  // values are pixel counts per class index
  kProbabilities,   // values are the mean class probabilities of the pixels (sum to 1)
};

// One row of num_classes floats per element (superpixel), contiguous.
struct SemanticMeasurements {
  MeasurementKind kind = MeasurementKind::kLabelHistogram;
  std::size_t frame_index = 0;            // frame the measurements come from, for messages
  int num_classes = 0;
  std::vector<float> values;              // num_elements × num_classes, row-major; counts exact
                                          // below 2^24 pixels per superpixel
  std::vector<std::uint32_t> num_pixels;  // pixels that contributed per element; 0 = unobserved
  std::size_t num_unassigned_pixels = 0;  // pixels outside every superpixel (assignment −1)
  std::size_t num_unknown_pixels = 0;     // assigned pixels labelled kUnknownClassId

  std::size_t size() const { return num_pixels.size(); }
  const float* row(std::size_t element) const {
    return values.data() + element * std::size_t(num_classes);
  }
};

struct MeasurementOptions {
  // Largest |Σ_c p_c − 1| accepted for one pixel of a probability image.
  float probability_sum_tolerance = 0.01f;

  Status Validate() const;
};

// Both builders overwrite `*measurements`; after an error it holds no observation (every
// element has num_pixels 0), never a partial result.
//
// Label histograms: `labels` is CV_16UC1 class ids of `classes` (kUnknownClassId = ignored),
// the size of `superpixels`. Errors name `frame_index` and the offending pixel and value: wrong
// type or size, an id not in the class list, a class list outside 1..255 classes, an
// assignment of the wrong length or with an index outside the superpixel list. Of several
// faults the first reported is, in this order: type or size, an out-of-range assignment (the
// first in row-major order), an unlisted id (the first in row-major order).
Status BuildLabelHistograms(const SuperpixelImage& superpixels, const cv::Mat& labels,
                            const ClassList& classes, std::size_t frame_index,
                            SemanticMeasurements* measurements);

// The same, keeping its id lookup table and counters from frame to frame: a mapper calls it
// once per frame, and fresh buffers (page faults on a 256 KiB table) would cost a sixth of the
// histogram. One builder per thread.
class LabelHistogramBuilder {
 public:
  Status Build(const SuperpixelImage& superpixels, const cv::Mat& labels,
               const ClassList& classes, std::size_t frame_index,
               SemanticMeasurements* measurements);

 private:
  std::vector<std::uint16_t> table_ids_;    // class ids offset_of_id_ was built for
  std::size_t table_stride_ = 0;            // and the plane stride (≥ superpixels + 1)
  std::vector<std::int32_t> offset_of_id_;   // id → offset of its plane in counts_
  std::vector<std::uint32_t> counts_;        // (classes + 2) planes × stride
};

// Mean probabilities: `probabilities` is CV_32FC(num_classes) in class-list order. Every pixel
// must hold finite values in [0, 1] summing to 1 within the tolerance, including pixels outside
// every superpixel, so a broken image is reported rather than partly used.
Status BuildProbabilityMeasurements(const SuperpixelImage& superpixels,
                                    const cv::Mat& probabilities, int num_classes,
                                    const MeasurementOptions& options, std::size_t frame_index,
                                    SemanticMeasurements* measurements);

}  // namespace reefmap
