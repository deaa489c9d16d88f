#include "reefmap/core/semantics/measurement.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>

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

}  // namespace

Status MeasurementOptions::Validate() const {
  if (!(probability_sum_tolerance >= 0.0f && probability_sum_tolerance < 1.0f)) {
    return Status::Error("probability_sum_tolerance: " +
                         std::to_string(probability_sum_tolerance) + " must lie in [0, 1)");
  }
  return Status::Ok();
}

Status BuildLabelHistograms(const SuperpixelImage& superpixels, const cv::Mat& labels,
                            const ClassList& classes, std::size_t frame_index,
                            SemanticMeasurements* measurements) {
  ResetMeasurements(MeasurementKind::kLabelHistogram, frame_index, 0, 0, measurements);
  if (labels.empty() || labels.type() != CV_16UC1) {
    return Status::Error("frame " + std::to_string(frame_index) +
                         ": label image must be a non-empty CV_16UC1 image (has OpenCV type " +
                         std::to_string(labels.type()) + ")");
  }
  if (classes.empty() || classes.size() > 255) {
    return Status::Error("frame " + std::to_string(frame_index) + ": class list has " +
                         std::to_string(classes.size()) + " classes, expected 1..255");
  }
  Status s = CheckAssignment(superpixels, labels, "label", frame_index);
  if (!s.ok()) return s;

  // Class index of every possible id (128 KiB): a direct lookup keeps the per-pixel loop
  // free of range checks, which measured 2× faster than a table sized to the id span.
  constexpr std::int16_t kUnknown = -1;
  constexpr std::int16_t kNotInList = -2;
  std::vector<std::int16_t> lut(std::size_t(kUnknownClassId) + 1, kNotInList);
  for (std::size_t i = 0; i < classes.size(); ++i) lut[classes[i].id] = std::int16_t(i);
  lut[kUnknownClassId] = kUnknown;

  const int k = int(classes.size());
  const std::size_t num_sp = superpixels.superpixels.size();
  if (num_sp * std::size_t(k) + 2 > std::size_t(std::numeric_limits<std::int32_t>::max())) {
    return Status::Error("frame " + std::to_string(frame_index) + ": " +
                         std::to_string(num_sp) + " superpixels × " + std::to_string(k) +
                         " classes exceed the histogram index range");
  }
  ResetMeasurements(MeasurementKind::kLabelHistogram, frame_index, k, num_sp, measurements);
  // Two extra bins past the histograms count unassigned and unknown pixels, so every pixel is
  // one branch-free integer increment.
  const std::int32_t unassigned_bin = std::int32_t(num_sp) * k;
  const std::int32_t unknown_bin = unassigned_bin + 1;
  std::vector<std::uint32_t> counts(std::size_t(unknown_bin) + 1, 0);

  // Per row: first the bin of every pixel (flagging bad ids and assignments without
  // branching), then the increments. Mixed labels inside superpixels, e.g. from segmentation
  // noise, would make a branchy per-pixel loop mispredict constantly.
  std::vector<std::int32_t> bin_row(std::size_t(labels.cols));
  std::int32_t* bins = bin_row.data();
  std::uint32_t* bin_counts = counts.data();
  const std::int16_t* class_of_id = lut.data();
  const std::uint32_t num_sp_u32 = std::uint32_t(num_sp);
  for (int v = 0; v < labels.rows; ++v) {
    const std::uint16_t* ids = labels.ptr<std::uint16_t>(v);
    const std::int32_t* assignment = superpixels.assignment.data() + std::size_t(v) * labels.cols;
    int bad = 0;
    for (int u = 0; u < labels.cols; ++u) {
      const std::int32_t c = class_of_id[ids[u]];
      const std::int32_t sp = assignment[u];
      bad |= (c == kNotInList) | (std::uint32_t(sp + 1) > num_sp_u32);
      std::int32_t bin = sp * k + c;
      bin = c < 0 ? unknown_bin : bin;
      bins[u] = sp < 0 ? unassigned_bin : bin;
    }
    if (bad) {
      for (int u = 0; u < labels.cols; ++u) {
        const std::uint16_t id = ids[u];
        const std::int32_t sp = assignment[u];
        if (lut[id] == kNotInList) {
          std::ostringstream msg;
          msg << "frame " << frame_index << ": label image pixel (u=" << u << ", v=" << v
              << ") has class id " << id << ", which is not in the class list";
          return Status::Error(msg.str());
        }
        if (sp < -1 || (sp >= 0 && std::size_t(sp) >= num_sp)) {
          return BadAssignment(frame_index, u, v, sp, num_sp);
        }
      }
    }
    for (int u = 0; u < labels.cols; ++u) ++bin_counts[bins[u]];
  }
  measurements->num_unassigned_pixels = counts[unassigned_bin];
  measurements->num_unknown_pixels = counts[unknown_bin];
  float* values = measurements->values.data();
  for (std::size_t e = 0; e < num_sp; ++e) {
    std::uint32_t total = 0;
    for (int c = 0; c < k; ++c) {
      const std::uint32_t n = counts[e * k + c];
      values[e * k + c] = float(n);
      total += n;
    }
    measurements->num_pixels[e] = total;
  }
  return Status::Ok();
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
