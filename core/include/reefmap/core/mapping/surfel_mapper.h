#pragma once
// Dense surfel mapping of Wang et al. 2019 (thesis §4.3): SLIC superpixels → association with the
// local map (BFS over the keyframe graph) → fusion by eq. 4.3 → new surfels → pruning; loop
// closures from a ground-truth place recogniser, Ceres pose-graph optimisation and deformation of
// the surfels with their keyframes.
//
// Poses: Frame::T_W_C is used as odometry. After an optimisation, later frames are corrected by
// T_W_K · T_W_K_odom⁻¹ of the latest keyframe so that they stay consistent with the optimised
// graph. Loop closures are found from Frame::T_W_C_gt, or from T_W_C when the frame carries no
// separate ground truth (then T_W_C is exact by the Frame contract).
//
// Stages reported per frame (StageTimings, milliseconds, in this order, also for a frame without
// a usable measurement): superpixels, keyframe (selection, loop detection, local-map update),
// association, fusion, initialisation, semantics (label measurement and fusion), pruning,
// deformation (surfels moved by an optimisation in this frame; includes the Ceres solve).

#include <cstdint>
#include <memory>
#include <random>
#include <string>

#include "reefmap/core/mapping/mapper.h"
#include "reefmap/core/mapping/surfel_semantics.h"
#include "reefmap/core/posegraph/ground_truth_loop_detector.h"
#include "reefmap/core/posegraph/keyframe_graph.h"
#include "reefmap/core/posegraph/keyframe_selection.h"
#include "reefmap/core/posegraph/pose_graph_optimizer.h"
#include "reefmap/core/superpixel/slic.h"
#include "reefmap/core/superpixel/slic_options.h"
#include "reefmap/core/surfel/association.h"
#include "reefmap/core/surfel/surfel_fusion.h"
#include "reefmap/core/surfel/surfel_fusion_options.h"
#include "reefmap/core/surfel/surfel_map.h"
#include "reefmap/core/surfel/surfel_pruning.h"

namespace reefmap {

struct SurfelMapperOptions {
  // Superpixel extraction (eq. 4.2); its num_threads also sets the threads of the association.
  SlicOptions superpixels;
  SurfelFusionOptions fusion;          // association gates and eq. 4.3 weights
  SurfelPruningOptions pruning;        // unstable-surfel removal
  KeyframeSelectionOptions keyframes;  // when a frame becomes a keyframe
  int local_map_hops = 3;              // BFS depth of the local map over the keyframe graph
  // Keyframes whose cameras lie within this distance of the current keyframe's (estimated poses)
  // join the local map, hops or not; 0 = the graph alone (the thesis, Wang et al. 2019).
  double local_map_radius_m = 0.0;
  LoopClosureOptions loop_closure;     // ground-truth place recogniser
  PoseGraphOptimizerOptions optimizer;
  bool optimize_on_loop_closure = true;  // optimise + deform as soon as a loop is closed
  bool optimize_in_finish = true;        // optimise + deform in Finish() if loops were added since
  // Assumed odometry noise between consecutive keyframes (σ of each sequential edge's translation
  // and rotation-vector components): σ² = σ_fixed² + σ_walk²·Δs, with Δs the odometry distance
  // between the two keyframes in metres. The per-√m terms match a random-walk drift (as
  // pose_drift generates: σ per √m travelled); with them 0 every edge gets the fixed σ.
  double odometry_translation_sigma_m = 0.01;
  double odometry_rotation_sigma_deg = 0.5;
  double odometry_translation_sigma_m_per_sqrt_m = 0.0;
  double odometry_rotation_sigma_deg_per_sqrt_m = 0.0;
  int disc_mesh_segments = 8;  // polygon corners per surfel in ExportMesh()
  // Label fusion per surfel (thesis §4.4). Active when the class list has ≥ 2 classes, whose size
  // then replaces semantics.num_classes. Frames without labels or probabilities leave the
  // semantic state unchanged.
  SemanticOptions semantics;

