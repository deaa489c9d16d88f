#include "reefmap/core/mapping/surfel_mapper.h"
#include "reefmap/core/mapping/stage_clock.h"

#include <chrono>
#include <cmath>
#include <vector>

#include "reefmap/core/posegraph/surfel_deformation.h"
#include "reefmap/core/surfel/disc_mesh.h"
#include "reefmap/core/surfel/surfel_fusion.h"
#include "reefmap/core/geometry/angles.h"

namespace reefmap {
Status SurfelMapperOptions::Validate() const {
  REEFMAP_RETURN_IF_ERROR(superpixels.Validate().WithContext("superpixels."));
  REEFMAP_RETURN_IF_ERROR(fusion.Validate().WithContext("fusion."));
  REEFMAP_RETURN_IF_ERROR(pruning.Validate().WithContext("pruning."));
  REEFMAP_RETURN_IF_ERROR(keyframes.Validate().WithContext("keyframes."));
  if (local_map_hops < 0) return Status::Error("local_map_hops must be >= 0");
  if (!(local_map_radius_m >= 0.0 && local_map_radius_m <= 1e6)) {
    return Status::Error("local_map_radius_m must be in [0, 1e6] m");
  }
  REEFMAP_RETURN_IF_ERROR(loop_closure.Validate().WithContext("loop_closure."));
  REEFMAP_RETURN_IF_ERROR(optimizer.Validate().WithContext("optimizer."));
  if (!(odometry_translation_sigma_m > 0.0 && std::isfinite(odometry_translation_sigma_m))) {
    return Status::Error("odometry_translation_sigma_m must be > 0");
  }
  if (!(odometry_rotation_sigma_deg > 0.0 && std::isfinite(odometry_rotation_sigma_deg))) {
    return Status::Error("odometry_rotation_sigma_deg must be > 0");
  }
  if (!(odometry_translation_sigma_m_per_sqrt_m >= 0.0 &&
        std::isfinite(odometry_translation_sigma_m_per_sqrt_m))) {
    return Status::Error("odometry_translation_sigma_m_per_sqrt_m must be >= 0");
  }
  if (!(odometry_rotation_sigma_deg_per_sqrt_m >= 0.0 &&
        std::isfinite(odometry_rotation_sigma_deg_per_sqrt_m))) {
    return Status::Error("odometry_rotation_sigma_deg_per_sqrt_m must be >= 0");
  }
  if (disc_mesh_segments < 3) return Status::Error("disc_mesh_segments must be >= 3");
  return Status::Ok();
}

SurfelMapper::SurfelMapper(const PinholeCamera& camera, const ClassList& classes,
                           const SurfelMapperOptions& options, std::uint64_t seed)
    : Mapper(camera), classes_(classes), options_(options), rng_(seed) {
  camera.Validate().WithContext("camera: ").ThrowIfError();
  options_.Validate().WithContext("surfel mapper options: ").ThrowIfError();
  slic_ = std::make_unique<SlicSuperpixels>(options_.superpixels);
  grey_rgb_ = cv::Mat(camera.height, camera.width, CV_8UC3, cv::Scalar(128, 128, 128));
  if (HasSemanticClasses(classes_)) {
    // The class list is authoritative for the class count (configs are checked against it).
    options_.semantics.num_classes = static_cast<int>(classes_.size());
    options_.semantics.Validate().WithContext("surfel mapper options: semantics.").ThrowIfError();
    semantics_ = std::make_unique<SurfelSemantics>(options_.semantics, classes_);
    map_.AddObserver(semantics_.get());
  }
}

SurfelMapper::~SurfelMapper() = default;

IntegrateResult SurfelMapper::DoIntegrate(const Frame& frame) {
  Stopwatch watch;
  const cv::Mat& rgb = frame.rgb.empty() ? grey_rgb_ : frame.rgb;
  slic_->Compute(rgb, frame.depth_m, camera(), &superpixels_);  // reuses the buffers
  StageTimings timings;
  timings.Add("superpixels", watch.Lap());
  return Run(frame, superpixels_, std::move(timings));
}

IntegrateResult SurfelMapper::IntegrateSuperpixels(const Frame& frame,
                                                   const SuperpixelImage& superpixels) {
  const PinholeCamera& cam = camera();
  IntegrateResult result;
  result.status = frame.ValidatePose();
  if (result.status.ok() &&
      (superpixels.width != cam.width || superpixels.height != cam.height ||
       superpixels.assignment.size() != static_cast<std::size_t>(cam.width) * cam.height)) {
    result.status = Status::Error(
        "frame " + std::to_string(frame.index) + ": superpixel image is " +
        std::to_string(superpixels.width) + "x" + std::to_string(superpixels.height) +
        ", camera expects " + std::to_string(cam.width) + "x" + std::to_string(cam.height));
  }
  if (!result.status.ok()) return Counted(std::move(result));
  superpixels_ = superpixels;
  result.timings.Add("superpixels", StageLap{});
  return Counted(Run(frame, superpixels_, std::move(result.timings)));
}

IntegrateResult SurfelMapper::Run(const Frame& frame, const SuperpixelImage& superpixels,
                                  StageTimings timings) {
  IntegrateResult result;
  result.timings = std::move(timings);
  // Measure first: a frame with bad labels is rejected before it changes the map.
  Stopwatch semantics_watch;
  if (semantics_) {
    result.status = semantics_->Measure(frame, superpixels);
    if (!result.status.ok()) return result;
  }
  StageLap semantics_lap = semantics_watch.Lap();
  observations_.clear();
  Stopwatch watch;
  const SE3d T_W_C = Orthonormalized(correction_ * frame.T_W_C);

  bool any_usable = false;
  for (const Superpixel& sp : superpixels.superpixels) {
    if (IsUsableSuperpixel(sp, options_.fusion)) {
      any_usable = true;
      break;
    }
  }
  // A frame without a single usable measurement (no depth, all out of range) changes nothing:
  // no keyframe, no fusion, no free-space carving.
  StageLap deformation_lap;
  const bool new_keyframe = any_usable && (current_keyframe_ == kNoKeyframe ||
                                           IsNewKeyframe(graph_[current_keyframe_].T_W_K, T_W_C,
                                                         last_overlap_ratio_, options_.keyframes));
  if (new_keyframe) deformation_lap = AddKeyframe(frame, T_W_C);
  const SE3d T_W_C_used = Orthonormalized(correction_ * frame.T_W_C);  // moved by a loop closure
  last_T_W_C_ = T_W_C_used;
  result.timings.Add("keyframe", watch.Lap() - deformation_lap);
  if (!any_usable) {  // the stages of every frame, in the same order
    for (const char* stage : {"association", "fusion", "initialisation"}) {
      result.timings.Add(stage, StageLap{});
    }
    result.timings.Add("semantics", semantics_lap);
    result.timings.Add("pruning", StageLap{});
    result.timings.Add("deformation", StageLap{});
    return result;
  }

  AssociateSurfels(map_, superpixels, camera(), T_W_C_used, options_.fusion, &association_,
                   options_.superpixels.num_threads);
  // The overlap decides about the next frame (one frame late, because association needs the local
  // map of the keyframe decision). A keyframe's own new surfels explain its view, so after a
  // keyframe the overlap criterion starts afresh.
  last_overlap_ratio_ = new_keyframe ? 1.0 : association_.OverlapRatio();
  result.timings.Add("association", watch.Lap());

  const FusionCounts counts =
      FuseAssociatedSurfels(association_, superpixels, T_W_C_used, current_keyframe_,
                            options_.fusion, &map_, &observations_);
  summary_.surfels_fused += counts.fused;
  summary_.removed_free_space += counts.removed_free_space;
  summary_.down_weighted_free_space += counts.down_weighted;
  result.timings.Add("fusion", watch.Lap());

  summary_.surfels_created +=
      InitialiseSurfels(association_, superpixels, T_W_C_used, current_keyframe_, options_.fusion,
                        &map_, &observations_);
  result.timings.Add("initialisation", watch.Lap());

  if (semantics_) semantics_->Apply(observations_, map_);
  semantics_lap = semantics_lap + watch.Lap();
  result.timings.Add("semantics", semantics_lap);

  summary_.pruned += PruneUnstableActiveSurfels(current_keyframe_, options_.pruning, &map_);
  result.timings.Add("pruning", watch.Lap());
  result.timings.Add("deformation", deformation_lap);
  return result;
}

StageLap SurfelMapper::AddKeyframe(const Frame& frame, const SE3d& T_W_C) {
  Keyframe keyframe;
  keyframe.frame_index = frame.index;
  keyframe.stamp = frame.stamp;
  keyframe.T_W_K = T_W_C;
  keyframe.T_W_K_odom = frame.T_W_C;
  keyframe.T_W_K_gt = frame.T_W_C_gt ? *frame.T_W_C_gt : frame.T_W_C;
  const KeyframeId previous = current_keyframe_;
  current_keyframe_ = graph_.AddKeyframe(keyframe);
  ++summary_.keyframes;
  if (previous != kNoKeyframe) {
    PoseGraphEdge edge;
    edge.from = previous;
    edge.to = current_keyframe_;
    edge.type = EdgeType::kSequential;
    edge.T_from_to = Inverse(graph_[previous].T_W_K_odom) * keyframe.T_W_K_odom;
    const double distance_m = edge.T_from_to.translation().norm();
    const auto sigma = [distance_m](double fixed, double per_sqrt_m) {
      return std::sqrt(fixed * fixed + per_sqrt_m * per_sqrt_m * distance_m);
    };
    edge.translation_sigma_m = sigma(options_.odometry_translation_sigma_m,
                                     options_.odometry_translation_sigma_m_per_sqrt_m);
    edge.rotation_sigma_rad = sigma(options_.odometry_rotation_sigma_deg,
                                    options_.odometry_rotation_sigma_deg_per_sqrt_m) * kDegToRad;
    graph_.AddEdge(edge);
  }

  StageLap deformation_lap;
  const std::vector<KeyframeId> local = graph_.LocalMap(current_keyframe_, options_.local_map_hops);
  if (auto loop =
          DetectGroundTruthLoop(graph_, current_keyframe_, local, options_.loop_closure, &rng_)) {
    graph_.AddEdge(*loop);
    ++summary_.loop_closures;
    ++loops_since_optimisation_;
    if (options_.optimize_on_loop_closure) {
      Stopwatch watch;
      OptimizeAndDeform();
      deformation_lap = watch.Lap();
    }
  }
  UpdateLocalMap();
  return deformation_lap;
}

void SurfelMapper::OptimizeAndDeform() {
  std::vector<SE3d> before(graph_.size()), after(graph_.size());
  for (KeyframeId k = 0; k < graph_.size(); ++k) before[k] = graph_[k].T_W_K;
  summary_.last_optimisation = OptimizePoseGraph(options_.optimizer, &graph_);
  ++summary_.optimisations;
  loops_since_optimisation_ = 0;
  if (!summary_.last_optimisation.solved) return;
  for (KeyframeId k = 0; k < graph_.size(); ++k) after[k] = graph_[k].T_W_K;
  summary_.deformed += DeformSurfels(before, after, &map_);
  const Keyframe& latest = graph_[current_keyframe_];
  correction_ = Orthonormalized(latest.T_W_K * Inverse(latest.T_W_K_odom));
}

void SurfelMapper::UpdateLocalMap() {
  const ActivationChange change =
      map_.UpdateActiveKeyframes(graph_.LocalMap(current_keyframe_, options_.local_map_hops,
                                                 options_.local_map_radius_m));
  summary_.deactivated += change.deactivated;
  summary_.reactivated += change.reactivated;
}

void SurfelMapper::Finish() {
  if (current_keyframe_ == kNoKeyframe) return;
  if (options_.optimize_in_finish && loops_since_optimisation_ > 0) OptimizeAndDeform();
  summary_.pruned += PruneUnstableSurfels(current_keyframe_, options_.pruning, &map_);
}

MapCloud SurfelMapper::ExportCloud() const {
  MapCloud cloud;
  cloud.elements.reserve(map_.size());
  map_.ForEachLive([&](SurfelSlot slot, const Surfel& s) {
    MapElement e;
    if (semantics_) semantics_->Describe(slot, &e);
    e.p_W = s.p_W;
    e.n_W = s.n_W;
    e.radius_m = s.radius_m;
    e.area_m2 = static_cast<float>(M_PI) * s.radius_m * s.radius_m;
    e.weight = s.weight;
    e.r = s.r;
    e.g = s.g;
    e.b = s.b;
    cloud.elements.push_back(e);
  });
  return cloud;
}

MapMesh SurfelMapper::ExportMesh() const {
  return MakeSurfelDiscMesh(ExportCloud(), options_.disc_mesh_segments);
}

std::vector<KeyframePose> SurfelMapper::KeyframeTrajectory() const {
  std::vector<KeyframePose> trajectory;
  trajectory.reserve(graph_.size());
  for (const Keyframe& k : graph_.keyframes()) {
    trajectory.push_back({k.frame_index, k.stamp, k.T_W_K, k.T_W_K_gt});
  }
  return trajectory;
}

MapperStats SurfelMapper::MapSize() const {
  MapperStats stats;
  stats.num_elements = map_.size();
  stats.bytes_per_element = SurfelMap::BytesPerSlot();
  std::size_t graph_bytes = graph_.keyframes().capacity() * sizeof(Keyframe) +
                            graph_.edges().capacity() * sizeof(PoseGraphEdge);
  for (KeyframeId k = 0; k < graph_.size(); ++k) {
    graph_bytes += graph_.neighbours(k).capacity() * sizeof(KeyframeId);
  }
  stats.map_bytes = map_.MemoryBytes() + graph_bytes + (semantics_ ? semantics_->MemoryBytes() : 0);
  return stats;
}

}  // namespace reefmap
