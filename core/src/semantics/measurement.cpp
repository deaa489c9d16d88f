#include "reefmap/core/semantics/measurement.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>
#include <string>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace reefmap {
namespace {

Status CheckAssignment(const SuperpixelImage& superpixels, const cv::Mat& image,
                       const char* name, std::size_t frame_index) {
  std::ostringstream msg;
  msg << "frame " << frame_index << ": ";
  if (image.cols != superpixels.width || image.rows != superpixels.height) {
    msg << name << " image is " << image.cols << "x" << image.rows << ", superpixel image is "
        << superpixels.width << "x" << superpixels.height;
    return Status::Error(msg.str());
  }
  const std::size_t expected = std::size_t(superpixels.width) * std::size_t(superpixels.height);
  if (superpixels.assignment.size() != expected) {
    msg << "superpixel assignment has " << superpixels.assignment.size() << " entries, expected "
        << superpixels.width << "x" << superpixels.height << " = " << expected;
    return Status::Error(msg.str());
  }
  return Status::Ok();
}

Status BadAssignment(std::size_t frame_index, int u, int v, std::int32_t s, std::size_t count) {
  std::ostringstream msg;
  msg << "frame " << frame_index << ": superpixel assignment at pixel (u=" << u << ", v=" << v
      << ") is " << s << ", outside -1.." << std::int64_t(count) - 1;
  return Status::Error(msg.str());
}

void ResetMeasurements(MeasurementKind kind, std::size_t frame_index, int num_classes,
                       std::size_t num_elements, SemanticMeasurements* m) {
  m->kind = kind;
  m->frame_index = frame_index;
  m->num_classes = num_classes;
  m->values.assign(num_elements * std::size_t(num_classes), 0.0f);
  m->num_pixels.assign(num_elements, 0);
  m->num_unassigned_pixels = 0;
  m->num_unknown_pixels = 0;
}

// True when every entry of the row lies in −1..last. SSE2 has no 32-bit min/max, so when the
// indices fit in 16 bits the row is packed with signed saturation (anything beyond ±32767
// stays out of range) and checked with 16-bit min/max: half the instructions of two 32-bit
// compares per entry.
bool AssignmentRowInRange(const std::int32_t* row, int n, std::int32_t last) {
  int u = 0;
#if defined(__SSE2__)
  if (last < 32767) {
    __m128i lo = _mm_set1_epi16(-1), hi = _mm_set1_epi16(-1);
    for (; u + 8 <= n; u += 8) {
      const __m128i a = _mm_loadu_si128(reinterpret_cast<const __m128i*>(row + u));
      const __m128i b = _mm_loadu_si128(reinterpret_cast<const __m128i*>(row + u + 4));
      const __m128i packed = _mm_packs_epi32(a, b);
      lo = _mm_min_epi16(lo, packed);
      hi = _mm_max_epi16(hi, packed);
    }
    alignas(16) std::int16_t lo_lanes[8], hi_lanes[8];
    _mm_store_si128(reinterpret_cast<__m128i*>(lo_lanes), lo);
    _mm_store_si128(reinterpret_cast<__m128i*>(hi_lanes), hi);
    for (int i = 0; i < 8; ++i) {
      if (lo_lanes[i] < -1 || hi_lanes[i] > last) return false;
    }
  }
#endif
  int bad = 0;
  for (; u < n; ++u) bad |= (row[u] < -1) | (row[u] > last);
  return bad == 0;
}

}  // namespace

Status MeasurementOptions::Validate() const {
  if (!(probability_sum_tolerance >= 0.0f && probability_sum_tolerance < 1.0f)) {
    return Status::Error("probability_sum_tolerance: " +
                         std::to_string(probability_sum_tolerance) + " must lie in [0, 1)");
  }
  return Status::Ok();
}

