#include "reefmap/core/semantics/confusion_calibration.h"

#include <cmath>
#include <sstream>
#include <string>

namespace reefmap {
namespace {

constexpr std::int32_t kNotInList = -1;

// Dense id → class index table for ids below ClassList::IdSpan().
std::vector<std::int32_t> IdToIndex(const ClassList& classes) {
  std::vector<std::int32_t> lut(classes.IdSpan(), kNotInList);
  for (std::size_t i = 0; i < classes.size(); ++i) lut[classes[i].id] = std::int32_t(i);
  return lut;
}

Status CheckLabelImage(const cv::Mat& image, const char* name, std::size_t frame_index) {
  if (image.empty() || image.type() != CV_16UC1) {
    std::ostringstream msg;
    msg << "frame " << frame_index << ": " << name << " image must be a non-empty CV_16UC1 image"
        << " (has OpenCV type " << image.type() << ")";
    return Status::Error(msg.str());
  }
  return Status::Ok();
}

double Logit(double p) { return std::log(p / (1.0 - p)); }

}  // namespace

Status AccumulateConfusion(const cv::Mat& measured_labels, const cv::Mat& true_labels,
                           const ClassList& classes, std::size_t frame_index,
                           ConfusionCounts* confusion) {
  Status s = CheckLabelImage(measured_labels, "measured label", frame_index);
  if (s.ok()) s = CheckLabelImage(true_labels, "true label", frame_index);
  if (!s.ok()) return s;
  if (measured_labels.size() != true_labels.size()) {
    std::ostringstream msg;
    msg << "frame " << frame_index << ": measured label image is " << measured_labels.cols << "x"
        << measured_labels.rows << ", true label image is " << true_labels.cols << "x"
        << true_labels.rows;
    return Status::Error(msg.str());
  }
  if (confusion->num_classes != int(classes.size()) ||
      confusion->counts.size() != classes.size() * classes.size()) {
    return Status::Error("frame " + std::to_string(frame_index) + ": confusion matrix has " +
                         std::to_string(confusion->num_classes) + " classes, class list has " +
                         std::to_string(classes.size()));
  }
  const std::vector<std::int32_t> lut = IdToIndex(classes);
  const auto index_of = [&](std::uint16_t id) {
    return id < lut.size() ? lut[id] : kNotInList;
  };
  for (int v = 0; v < measured_labels.rows; ++v) {
    const auto* measured_row = measured_labels.ptr<std::uint16_t>(v);
    const auto* true_row = true_labels.ptr<std::uint16_t>(v);
    for (int u = 0; u < measured_labels.cols; ++u) {
      const std::uint16_t ids[2] = {true_row[u], measured_row[u]};
      if (ids[0] == kUnknownClassId || ids[1] == kUnknownClassId) continue;
      const std::int32_t t = index_of(ids[0]);
      const std::int32_t m = index_of(ids[1]);
      if (t == kNotInList || m == kNotInList) {
        std::ostringstream msg;
        msg << "frame " << frame_index << ": " << (t == kNotInList ? "true" : "measured")
            << " label image pixel (u=" << u << ", v=" << v << ") has class id "
            << (t == kNotInList ? ids[0] : ids[1]) << ", which is not in the class list";
        return Status::Error(msg.str());
      }
      confusion->Add(t, m);
    }
  }
  return Status::Ok();
}

Status CalibrationOptions::Validate() const {
  if (!(laplace_pseudo_count > 0.0) || !std::isfinite(laplace_pseudo_count)) {
    return Status::Error("laplace_pseudo_count: " + std::to_string(laplace_pseudo_count) +
                         " must be positive and finite");
  }
  return Status::Ok();
}

std::vector<double> MeasurementProbabilities(const ConfusionCounts& confusion,
                                             const CalibrationOptions& options) {
  const int k = confusion.num_classes;
  const double alpha = options.laplace_pseudo_count;
  std::vector<double> p(std::size_t(k) * k);
  for (int i = 0; i < k; ++i) {
    double row_total = 0.0;
    for (int j = 0; j < k; ++j) row_total += double(confusion.at(i, j));
    for (int j = 0; j < k; ++j) {
      p[std::size_t(i) * k + j] = (double(confusion.at(i, j)) + alpha) / (row_total + k * alpha);
    }
  }
  return p;
}

Status CalibrateSensorModel(const ConfusionCounts& confusion, const CalibrationOptions& options,
                            SensorModel* model) {
  Status s = options.Validate();
  if (!s.ok()) return s;
  const int k = confusion.num_classes;
  if (k < 2 || k > 255) {
    return Status::Error("confusion: " + std::to_string(k) + " classes, expected 2..255");
  }
  if (confusion.counts.size() != std::size_t(k) * k) {
    return Status::Error("confusion: " + std::to_string(confusion.counts.size()) +
                         " counts, expected num_classes² = " + std::to_string(k * k));
  }
  const double alpha = options.laplace_pseudo_count;
  double total = 0.0;
  for (std::uint64_t n : confusion.counts) total += double(n);
  const double joint_norm = total + double(k) * k * alpha;
  // Smoothed joint p(true i, measured j) and its marginals.
  std::vector<double> joint(std::size_t(k) * k);
  std::vector<double> p_true(k, 0.0), p_measured(k, 0.0);
  for (int i = 0; i < k; ++i) {
    for (int j = 0; j < k; ++j) {
      const double p = (double(confusion.at(i, j)) + alpha) / joint_norm;
      joint[std::size_t(i) * k + j] = p;
      p_true[i] += p;
      p_measured[j] += p;
    }
  }
  SensorModel out;
  out.num_classes = k;
  out.prior_log_odds.resize(k);
  out.hit_log_odds.resize(k);
  out.miss_log_odds.resize(k);
  out.log_prior.resize(k);
  out.log_likelihood.resize(std::size_t(k) * k);
  for (int c = 0; c < k; ++c) {
    const double p_cc = joint[std::size_t(c) * k + c];
    out.prior_log_odds[c] = float(Logit(p_true[c]));
    out.hit_log_odds[c] = float(Logit(p_cc / p_measured[c]));
    out.miss_log_odds[c] = float(Logit((p_true[c] - p_cc) / (1.0 - p_measured[c])));
    out.log_prior[c] = float(std::log(p_true[c]));
    for (int j = 0; j < k; ++j) {
      out.log_likelihood[std::size_t(j) * k + c] =
          float(std::log(joint[std::size_t(c) * k + j] / p_true[c]));
    }
  }
  *model = std::move(out);
  return Status::Ok();
}

}  // namespace reefmap
