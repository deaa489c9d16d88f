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

// A stationary Gaussian random field of zero mean, unit variance and correlation length
// `scale_px` (the σ of its Gaussian kernel), evolving over frames as AR(1) with correlation ρ.
// It is white noise on a grid `step` = max(1, ⌊scale/4⌋) times coarser than the image, blurred
// there with σ = scale/step, divided by the kernel's exact standard deviation and bilinearly
// upsampled.
class SmoothField {
 public:
  SmoothField(double scale_px, double rho) : rho_(rho) {
    step_ = std::max(1, static_cast<int>(scale_px / 4.0));
    const double sigma = scale_px / step_;
    const int ksize = 2 * static_cast<int>(std::ceil(3.0 * sigma)) + 1;
    const cv::Mat k = cv::getGaussianKernel(ksize, sigma, CV_64F);
    const double k2 = k.dot(k);  // Σ k², per axis; the 2-D kernel's is its square
    gain_ = 1.0 / k2;            // 1 / √((Σ k²)²)
    ksize_ = ksize;
    sigma_ = sigma;
  }

  // Advances one frame and returns the CV_32FC1 field of an image of `size`.
  cv::Mat Next(cv::Size size, std::mt19937_64& rng) {
    const cv::Size grid((size.width + step_ - 1) / step_ + 1, (size.height + step_ - 1) / step_ + 1);
    std::normal_distribution<float> gauss(0.0f, 1.0f);
    const bool fresh = white_.size() != grid;
    if (fresh) white_ = cv::Mat::zeros(grid, CV_32FC1);  // the first frame is all fresh noise
    const float keep = fresh ? 0.0f : static_cast<float>(rho_);
    const float add = fresh ? 1.0f : static_cast<float>(std::sqrt(1.0 - rho_ * rho_));
    for (int v = 0; v < grid.height; ++v) {
      float* w = white_.ptr<float>(v);
      for (int u = 0; u < grid.width; ++u) w[u] = keep * w[u] + add * gauss(rng);
    }
    cv::Mat smooth;
    cv::GaussianBlur(white_, smooth, cv::Size(ksize_, ksize_), sigma_, sigma_, cv::BORDER_REFLECT);
    smooth *= gain_;
    if (step_ == 1) return smooth(cv::Rect(0, 0, size.width, size.height)).clone();
    // Grid node g sits at pixel g·step; pixel u maps to grid coordinate u / step.
    cv::Mat out(size, CV_32FC1);
    for (int v = 0; v < size.height; ++v) {
      const float gv = static_cast<float>(v) / step_;
      const int v0 = static_cast<int>(gv);
      const float fv = gv - v0;
      const float* r0 = smooth.ptr<float>(v0);
      const float* r1 = smooth.ptr<float>(std::min(v0 + 1, grid.height - 1));
      float* o = out.ptr<float>(v);
      for (int u = 0; u < size.width; ++u) {
        const float gu = static_cast<float>(u) / step_;
        const int u0 = static_cast<int>(gu);
        const int u1 = std::min(u0 + 1, grid.width - 1);
        const float fu = gu - u0;
        o[u] = (1 - fv) * ((1 - fu) * r0[u0] + fu * r0[u1]) + fv * ((1 - fu) * r1[u0] + fu * r1[u1]);
      }
    }
    return out;
  }

 private:
  double rho_;
  int step_ = 1, ksize_ = 1;
  double sigma_ = 1.0, gain_ = 1.0;
  cv::Mat white_;  // the AR(1) state
};

// Standard normal quantile by bisection on erfc (called once per option set).
double NormalQuantile(double p) {
  double lo = -10.0, hi = 10.0;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (0.5 * std::erfc(-mid / std::sqrt(2.0)) < p) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  return 0.5 * (lo + hi);
}

struct Blob {
  double cx = 0.0, cy = 0.0, r = 0.0;  // centre and radius, px
  double vx = 0.0, vy = 0.0;           // drift per frame, px
  std::uint16_t fill = kUnknownClassId;
};

}  // namespace

