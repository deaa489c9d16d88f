#include "reefmap/eval/semantics/fusion_gain.h"

#include <cmath>
#include <limits>

#include "reefmap/core/parallelism.h"
#include "reefmap/eval/geometry/geometry_metrics.h"
#include "reefmap/eval/geometry/point_hash_grid.h"
#include "reefmap/eval/semantics/frame_segmentation.h"

namespace reefmap {

Status FusionGainOptions::Validate() const {
  if (max_frames < 1) return Status::Error("max_frames must be >= 1");
  if (!(match_distance_m > 0.0 && match_distance_m <= 1.0)) {
    return Status::Error("match_distance_m must lie in (0, 1]");
  }
  if (!(max_disc_radius_m >= 0.0 && max_disc_radius_m <= 10.0)) {
    return Status::Error("max_disc_radius_m must lie in [0, 10]");
  }
  return Status::Ok();
}

FusionGainEvaluator::FusionGainEvaluator(const ClassList& classes, const PinholeCamera& camera,
                                         std::size_t num_frames,
                                         std::optional<std::uint16_t> binary_class,
                                         const FusionGainOptions& options)
    : classes_(classes), camera_(camera), options_(options) {
  options.Validate().WithContext("fusion gain: ").ThrowIfError();
  classes.Validate().WithContext("fusion gain: class list: ").ThrowIfError();
  camera.Validate().WithContext("fusion gain: camera: ").ThrowIfError();
  index_of_ = ClassIndexTable(classes);
  if (binary_class) {
    const int interest = LookupClassIndex(index_of_, *binary_class);
    if (interest < 0) {
      throw InputError("fusion gain: binary class id " + std::to_string(*binary_class) +
                       " is not in the class list");
    }
    scored_of_.assign(classes.size(), 0);
    scored_of_[static_cast<std::size_t>(interest)] = 1;
    scored_names_ = {"rest", classes[static_cast<std::size_t>(interest)].name};
  } else {
    for (std::size_t i = 0; i < classes.size(); ++i) {
      scored_of_.push_back(static_cast<int>(i));
      scored_names_.push_back(classes[i].name);
    }
  }
  stride_ = std::max<std::size_t>(1, (num_frames + options.max_frames - 1) / options.max_frames);
}

int FusionGainEvaluator::Scored(std::uint16_t id) const {
  const int index = LookupClassIndex(index_of_, id);
  return index < 0 ? -1 : scored_of_[static_cast<std::size_t>(index)];
}

void FusionGainEvaluator::Add(const Frame& frame) {
  const std::size_t n = offered_++;
  if (n % stride_ != 0 || kept_.size() >= options_.max_frames) return;
  const std::string name = FrameDescription(frame);
  if (frame.gt_labels.empty() || frame.gt_labels.type() != CV_16UC1) {
    throw InputError(name + ": fusion gain needs CV_16UC1 ground-truth labels");
  }
  const cv::Size size(camera_.width, camera_.height);
  if (frame.gt_labels.size() != size) {
    throw InputError(name + ": ground-truth labels are " + std::to_string(frame.gt_labels.cols) +
                     "x" + std::to_string(frame.gt_labels.rows) + " but the camera is " +
                     std::to_string(size.width) + "x" + std::to_string(size.height));
  }
  Kept k;
  k.input_labels = FrameInputLabels(frame, classes_).clone();
  if (k.input_labels.type() != CV_16UC1 || k.input_labels.size() != size) {
    throw InputError(name + ": fusion gain needs CV_16UC1 input labels of the camera's size");
  }
  k.gt_labels = frame.gt_labels.clone();
  if (frame.depth_m.type() != CV_32FC1 || frame.depth_m.size() != size) {
    throw InputError(name + ": fusion gain needs CV_32FC1 depth of the camera's size");
  }
  k.depth_m = frame.depth_m.clone();
  if (frame.T_W_C_gt) {
    k.T_W_C = *frame.T_W_C_gt;
  } else if (frame.has_pose) {
    k.T_W_C = frame.T_W_C;
  } else {
    throw InputError(name + ": fusion gain needs the frame's pose");
  }
  kept_.push_back(std::move(k));
}

FusionGainResult FusionGainEvaluator::Evaluate(const MapCloud& map) const {
  const std::size_t n = scored_names_.size();
  ConfusionMatrix frame_confusion(n), map_confusion(n);
  const std::size_t none = frame_confusion.no_prediction();
  FusionGainResult result;
  result.class_names = scored_names_;
  result.num_frames = kept_.size();
  const ElementDiscs discs = CollectElementDiscs(map, true, options_.max_disc_radius_m);
  const PointHashGrid grid(discs.centres, discs.normals, discs.radii, options_.match_distance_m);
  for (const Kept& k : kept_) {
    // Per pixel: the scored truth, and the map element labelling its surface point (−1: none).
    const int W = camera_.width, H = camera_.height;
    std::vector<std::int64_t> element(static_cast<std::size_t>(W) * H, -1);
    std::vector<int> truth(element.size(), -1);
    ParallelFor(0, H, 8, 0, [&](int v) {
      const std::uint16_t* gt = k.gt_labels.ptr<std::uint16_t>(v);
      const float* depth = k.depth_m.ptr<float>(v);
      for (int u = 0; u < W; ++u) {
        const std::size_t i = static_cast<std::size_t>(v) * W + u;
        const float z = depth[u];
        if (!(z > 0.0f) || !std::isfinite(z)) continue;
        truth[i] = Scored(gt[u]);
        if (truth[i] < 0 || grid.size() == 0) continue;
        const Eigen::Vector3d p_W = k.T_W_C * camera_.BackProject(u, v, z);
        std::size_t nearest = 0;
        if (std::isfinite(grid.NearestDistance(p_W, options_.match_distance_m, &nearest))) {
          element[i] = static_cast<std::int64_t>(discs.element[nearest]);
        }
      }
    });
    for (int v = 0; v < H; ++v) {
      const std::uint16_t* input = k.input_labels.ptr<std::uint16_t>(v);
      for (int u = 0; u < W; ++u) {
        const std::size_t i = static_cast<std::size_t>(v) * W + u;
        if (truth[i] < 0) continue;
        ++result.num_truth_pixels;
        if (element[i] < 0) continue;
        ++result.num_pixels;
        const int from_map = Scored(map.elements[static_cast<std::size_t>(element[i])].label);
        const int from_frame = Scored(input[u]);
        const std::size_t t = static_cast<std::size_t>(truth[i]);
        map_confusion.Add(t, from_map < 0 ? none : static_cast<std::size_t>(from_map));
        frame_confusion.Add(t, from_frame < 0 ? none : static_cast<std::size_t>(from_frame));
      }
    }
  }
  result.coverage = result.num_truth_pixels > 0
                        ? static_cast<double>(result.num_pixels) / static_cast<double>(result.num_truth_pixels)
                        : std::numeric_limits<double>::quiet_NaN();
  result.frame = ScoreConfusion(frame_confusion);
  result.map = ScoreConfusion(map_confusion);
  result.gain = result.map.mean_iou - result.frame.mean_iou;  // NaN propagates
  return result;
}

}  // namespace reefmap
