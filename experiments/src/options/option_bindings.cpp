#include "options/option_bindings.h"

#include "reefmap/core/semantics/fusion_model.h"

namespace reefmap {
namespace {

// std::uint32_t fields bound through std::size_t.
void BindU32(FieldBinder& b, const char* name, std::uint32_t& value) {
  std::size_t wide = value;
  b.Field(name, wide);
  if (wide > 0xFFFFFFFFu) b.Fail(name, "must fit in 32 bits");
  value = static_cast<std::uint32_t>(wide);
}

}  // namespace

void Bind(FieldBinder& b, SlicOptions& o) {
  b.Field("grid_size_px", o.grid_size_px);
  b.Field("num_iterations", o.num_iterations);
  b.Field("spatial_scale_grid", o.spatial_scale_grid);
  b.Field("intensity_scale", o.intensity_scale);
  b.Field("inverse_depth_scale_per_m", o.inverse_depth_scale_per_m);
  b.Field("min_depth_m", o.min_depth_m);
  b.Field("max_depth_m", o.max_depth_m);
  b.Field("depth_huber_m", o.depth_huber_m);
  b.Field("robust_iterations", o.robust_iterations);
  b.Field("plane_inlier_base_m", o.plane_inlier_base_m);
  b.Field("plane_inlier_quadratic_per_m", o.plane_inlier_quadratic_per_m);
  b.Field("min_valid_depth_pixels", o.min_valid_depth_pixels);
  b.Field("min_inlier_ratio", o.min_inlier_ratio);
  b.Field("min_view_cos", o.min_view_cos);
  b.Field("num_threads", o.num_threads);
  b.Field("use_avx2", o.use_avx2);
}

void Bind(FieldBinder& b, SurfelFusionOptions& o) {
  b.Field("min_depth_m", o.min_depth_m);
  b.Field("max_depth_m", o.max_depth_m);
  b.Field("disparity_error_px", o.disparity_error_px);
  b.Field("baseline_m", o.baseline_m);
  b.Field("min_depth_tolerance_m", o.min_depth_tolerance_m);
  b.Field("max_normal_angle_deg", o.max_normal_angle_deg);
  b.Enum("weight", o.weight);
  b.Enum("free_space", o.free_space);
  b.Field("free_space_tolerance_factor", o.free_space_tolerance_factor);
  b.Field("free_space_down_weight_factor", o.free_space_down_weight_factor);
}

void Bind(FieldBinder& b, SurfelPruningOptions& o) {
  // `preset: wang2019` starts from Wang et al.'s rule and constants; keys after it override.
  std::string preset = "none";
  b.Field("preset", preset);
  if (preset == "wang2019") {
    o = SurfelPruningOptions::Wang2019();
  } else if (preset != "none") {
    b.Fail("preset", "unknown preset '" + preset + "' (expected none or wang2019)");
  }
  b.Enum("rule", o.rule);
  BindU32(b, "min_observations", o.min_observations);
  BindU32(b, "window_keyframes", o.window_keyframes);
  BindU32(b, "min_contradictions", o.min_contradictions);
}

void Bind(FieldBinder& b, KeyframeSelectionOptions& o) {
  b.Field("min_translation_m", o.min_translation_m);
  b.Field("min_rotation_deg", o.min_rotation_deg);
  b.Field("min_overlap_ratio", o.min_overlap_ratio);
}

void Bind(FieldBinder& b, LoopClosureOptions& o) {
  b.Field("enabled", o.enabled);
  b.Field("max_distance_m", o.max_distance_m);
  b.Field("max_angle_deg", o.max_angle_deg);
  b.Field("min_keyframe_gap", o.min_keyframe_gap);
  b.Field("miss_rate", o.miss_rate);
  b.Field("translation_noise_m", o.translation_noise_m);
  b.Field("rotation_noise_deg", o.rotation_noise_deg);
  b.Field("translation_sigma_m", o.translation_sigma_m);
  b.Field("rotation_sigma_deg", o.rotation_sigma_deg);
}

void Bind(FieldBinder& b, PoseGraphOptimizerOptions& o) {
  b.Field("max_iterations", o.max_iterations);
  b.Field("function_tolerance", o.function_tolerance);
  b.Field("loop_huber_sigma", o.loop_huber_sigma);
  b.Field("num_threads", o.num_threads);
}

namespace {

// SurfelMapperOptions without its superpixels (shared with the pixel-surfel mapper).
void BindSurfelPipeline(FieldBinder& b, SurfelMapperOptions& o) {
  b.Nested("fusion", [&](FieldBinder& c) { Bind(c, o.fusion); });
  b.Nested("pruning", [&](FieldBinder& c) { Bind(c, o.pruning); });
  b.Nested("keyframes", [&](FieldBinder& c) { Bind(c, o.keyframes); });
  b.Field("local_map_hops", o.local_map_hops);
  b.Field("local_map_radius_m", o.local_map_radius_m);
  b.Nested("loop_closure", [&](FieldBinder& c) { Bind(c, o.loop_closure); });
  b.Nested("optimizer", [&](FieldBinder& c) { Bind(c, o.optimizer); });
  b.Field("optimize_on_loop_closure", o.optimize_on_loop_closure);
  b.Field("optimize_in_finish", o.optimize_in_finish);
  b.Field("odometry_translation_sigma_m", o.odometry_translation_sigma_m);
  b.Field("odometry_rotation_sigma_deg", o.odometry_rotation_sigma_deg);
  b.Field("odometry_translation_sigma_m_per_sqrt_m", o.odometry_translation_sigma_m_per_sqrt_m);
  b.Field("odometry_rotation_sigma_deg_per_sqrt_m", o.odometry_rotation_sigma_deg_per_sqrt_m);
  b.Field("disc_mesh_segments", o.disc_mesh_segments);
}

}  // namespace

void Bind(FieldBinder& b, SurfelMapperOptions& o) {
  b.Nested("superpixels", [&](FieldBinder& c) { Bind(c, o.superpixels); });
  BindSurfelPipeline(b, o);
}

void Bind(FieldBinder& b, PixelSurfelMapperOptions& o) {
  b.Field("pixel_stride", o.pixel_stride);
  b.Enum("position", o.position);
  b.Field("min_valid_fraction", o.min_valid_fraction);
  b.Field("max_depth_step_ratio", o.max_depth_step_ratio);
  b.Field("min_view_cos", o.min_view_cos);
  b.Field("max_radius_view_factor", o.max_radius_view_factor);
  BindSurfelPipeline(b, o.surfel);
}

void Bind(FieldBinder& b, SemanticOptions& o) {
  b.Enum("model", o.model);
  b.Field("num_classes", o.num_classes);
  b.Field("binary_class_index", o.binary_class_index);
  b.Field("binary_rest_index", o.binary_rest_index);
  b.Enum("histogram_policy", o.histogram_policy);
  b.Field("p_hit", o.p_hit);
  b.Field("p_miss", o.p_miss);
  b.Enum("ism_log_odds", o.ism_log_odds);
  b.Field("prior_log_odds", o.prior_log_odds);
  b.Field("min_log_odds", o.min_log_odds);
  b.Field("max_log_odds", o.max_log_odds);
  b.Enum("bayesian_likelihood", o.bayesian_likelihood);
  b.Field("min_likelihood", o.min_likelihood);
}

void Bind(FieldBinder& b, OctoMapMapperOptions& o) {
  b.Field("resolution_m", o.resolution_m);
  b.Field("max_range_m", o.max_range_m);
  b.Field("min_depth_m", o.min_depth_m);
  b.Field("pixel_stride", o.pixel_stride);
  b.Field("discretize", o.discretize);
  b.Field("prob_hit", o.prob_hit);
  b.Field("prob_miss", o.prob_miss);
  b.Field("clamping_min", o.clamping_min);
  b.Field("clamping_max", o.clamping_max);
  b.Field("occupancy_threshold", o.occupancy_threshold);
}

void Bind(FieldBinder& b, VoxelMapperOptions& o) {
  b.Field("voxel_size_m", o.voxel_size_m);
  b.Field("truncation_distance_m", o.truncation_distance_m);
  b.Field("max_weight", o.max_weight);
  b.Enum("weighting", o.weighting);
  b.Field("min_depth_m", o.min_depth_m);
  b.Field("max_depth_m", o.max_depth_m);
  b.Field("allocation_pixel_stride", o.allocation_pixel_stride);
  b.Field("min_surface_weight", o.min_surface_weight);
  b.Field("semantic_band_voxels", o.semantic_band_voxels);
}

#ifdef REEFMAP_HAVE_OPEN3D
void Bind(FieldBinder& b, Open3DTsdfMapperOptions& o) {
  b.Field("voxel_size_m", o.voxel_size_m);
  b.Field("truncation_distance_m", o.truncation_distance_m);
  b.Field("max_depth_m", o.max_depth_m);
  b.Field("volume_unit_resolution", o.volume_unit_resolution);
  b.Field("depth_sampling_stride", o.depth_sampling_stride);
}
#endif

}  // namespace reefmap