Status LabelHistogramBuilder::Build(const SuperpixelImage& superpixels, const cv::Mat& labels,
                                    const ClassList& classes, std::size_t frame_index,
                                    SemanticMeasurements* measurements) {
  ResetMeasurements(MeasurementKind::kLabelHistogram, frame_index, 0, 0, measurements);
  const std::string frame = "frame " + std::to_string(frame_index) + ": ";
  if (labels.empty() || labels.type() != CV_16UC1) {
    return Status::Error(frame + "label image must be a non-empty CV_16UC1 image (has OpenCV " +
                         "type " + std::to_string(labels.type()) + ")");
  }
  if (classes.empty() || classes.size() > 255) {
    return Status::Error(frame + "class list has " + std::to_string(classes.size()) +
                         " classes, expected 1..255");
  }
  Status s = CheckAssignment(superpixels, labels, "label", frame_index);
  if (!s.ok()) return s;

  const int k = int(classes.size());
  const std::size_t num_sp = superpixels.superpixels.size();
  // Counts are class-major: plane p holds, at index 0, the pixels outside every superpixel
  // (assignment −1) and at 1 + s those of superpixel s. Planes 0..k−1 are the classes, plane k
  // the unknown id and plane k+1 the ids not in the class list. Every pixel is then a single
  // increment at plane_offset[id] + assignment + 1: no branch, no multiply by k (the per-pixel
  // multiply and the unknown/unassigned selects of a superpixel-major layout cost a third more).
  const std::size_t num_planes = std::size_t(k) + 2;
  constexpr std::size_t kMaxIndex = std::size_t(std::numeric_limits<std::int32_t>::max());
  if (num_planes * (num_sp + 1) > kMaxIndex) {
    return Status::Error(frame + std::to_string(num_sp) + " superpixels × " + std::to_string(k) +
                         " classes exceed the histogram index range");
  }
  // The stride keeps the largest value seen, so a superpixel count that changes from frame to
  // frame (pixel blocks without depth are dropped) keeps the id table valid.
  std::size_t stride = num_sp + 1;
  if (table_stride_ > stride && num_planes * table_stride_ <= kMaxIndex) stride = table_stride_;
  ResetMeasurements(MeasurementKind::kLabelHistogram, frame_index, k, num_sp, measurements);
  // Signed offsets: offset + assignment must stay signed for the assignment −1.
  const std::int32_t unknown_offset = std::int32_t(k * stride);
  const std::int32_t not_in_list_offset = std::int32_t((k + 1) * stride);
  // Plane offset of every possible id (256 KiB, only the listed ids' lines get hot), kept while
  // the class ids and the superpixel count stay the same.
  bool same_ids = table_ids_.size() == classes.size();
  for (std::size_t i = 0; same_ids && i < classes.size(); ++i) {
    same_ids = table_ids_[i] == classes[i].id;
  }
  if (!same_ids || stride != table_stride_) {
    table_ids_.resize(classes.size());
    offset_of_id_.assign(std::size_t(kUnknownClassId) + 1, not_in_list_offset);
    for (std::size_t i = 0; i < classes.size(); ++i) {
      table_ids_[i] = classes[i].id;
      offset_of_id_[classes[i].id] = std::int32_t(i * stride);
    }
    offset_of_id_[kUnknownClassId] = unknown_offset;
    table_stride_ = stride;
  }
  const std::size_t copy_size = num_planes * stride;
  counts_.assign(2 * copy_size, 0);

  // Locals only in the loops: stores through a member's pointer could alias the bounds and
  // would keep the compiler from vectorising the validation.
  std::uint32_t* const counts_after_unassigned = counts_.data() + 1;
  std::uint32_t* const second_copy = counts_after_unassigned + copy_size;
  const std::int32_t* const offset = offset_of_id_.data();
  const std::int32_t* const assignment_data = superpixels.assignment.data();
  const int cols = labels.cols, rows = labels.rows;
  const std::int32_t last_sp = std::int32_t(num_sp) - 1;
  for (int v = 0; v < rows; ++v) {
    const std::uint16_t* row_ids = labels.ptr<std::uint16_t>(v);
    const std::int32_t* assignment = assignment_data + std::size_t(v) * cols;
    // The row's assignment is validated (vectorised) before it indexes the counts.
    if (!AssignmentRowInRange(assignment, cols, last_sp)) {
      for (int u = 0; u < cols; ++u) {
        if (assignment[u] < -1 || assignment[u] > last_sp) {
          return BadAssignment(frame_index, u, v, assignment[u], num_sp);
        }
      }
    }
    // Even and odd pixels count into two copies: neighbours mostly share a bin, and one copy
    // would chain every increment on the previous one's store.
    int u = 0;
    for (; u + 1 < cols; u += 2) {
      ++counts_after_unassigned[assignment[u] + offset[row_ids[u]]];
      ++second_copy[assignment[u + 1] + offset[row_ids[u + 1]]];
    }
    if (u < cols) ++counts_after_unassigned[assignment[u] + offset[row_ids[u]]];
  }

  std::uint32_t* const counts = counts_.data();
  for (std::size_t i = 0; i < copy_size; ++i) counts[i] += counts[copy_size + i];
  const std::uint32_t* not_in_list = counts + not_in_list_offset;
  if (std::any_of(not_in_list, not_in_list + stride, [](std::uint32_t n) { return n > 0; })) {
    for (int v = 0; v < rows; ++v) {
      const std::uint16_t* row_ids = labels.ptr<std::uint16_t>(v);
      for (int u = 0; u < cols; ++u) {
        if (offset[row_ids[u]] != not_in_list_offset) continue;
        std::ostringstream msg;
        msg << frame << "label image pixel (u=" << u << ", v=" << v << ") has class id "
            << row_ids[u] << ", which is not in the class list";
        return Status::Error(msg.str());
      }
    }
  }
  for (std::size_t p = 0; p <= std::size_t(k); ++p) {
    measurements->num_unassigned_pixels += counts[p * stride];
  }
  measurements->num_unknown_pixels =
      std::accumulate(counts + unknown_offset + 1, counts + unknown_offset + stride, std::size_t(0));
  float* values = measurements->values.data();
  std::uint32_t* num_pixels = measurements->num_pixels.data();
  for (int c = 0; c < k; ++c) {
    const std::uint32_t* class_counts = counts + std::size_t(c) * stride + 1;
    for (std::size_t e = 0; e < num_sp; ++e) {
      values[e * k + c] = float(class_counts[e]);
      num_pixels[e] += class_counts[e];
    }
  }
  return Status::Ok();
}