  // Checks every field, nested ones with their path (e.g. "fusion.max_depth_m …").
  Status Validate() const;
};

// Counts over the whole run so far.
struct SurfelMapperSummary {
  std::size_t keyframes = 0;
  std::size_t loop_closures = 0;
  std::size_t optimisations = 0;
  std::size_t surfels_created = 0;
  std::size_t surfels_fused = 0;  // fusions (one surfel fused in k frames counts k)
  std::size_t removed_free_space = 0;
  std::size_t down_weighted_free_space = 0;
  std::size_t pruned = 0;
  std::size_t deactivated = 0;  // moves to inactive storage
  std::size_t reactivated = 0;  // moves back to the active set
  std::size_t deformed = 0;     // surfel moves by deformation
  PoseGraphSummary last_optimisation;
};

class SurfelMapper final : public Mapper {
 public:
  // Throws InputError when `options` or `camera` are invalid (message names the field).
  SurfelMapper(const PinholeCamera& camera, const ClassList& classes,
               const SurfelMapperOptions& options, std::uint64_t seed = 0);
  ~SurfelMapper() override;

  std::string Name() const override { return "surfel"; }

  // Integrate() takes superpixels from SLIC on frame.rgb (a constant grey image when absent) and
  // frame.depth_m. IntegrateSuperpixels() runs the same pipeline with superpixels computed
  // elsewhere (tests, external segmenters, the pixel-surfel mapper): the frame supplies index,
  // stamp and poses; its images are not read. `superpixels` must match the camera size. Frames
  // of both are counted in Stats().
  IntegrateResult IntegrateSuperpixels(const Frame& frame, const SuperpixelImage& superpixels);

  // Optimises the graph if loops were added since the last optimisation (optimize_in_finish),
  // then prunes unstable surfels of the whole map.
  void Finish() override;

  MapCloud ExportCloud() const override;  // every live surfel, world frame
  MapMesh ExportMesh() const override;    // MakeSurfelDiscMesh(ExportCloud())
  // Every keyframe of the graph with its pose after the last optimisation.
  std::vector<KeyframePose> KeyframeTrajectory() const override;

  const SurfelMap& surfel_map() const { return map_; }
  // Parallel per-slot arrays (e.g. semantics) subscribe here; see surfel_map.h.
  void AddSlotObserver(SlotObserver* observer) { map_.AddObserver(observer); }
  // Surfels fused or created by the last integrated frame, with their superpixel; together with
  // last_superpixels() this is what a semantic layer needs to update its per-slot state. Pruning
  // at the end of the frame may have freed some of these slots (check SurfelMap::IsLive).
  const std::vector<SurfelObservation>& last_observations() const { return observations_; }
  const SuperpixelImage& last_superpixels() const { return superpixels_; }
  const KeyframeGraph& keyframe_graph() const { return graph_; }
  const SurfelMapperSummary& summary() const { return summary_; }
  const SurfelMapperOptions& options() const { return options_; }
  // Current reference keyframe (kNoKeyframe before the first frame).
  KeyframeId current_keyframe() const { return current_keyframe_; }
  // The drift-corrected camera pose used for the last integrated frame.
  const SE3d& last_T_W_C() const { return last_T_W_C_; }

 private:
  IntegrateResult DoIntegrate(const Frame& frame) override;
  MapperStats MapSize() const override;
  IntegrateResult Run(const Frame& frame, const SuperpixelImage& superpixels, StageTimings timings);
  // Creates a keyframe for `frame` at T_W_C; returns the time spent optimising + deforming.
  StageLap AddKeyframe(const Frame& frame, const SE3d& T_W_C);
  void OptimizeAndDeform();
  void UpdateLocalMap();

  ClassList classes_;
  SurfelMapperOptions options_;
  std::unique_ptr<SlicSuperpixels> slic_;
  std::mt19937_64 rng_;
  SurfelMap map_;
  KeyframeGraph graph_;
  SurfelAssociation association_;                // reused between frames
  std::vector<SurfelObservation> observations_;  // of the last integrated frame
  SuperpixelImage superpixels_;                  // of the last integrated frame
  cv::Mat grey_rgb_;                             // stand-in colour image for depth-only frames
  KeyframeId current_keyframe_ = kNoKeyframe;
  SE3d correction_ = SE3d::Identity();  // T_W_K · T_W_K_odom⁻¹ of the latest keyframe
  SE3d last_T_W_C_ = SE3d::Identity();
  double last_overlap_ratio_ = 1.0;
  std::size_t loops_since_optimisation_ = 0;
  SurfelMapperSummary summary_;
  std::unique_ptr<SurfelSemantics> semantics_;  // null without a class list
};

}  // namespace reefmap
