#include "reefmap/datasets/noise/segmentation_noise.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <opencv2/imgproc.hpp>

namespace reefmap {
namespace {

// Dense index of each class id (−1 for ids not in the list), sized for every 16-bit id.
std::vector<int> IndexTable(const ClassList& classes) {
  std::vector<int> table(65536, -1);
  for (std::size_t i = 0; i < classes.size(); ++i) table[classes[i].id] = static_cast<int>(i);
  return table;
}

void CheckLabels(const cv::Mat& labels, const std::vector<int>& index, const char* what) {
  if (labels.type() != CV_16UC1) throw InputError(std::string(what) + ": labels must be CV_16UC1");
  for (int v = 0; v < labels.rows; ++v) {
    const std::uint16_t* row = labels.ptr<std::uint16_t>(v);
    for (int u = 0; u < labels.cols; ++u) {
      if (row[u] != kUnknownClassId && index[row[u]] < 0) {
        throw InputError(std::string(what) + ": label " + std::to_string(row[u]) + " at (" +
                         std::to_string(u) + ", " + std::to_string(v) + ") is not in the class list");
      }
    }
  }
}

cv::Mat Disc(int radius) {
  return cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * radius + 1, 2 * radius + 1));
}

std::int64_t ShiftBoundary(cv::Mat* labels, const BoundaryShift& shift) {
  const int k = std::abs(shift.shift_px);
  if (k == 0) return 0;
  cv::Mat out = labels->clone();
  std::int64_t changed = 0;
  if (shift.shift_px > 0) {
    const cv::Mat mask = *labels == shift.class_id;
    cv::Mat grown;
    cv::dilate(mask, grown, Disc(k));
    for (int v = 0; v < labels->rows; ++v) {
      std::uint16_t* row = out.ptr<std::uint16_t>(v);
      const std::uint8_t* g = grown.ptr<std::uint8_t>(v);
      for (int u = 0; u < labels->cols; ++u) {
        if (g[u] && row[u] != shift.class_id && row[u] != kUnknownClassId) {
          row[u] = shift.class_id;
          ++changed;
        }
      }
    }
  } else {
    // Neighbours grow into the class: a max filter over the other labels (shifted by one so 0
    // means "this class or unknown") gives each eroded pixel a neighbouring label.
    cv::Mat others(labels->size(), CV_32SC1);
    for (int v = 0; v < labels->rows; ++v) {
      const std::uint16_t* in = labels->ptr<std::uint16_t>(v);
      int* o = others.ptr<int>(v);
      for (int u = 0; u < labels->cols; ++u) {
        o[u] = (in[u] == shift.class_id || in[u] == kUnknownClassId) ? 0 : in[u] + 1;
      }
    }
    cv::Mat others_f, grown;
    others.convertTo(others_f, CV_32FC1);  // exact for ids < 2^24
    cv::dilate(others_f, grown, Disc(k));
    for (int v = 0; v < labels->rows; ++v) {
      std::uint16_t* row = out.ptr<std::uint16_t>(v);
      const float* g = grown.ptr<float>(v);
      for (int u = 0; u < labels->cols; ++u) {
        if (row[u] == shift.class_id && g[u] > 0.0f) {
          row[u] = static_cast<std::uint16_t>(g[u] - 1.0f);
          ++changed;
        }
      }
    }
  }
  *labels = out;
  return changed;
}

}  // namespace

Status SegmentationNoiseOptions::Validate() const {
  for (std::size_t i = 0; i < confusion_matrix.size(); ++i) {
    double sum = 0.0;
    for (double p : confusion_matrix[i]) {
      if (!(p >= 0.0 && p <= 1.0)) {
        return Status::Error("confusion_matrix row " + std::to_string(i) + " has an entry outside [0, 1]");
      }
      sum += p;
    }
    if (std::abs(sum - 1.0) > 1e-6) {
      return Status::Error("confusion_matrix row " + std::to_string(i) + " sums to " +
                           std::to_string(sum) + ", not 1");
    }
    if (confusion_matrix[i].size() != confusion_matrix.size()) {
      return Status::Error("confusion_matrix must be square");
    }
  }
  if (confusion_cell_px < 1) return Status::Error("confusion_cell_px must be >= 1");
  for (const BoundaryShift& b : boundary_shifts) {
    if (b.class_id == kUnknownClassId) {
      return Status::Error("boundary_shifts: class_id 65535 (unknown) cannot be shifted");
    }
  }
  if (blobs_per_frame < 0) return Status::Error("blobs_per_frame must be >= 0");
  if (!(blob_min_radius_px >= 0.0 && blob_max_radius_px >= blob_min_radius_px)) {
    return Status::Error("blob radii must satisfy 0 <= blob_min_radius_px <= blob_max_radius_px");
  }
  return Status::Ok();
}

Status ClassProbabilityOptions::Validate() const {
  if (!std::isfinite(confidence_logit)) return Status::Error("confidence_logit must be finite");
  if (!(logit_sigma >= 0.0) || !std::isfinite(logit_sigma)) {
    return Status::Error("logit_sigma must be finite and >= 0");
  }
  if (!(temperature > 0.0) || !std::isfinite(temperature)) {
    return Status::Error("temperature must be finite and > 0");
  }
  return Status::Ok();
}