Status BuildLabelHistograms(const SuperpixelImage& superpixels, const cv::Mat& labels,
                            const ClassList& classes, std::size_t frame_index,
                            SemanticMeasurements* measurements) {
  LabelHistogramBuilder builder;
  return builder.Build(superpixels, labels, classes, frame_index, measurements);
}

Status BuildProbabilityMeasurements(const SuperpixelImage& superpixels,
                                    const cv::Mat& probabilities, int num_classes,
                                    const MeasurementOptions& options, std::size_t frame_index,
                                    SemanticMeasurements* measurements) {
  ResetMeasurements(MeasurementKind::kProbabilities, frame_index, 0, 0, measurements);
  Status s = options.Validate();
  if (!s.ok()) return s.WithContext("measurement.");
  const std::string frame = "frame " + std::to_string(frame_index) + ": ";
  if (num_classes < 1 || num_classes > 255) {
    return Status::Error(frame + "num_classes " + std::to_string(num_classes) +
                         " is outside 1..255");
  }
  if (probabilities.empty() || probabilities.depth() != CV_32F) {
    return Status::Error(frame + "probability image must be a non-empty CV_32F image (has " +
                         "OpenCV type " + std::to_string(probabilities.type()) + ")");
  }
  if (probabilities.channels() != num_classes) {
    return Status::Error(frame + "probability image has " +
                         std::to_string(probabilities.channels()) + " channels, the class list " +
                         "has " + std::to_string(num_classes) + " classes");
  }
  s = CheckAssignment(superpixels, probabilities, "probability", frame_index);
  if (!s.ok()) return s;

  const int k = num_classes;
  const std::size_t num_sp = superpixels.superpixels.size();
  ResetMeasurements(MeasurementKind::kProbabilities, frame_index, k, num_sp, measurements);
  float* sums = measurements->values.data();
  std::uint32_t* num_pixels = measurements->num_pixels.data();
  const float tolerance = options.probability_sum_tolerance;
  // A bad pixel leaves every element unobserved rather than a partial mean.
  const auto fail = [&](Status error) {
    ResetMeasurements(MeasurementKind::kProbabilities, frame_index, k, num_sp, measurements);
    return error;
  };
  for (int v = 0; v < probabilities.rows; ++v) {
    const float* p = probabilities.ptr<float>(v);
    const std::int32_t* assignment =
        superpixels.assignment.data() + std::size_t(v) * probabilities.cols;
    for (int u = 0; u < probabilities.cols; ++u, p += k) {
      float total = 0.0f;
      for (int c = 0; c < k; ++c) {
        if (!(p[c] >= 0.0f && p[c] <= 1.0f)) {
          std::ostringstream msg;
          msg << frame << "probability image pixel (u=" << u << ", v=" << v << ") channel " << c
              << " is " << p[c] << ", outside [0, 1]";
          return fail(Status::Error(msg.str()));
        }
        total += p[c];
      }
      if (std::abs(total - 1.0f) > tolerance) {
        std::ostringstream msg;
        msg << frame << "probability image pixel (u=" << u << ", v=" << v << ") sums to " << total
            << ", expected 1 within " << tolerance;
        return fail(Status::Error(msg.str()));
      }
      const std::int32_t sp = assignment[u];
      if (sp < 0 || std::size_t(sp) >= num_sp) {
        if (sp != -1) return fail(BadAssignment(frame_index, u, v, sp, num_sp));
        ++measurements->num_unassigned_pixels;
        continue;
      }
      float* row = sums + std::size_t(sp) * k;
      for (int c = 0; c < k; ++c) row[c] += p[c];
      ++num_pixels[sp];
    }
  }
  for (std::size_t e = 0; e < num_sp; ++e) {
    if (num_pixels[e] == 0) continue;
    const float inv = 1.0f / float(num_pixels[e]);
    for (int c = 0; c < k; ++c) sums[e * k + c] *= inv;
  }
  return Status::Ok();
}

}  // namespace reefmap