struct SegmentationNoiseModel::State {
  std::unique_ptr<SmoothField> confusion, choice, shift_u, shift_v;
  std::vector<Blob> blobs;
};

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
  if (!(blob_lifetime_frames >= 1.0) || !std::isfinite(blob_lifetime_frames)) {
    return Status::Error("blob_lifetime_frames must be finite and >= 1 (got " +
                         std::to_string(blob_lifetime_frames) + ")");
  }
  if (!(blob_speed_px >= 0.0) || !std::isfinite(blob_speed_px)) {
    return Status::Error("blob_speed_px must be finite and >= 0 (got " + std::to_string(blob_speed_px) + ")");
  }
  if (!(similar_confusion >= 0.0 && similar_confusion < 1.0)) {
    return Status::Error("similar_confusion must lie in [0, 1) (got " +
                         std::to_string(similar_confusion) + ")");
  }
  if (similar_confusion > 0.0 && similar_classes.empty()) {
    return Status::Error("similar_confusion needs similar_classes (groups of class names)");
  }
  for (std::size_t g = 0; g < similar_classes.size(); ++g) {
    if (similar_classes[g].size() < 2) {
      return Status::Error("similar_classes group " + std::to_string(g) +
                           " needs at least two class names");
    }
  }
  if (!(confusion_scale_px > 0.0 && confusion_scale_px <= 1000.0)) {
    return Status::Error("confusion_scale_px must lie in (0, 1000] (got " +
                         std::to_string(confusion_scale_px) + ")");
  }
  if (!(boundary_error_px >= 0.0 && boundary_error_px <= 100.0)) {
    return Status::Error("boundary_error_px must lie in [0, 100] (got " +
                         std::to_string(boundary_error_px) + ")");
  }
  if (!(boundary_scale_px > 0.0 && boundary_scale_px <= 1000.0)) {
    return Status::Error("boundary_scale_px must lie in (0, 1000] (got " +
                         std::to_string(boundary_scale_px) + ")");
  }
  if (!(temporal_correlation >= 0.0 && temporal_correlation < 1.0)) {
    return Status::Error("temporal_correlation must lie in [0, 1) (got " +
                         std::to_string(temporal_correlation) + ")");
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

SegmentationNoiseModel::SegmentationNoiseModel(const ClassList& classes,
                                               const SegmentationNoiseOptions& o)
    : classes_(classes), options_(o), state_(std::make_unique<State>()) {
  o.Validate().WithContext("segmentation_noise.").ThrowIfError();
  index_ = IndexTable(classes);
  if (!o.confusion_matrix.empty() && o.confusion_matrix.size() != classes.size()) {
    throw InputError("segmentation_noise.confusion_matrix has " +
                     std::to_string(o.confusion_matrix.size()) + " rows but the class list has " +
                     std::to_string(classes.size()) + " classes");
  }
  for (const BoundaryShift& b : o.boundary_shifts) {
    if (index_[b.class_id] < 0) {
      throw InputError("segmentation_noise.boundary_shifts: class_id " + std::to_string(b.class_id) +
                       " is not in the class list");
    }
  }
  similar_.assign(classes.size(), {});
  bool any_group = false;
  for (const std::vector<std::string>& group : o.similar_classes) {
    std::vector<int> members;
    for (const std::string& name : group) {
      const auto index = classes.IndexOfName(name);
      if (index) members.push_back(static_cast<int>(*index));
    }
    if (members.size() < 2) continue;
    any_group = true;
    for (int a : members) {
      for (int b : members) {
        if (a != b && std::find(similar_[a].begin(), similar_[a].end(), b) == similar_[a].end()) {
          similar_[a].push_back(b);
        }
      }
    }
  }
  if (!o.similar_classes.empty() && !any_group) {
    std::string names;
    for (const ClassInfo& c : classes.classes()) names += (names.empty() ? "" : ", ") + c.name;
    throw InputError("segmentation_noise.similar_classes: no group names two classes of the "
                     "sequence (" + names + ")");
  }
  for (std::vector<int>& s : similar_) std::sort(s.begin(), s.end());
  const double rho = o.temporal_correlation;
  if (o.similar_confusion > 0.0) {
    state_->confusion = std::make_unique<SmoothField>(o.confusion_scale_px, rho);
    state_->choice = std::make_unique<SmoothField>(o.confusion_scale_px, rho);
  }
  if (o.boundary_error_px > 0.0) {
    state_->shift_u = std::make_unique<SmoothField>(o.boundary_scale_px, rho);
    state_->shift_v = std::make_unique<SmoothField>(o.boundary_scale_px, rho);
  }
}

SegmentationNoiseModel::~SegmentationNoiseModel() = default;
SegmentationNoiseModel::SegmentationNoiseModel(SegmentationNoiseModel&&) noexcept = default;

cv::Mat SegmentationNoiseModel::Apply(const cv::Mat& labels, std::mt19937_64& rng,
                                      SegmentationNoiseSummary* summary) {
  const SegmentationNoiseOptions& o = options_;
  const ClassList& classes = classes_;
  const std::vector<int>& index = index_;
  CheckLabels(labels, index, "segmentation noise");
  SegmentationNoiseSummary s;
  s.pixels = static_cast<std::int64_t>(labels.total());
  cv::Mat out = labels.clone();
  for (const BoundaryShift& b : o.boundary_shifts) s.changed_boundary += ShiftBoundary(&out, b);

  if (state_->shift_u) {
    // Each known pixel reads the (shifted) label at its displaced position, when that is known.
    const cv::Mat du = state_->shift_u->Next(out.size(), rng);
    const cv::Mat dv = state_->shift_v->Next(out.size(), rng);
    const cv::Mat source = out.clone();
    const float sigma = static_cast<float>(o.boundary_error_px);
    for (int v = 0; v < out.rows; ++v) {
      std::uint16_t* row = out.ptr<std::uint16_t>(v);
      const float* pu = du.ptr<float>(v);
      const float* pv = dv.ptr<float>(v);
      for (int u = 0; u < out.cols; ++u) {
        if (row[u] == kUnknownClassId) continue;
        const int su = std::clamp(static_cast<int>(std::lround(u + sigma * pu[u])), 0, out.cols - 1);
        const int sv = std::clamp(static_cast<int>(std::lround(v + sigma * pv[u])), 0, out.rows - 1);
        const std::uint16_t moved = source.at<std::uint16_t>(sv, su);
        if (moved != kUnknownClassId && moved != row[u]) {
          row[u] = moved;
          ++s.changed_boundary;
        }
      }
    }
  }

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

  if (state_->confusion) {
    const cv::Mat field = state_->confusion->Next(out.size(), rng);
    const cv::Mat choice = state_->choice->Next(out.size(), rng);
    const float threshold = static_cast<float>(NormalQuantile(1.0 - o.similar_confusion));
    for (int v = 0; v < out.rows; ++v) {
      std::uint16_t* row = out.ptr<std::uint16_t>(v);
      const float* f = field.ptr<float>(v);
      const float* c = choice.ptr<float>(v);
      for (int u = 0; u < out.cols; ++u) {
        if (row[u] == kUnknownClassId || f[u] <= threshold) continue;
        const std::vector<int>& similar = similar_[index[row[u]]];
        if (similar.empty()) continue;
        // Φ(choice) is uniform on (0, 1): it picks one similar class, smoothly in space.
        const double q = 0.5 * std::erfc(-c[u] / std::sqrt(2.0));
        const std::size_t k = std::min(similar.size() - 1, static_cast<std::size_t>(q * similar.size()));
        row[u] = classes[similar[k]].id;
        ++s.changed_confusion;
      }
    }
  }

  // Blobs: survivors drift on, the rest are drawn afresh.
  std::vector<Blob> alive;
  const double survival = 1.0 - 1.0 / o.blob_lifetime_frames;
  if (survival > 0.0) {
    for (Blob b : state_->blobs) {
      if (!(uniform(rng) < survival)) continue;
      b.cx += b.vx;
      b.cy += b.vy;
      const bool inside = b.cx > -b.r && b.cy > -b.r && b.cx < out.cols + b.r && b.cy < out.rows + b.r;
      if (inside) alive.push_back(b);
    }
  }
  while (alive.size() < static_cast<std::size_t>(o.blobs_per_frame)) {
    Blob b;
    b.cx = uniform(rng) * out.cols;
    b.cy = uniform(rng) * out.rows;
    b.r = o.blob_min_radius_px + uniform(rng) * (o.blob_max_radius_px - o.blob_min_radius_px);
    if (o.blob_random_class && !classes.empty()) {
      b.fill = classes[std::min(classes.size() - 1,
                                static_cast<std::size_t>(uniform(rng) * classes.size()))].id;
    }
    if (o.blob_speed_px > 0.0) {
      const double heading = 2.0 * 3.14159265358979323846 * uniform(rng);
      b.vx = o.blob_speed_px * std::cos(heading);
      b.vy = o.blob_speed_px * std::sin(heading);
    }
    alive.push_back(b);
  }
  for (const Blob& b : alive) {
    const double cx = b.cx, cy = b.cy, r = b.r;
    const int v0 = std::max(0, static_cast<int>(cy - r)), v1 = std::min(out.rows - 1, static_cast<int>(cy + r));
    const int u0 = std::max(0, static_cast<int>(cx - r)), u1 = std::min(out.cols - 1, static_cast<int>(cx + r));
    for (int v = v0; v <= v1; ++v) {
      std::uint16_t* row = out.ptr<std::uint16_t>(v);
      for (int u = u0; u <= u1; ++u) {
        if ((u - cx) * (u - cx) + (v - cy) * (v - cy) <= r * r && row[u] != b.fill) {
          row[u] = b.fill;
          ++s.changed_blobs;
        }
      }
    }
  }
  state_->blobs = std::move(alive);
  if (summary) *summary = s;
  return out;
}

cv::Mat ApplySegmentationNoise(const cv::Mat& labels, const ClassList& classes,
                               const SegmentationNoiseOptions& o, std::mt19937_64& rng,
                               SegmentationNoiseSummary* summary) {
  SegmentationNoiseModel model(classes, o);
  return model.Apply(labels, rng, summary);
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