cv::Mat ApplySegmentationNoise(const cv::Mat& labels, const ClassList& classes,
                               const SegmentationNoiseOptions& o, std::mt19937_64& rng,
                               SegmentationNoiseSummary* summary) {
  o.Validate().WithContext("segmentation_noise.").ThrowIfError();
  const std::vector<int> index = IndexTable(classes);
  CheckLabels(labels, index, "segmentation noise");
  if (!o.confusion_matrix.empty() && o.confusion_matrix.size() != classes.size()) {
    throw InputError("segmentation_noise.confusion_matrix has " +
                     std::to_string(o.confusion_matrix.size()) + " rows but the class list has " +
                     std::to_string(classes.size()) + " classes");
  }
  for (const BoundaryShift& b : o.boundary_shifts) {
    if (index[b.class_id] < 0) {
      throw InputError("segmentation_noise.boundary_shifts: class_id " + std::to_string(b.class_id) +
                       " is not in the class list");
    }
  }
  SegmentationNoiseSummary s;
  s.pixels = static_cast<std::int64_t>(labels.total());
  cv::Mat out = labels.clone();
  for (const BoundaryShift& b : o.boundary_shifts) s.changed_boundary += ShiftBoundary(&out, b);

  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  if (!o.confusion_matrix.empty()) {
    const int cell = o.confusion_cell_px;
    const int cells_x = (out.cols + cell - 1) / cell, cells_y = (out.rows + cell - 1) / cell;
    std::vector<double> draws(static_cast<std::size_t>(cells_x) * cells_y);
    for (double& d : draws) d = uniform(rng);
    for (int v = 0; v < out.rows; ++v) {
      std::uint16_t* row = out.ptr<std::uint16_t>(v);
      for (int u = 0; u < out.cols; ++u) {
        if (row[u] == kUnknownClassId) continue;
        const std::vector<double>& p = o.confusion_matrix[index[row[u]]];
        const double x = draws[static_cast<std::size_t>(v / cell) * cells_x + u / cell];
        double cumulative = 0.0;
        std::size_t j = 0;
        for (; j + 1 < p.size(); ++j) {
          cumulative += p[j];
          if (x < cumulative) break;
        }
        if (classes[j].id != row[u]) {
          row[u] = classes[j].id;
          ++s.changed_confusion;
        }
      }
    }
  }

  for (int b = 0; b < o.blobs_per_frame; ++b) {
    const double cx = uniform(rng) * out.cols, cy = uniform(rng) * out.rows;
    const double r = o.blob_min_radius_px + uniform(rng) * (o.blob_max_radius_px - o.blob_min_radius_px);
    std::uint16_t fill = kUnknownClassId;
    if (o.blob_random_class && !classes.empty()) {
      fill = classes[std::min(classes.size() - 1,
                              static_cast<std::size_t>(uniform(rng) * classes.size()))].id;
    }
    const int v0 = std::max(0, static_cast<int>(cy - r)), v1 = std::min(out.rows - 1, static_cast<int>(cy + r));
    const int u0 = std::max(0, static_cast<int>(cx - r)), u1 = std::min(out.cols - 1, static_cast<int>(cx + r));
    for (int v = v0; v <= v1; ++v) {
      std::uint16_t* row = out.ptr<std::uint16_t>(v);
      for (int u = u0; u <= u1; ++u) {
        if ((u - cx) * (u - cx) + (v - cy) * (v - cy) <= r * r && row[u] != fill) {
          row[u] = fill;
          ++s.changed_blobs;
        }
      }
    }
  }
  if (summary) *summary = s;
  return out;
}

cv::Mat MakeClassProbabilities(const cv::Mat& labels, const ClassList& classes,
                               const ClassProbabilityOptions& o, std::mt19937_64& rng) {
  o.Validate().WithContext("class_probabilities.").ThrowIfError();
  const int n = static_cast<int>(classes.size());
  if (n < 1 || n > CV_CN_MAX) {
    throw InputError("class probabilities need between 1 and " + std::to_string(CV_CN_MAX) +
                     " classes (got " + std::to_string(n) + ")");
  }
  const std::vector<int> index = IndexTable(classes);
  CheckLabels(labels, index, "class probabilities");
  std::normal_distribution<double> gauss(0.0, 1.0);
  cv::Mat out(labels.size(), CV_32FC(n));
  std::vector<double> logits(n);
  for (int v = 0; v < labels.rows; ++v) {
    const std::uint16_t* row = labels.ptr<std::uint16_t>(v);
    float* p = out.ptr<float>(v);
    for (int u = 0; u < labels.cols; ++u, p += n) {
      if (row[u] == kUnknownClassId) {
        std::fill(p, p + n, 1.0f / n);
        continue;
      }
      const int label = index[row[u]];
      double max_logit = -1e300;
      for (int k = 0; k < n; ++k) {
        logits[k] = ((k == label ? o.confidence_logit : 0.0) +
                     (o.logit_sigma > 0.0 ? o.logit_sigma * gauss(rng) : 0.0)) / o.temperature;
        max_logit = std::max(max_logit, logits[k]);
      }
      double sum = 0.0;
      for (int k = 0; k < n; ++k) sum += logits[k] = std::exp(logits[k] - max_logit);
      for (int k = 0; k < n; ++k) p[k] = static_cast<float>(logits[k] / sum);
    }
  }
  return out;
}

}  // namespace reefmap
