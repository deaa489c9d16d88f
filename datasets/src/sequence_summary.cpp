#include "reefmap/datasets/sequence_summary.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace reefmap {
namespace {

// Depth histogram with 1 mm bins up to 100 m: exact enough for a median, constant memory.
class DepthHistogram {
 public:
  static constexpr double kBinM = 0.001;
  static constexpr std::size_t kBins = 100000;

  DepthHistogram() : counts_(kBins + 1, 0) {}

  void Add(const cv::Mat& depth) {
    for (int v = 0; v < depth.rows; ++v) {
      const float* row = depth.ptr<float>(v);
      for (int u = 0; u < depth.cols; ++u) {
        ++stats_.pixels;
        const float z = row[u];
        if (!IsValidDepth(z)) continue;
        ++stats_.valid_pixels;
        min_ = std::min<double>(min_, z);
        max_ = std::max<double>(max_, z);
        sum_ += z;
        counts_[std::min<std::size_t>(static_cast<std::size_t>(z / kBinM), kBins)]++;
      }
    }
  }

  DepthStatistics Finish() const {
    DepthStatistics s = stats_;
    if (s.valid_pixels == 0) return s;
    s.min_m = min_;
    s.max_m = max_;
    s.mean_m = sum_ / static_cast<double>(s.valid_pixels);
    const std::size_t half = (s.valid_pixels + 1) / 2;
    std::size_t seen = 0;
    for (std::size_t b = 0; b <= kBins; ++b) {
      seen += counts_[b];
      if (seen >= half) {
        s.median_m = std::clamp((static_cast<double>(b) + 0.5) * kBinM, min_, max_);
        break;
      }
    }
    return s;
  }

 private:
  std::vector<std::size_t> counts_;
  DepthStatistics stats_;
  double min_ = std::numeric_limits<double>::infinity();
  double max_ = 0.0;
  double sum_ = 0.0;
};

}  // namespace

SequenceSummary SummarizeSequence(SequenceReader& reader, const SummaryOptions& options) {
  SequenceSummary summary;
  summary.info = reader.info();
  summary.duration_s = summary.info.last_stamp - summary.info.first_stamp;
  summary.label_pixels_per_class.assign(summary.info.classes.size(), 0);
  std::vector<std::int32_t> lookup(summary.info.classes.IdSpan(), -1);
  for (std::size_t i = 0; i < summary.info.classes.size(); ++i) {
    lookup[summary.info.classes[i].id] = static_cast<std::int32_t>(i);
  }

  DepthHistogram histogram;
  std::optional<SE3d> previous_pose;
  const std::size_t stride = std::max<std::size_t>(options.depth_stride_frames, 1);
  reader.Rewind();
  for (ReadResult r = reader.Next(); r.kind != ReadResult::Kind::kEnd; r = reader.Next()) {
    if (r.kind == ReadResult::Kind::kBadFrame) {
      summary.bad_frames.push_back(r.reason);
      continue;
    }
    const Frame& f = r.frame;
    if (summary.good_frames % stride == 0) histogram.Add(f.depth_m);
    ++summary.good_frames;
    if (f.has_pose) {
      ++summary.frames_with_pose;
      if (previous_pose) {
        const SE3d delta = Inverse(*previous_pose) * f.T_W_C;
        summary.trajectory_length_m += delta.translation().norm();
        summary.trajectory_rotation_deg += RotationAngleRad(delta) * 180.0 / M_PI;
      }
      previous_pose = f.T_W_C;
    }
    if (!f.labels.empty() && !lookup.empty()) {
      for (int v = 0; v < f.labels.rows; ++v) {
        const std::uint16_t* row = f.labels.ptr<std::uint16_t>(v);
        for (int u = 0; u < f.labels.cols; ++u) {
          if (row[u] < lookup.size() && lookup[row[u]] >= 0) {
            ++summary.label_pixels_per_class[lookup[row[u]]];
          }
        }
      }
    }
  }
  summary.depth = histogram.Finish();
  return summary;
}

}  // namespace reefmap
