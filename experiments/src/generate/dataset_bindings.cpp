#include "reefmap/experiments/generate/dataset_bindings.h"

#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace reefmap {
namespace {

void BindUint16(FieldBinder& b, const char* name, std::uint16_t& value) {
  int v = value;
  b.Field(name, v);
  if (v < 0 || v > std::numeric_limits<std::uint16_t>::max()) {
    b.Fail(name, "must lie in [0, 65535] (got " + std::to_string(v) + ")");
  }
  value = static_cast<std::uint16_t>(v);
}

// A list of whole numbers, stored as doubles in YAML.
std::vector<int> ToInts(FieldBinder& b, const char* name, const std::vector<double>& values) {
  std::vector<int> out;
  for (double v : values) {
    if (!(std::abs(v) < 1e9) || v != std::round(v)) b.Fail(name, "must hold whole numbers");
    out.push_back(static_cast<int>(v));
  }
  return out;
}

}  // namespace

void BindVector3(FieldBinder& b, const char* name, Eigen::Vector3d& value) {
  std::vector<double> v = {value.x(), value.y(), value.z()};
  b.Field(name, v);
  if (v.size() != 3) b.Fail(name, "must be a list of 3 numbers [x, y, z]");
  value = Eigen::Vector3d(v[0], v[1], v[2]);
}

void Bind(FieldBinder& b, FlatSeabedOptions& o) {
  b.Field("size_x_m", o.size_x_m);
  b.Field("size_y_m", o.size_y_m);
  b.Field("depth_z_m", o.depth_z_m);
  b.Field("cell_m", o.cell_m);
}

void Bind(FieldBinder& b, SinusoidalSeabedOptions& o) {
  b.Field("size_x_m", o.size_x_m);
  b.Field("size_y_m", o.size_y_m);
  b.Field("depth_z_m", o.depth_z_m);
  b.Field("amplitude_m", o.amplitude_m);
  b.Field("wavelength_m", o.wavelength_m);
  b.Field("cell_m", o.cell_m);
}

void Bind(FieldBinder& b, CoralReefOptions& o) {
  b.Field("size_x_m", o.size_x_m);
  b.Field("size_y_m", o.size_y_m);
  b.Field("cell_m", o.cell_m);
  b.Field("base_z_m", o.base_z_m);
  b.Field("relief_amplitude_m", o.relief_amplitude_m);
  b.Field("relief_wavelength_m", o.relief_wavelength_m);
  b.Field("relief_octaves", o.relief_octaves);
  b.Field("drop_height_m", o.drop_height_m);
  b.Field("drop_width_m", o.drop_width_m);
  b.Field("drop_meander_m", o.drop_meander_m);
  b.Field("rock_slope_deg", o.rock_slope_deg);
  b.Field("rock_fraction", o.rock_fraction);
  b.Field("branching_colonies", o.branching_colonies);
  b.Field("mound_colonies", o.mound_colonies);
  b.Field("table_colonies", o.table_colonies);
  b.Field("colony_scale", o.colony_scale);
  b.Field("max_colony_slope_deg", o.max_colony_slope_deg);
}

void Bind(FieldBinder& b, IndoorRoomOptions& o) {
  b.Field("size_x_m", o.size_x_m);
  b.Field("size_y_m", o.size_y_m);
  b.Field("wall_height_m", o.wall_height_m);
  b.Field("floor_cell_m", o.floor_cell_m);
  b.Field("blue_objects", o.blue_objects);
  b.Field("other_objects", o.other_objects);
  b.Field("distractor_objects", o.distractor_objects);
  b.Field("object_size_m", o.object_size_m);
}

void Bind(FieldBinder& b, FaultScarpOptions& o) {
  b.Field("size_x_m", o.size_x_m);
  b.Field("size_y_m", o.size_y_m);
  b.Field("cell_m", o.cell_m);
  b.Field("base_z_m", o.base_z_m);
  b.Field("climb_m", o.climb_m);
  b.Field("scarp_width_m", o.scarp_width_m);
  b.Field("fault_meander_m", o.fault_meander_m);
  b.Field("roughness_m", o.roughness_m);
  b.Field("rock_slope_deg", o.rock_slope_deg);
}

void Bind(FieldBinder& b, DiverOptions& o) {
  b.Field("height_m", o.height_m);
  BindUint16(b, "instance_id", o.instance_id);
  b.Field("segments", o.segments);
}

void Bind(FieldBinder& b, MeshFileOptions& o) {
  b.Field("path", o.path);
  b.Field("class_name", o.class_name);
  BindUint16(b, "class_id", o.class_id);
  b.Field("class_per_material", o.class_per_material);
  b.Field("scale", o.scale);
  BindVector3(b, "offset_m", o.offset_m);
}

void Bind(FieldBinder& b, SceneSpec& spec) {
  std::visit([&b](auto& options) { Bind(b, options); }, spec);
}

void Bind(FieldBinder& b, PinholeCamera& o) {
  b.Field("fx", o.fx);
  b.Field("fy", o.fy);
  b.Field("cx", o.cx);
  b.Field("cy", o.cy);
  b.Field("width", o.width);
  b.Field("height", o.height);
}

void Bind(FieldBinder& b, RenderOptions& o) {
  BindVector3(b, "light_direction_W", o.light_direction_W);
  b.Field("light_intensity", o.light_intensity);
  b.Field("ambient", o.ambient);
  BindVector3(b, "background_rgb", o.background_rgb);
  b.Field("point_light_intensity", o.point_light_intensity);
  BindVector3(b, "point_light_W", o.point_light_W);
  b.Field("point_light_reference_m", o.point_light_reference_m);
  b.Field("specular_weight", o.specular_weight);
  b.Field("specular_exponent", o.specular_exponent);
  b.Field("smooth_shading_crease_deg", o.smooth_shading_crease_deg);
  b.Field("underwater", o.underwater);
  BindVector3(b, "attenuation_rgb_per_m", o.attenuation_rgb_per_m);
  BindVector3(b, "backscatter_rgb_per_m", o.backscatter_rgb_per_m);
  BindVector3(b, "veiling_light_rgb", o.veiling_light_rgb);
  b.Field("near_clip_m", o.near_clip_m);
  b.Field("far_clip_m", o.far_clip_m);
  b.Field("max_backface_fraction", o.max_backface_fraction);
  b.Field("num_threads", o.num_threads);
}

void Bind(FieldBinder& b, CameraNoiseOptions& o) {
  b.Field("vignetting", o.vignetting);
  b.Field("blur_sigma_px", o.blur_sigma_px);
  b.Field("bayer", o.bayer);
  b.Field("full_well_electrons", o.full_well_electrons);
  b.Field("read_noise_electrons", o.read_noise_electrons);
}

void Bind(FieldBinder& b, DepthNoiseOptions& o) {
  b.Enum(
      "model", o.model, [](DepthNoiseModel m) { return std::string(DepthNoiseModelName(m)); },
      [](const std::string& name) {
        const std::optional<DepthNoiseModel> m = ParseDepthNoiseModel(name);
        if (!m) throw InputError("unknown model '" + name + "' (none, kinect, stereo, icl_nuim)");
        return *m;
      });
  b.Field("min_depth_m", o.min_depth_m);
  b.Field("max_depth_m", o.max_depth_m);
  b.Field("max_incidence_deg", o.max_incidence_deg);
  b.Field("axial_base_m", o.axial_base_m);
  b.Field("axial_quadratic_m", o.axial_quadratic_m);
  b.Field("axial_offset_m", o.axial_offset_m);
  b.Field("axial_angle_m", o.axial_angle_m);
  b.Field("lateral_base_px", o.lateral_base_px);
  b.Field("lateral_angle_px", o.lateral_angle_px);
  b.Field("baseline_m", o.baseline_m);
  b.Field("focal_px", o.focal_px);
  b.Field("disparity_sigma_px", o.disparity_sigma_px);
  b.Field("subpixel_levels", o.subpixel_levels);
  b.Field("jitter_sigma_px", o.jitter_sigma_px);
}

void Bind(FieldBinder& b, SegmentationNoiseOptions& o) {
  std::vector<double> flat;
  for (const auto& row : o.confusion_matrix) flat.insert(flat.end(), row.begin(), row.end());
  b.Field("confusion_matrix", flat);
  const auto n = static_cast<std::size_t>(std::llround(std::sqrt(static_cast<double>(flat.size()))));
  if (n * n != flat.size()) {
    b.Fail("confusion_matrix", "must hold n² numbers (row-major, n = number of classes); got " +
                                   std::to_string(flat.size()));
  }
  o.confusion_matrix.assign(n, std::vector<double>(n));
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < n; ++j) o.confusion_matrix[i][j] = flat[i * n + j];
  }
  b.Field("confusion_cell_px", o.confusion_cell_px);

  std::vector<double> ids, shifts;
  for (const BoundaryShift& s : o.boundary_shifts) {
    ids.push_back(s.class_id);
    shifts.push_back(s.shift_px);
  }
  b.Field("boundary_shift_class_ids", ids);
  b.Field("boundary_shift_px", shifts);
  const std::vector<int> id_ints = ToInts(b, "boundary_shift_class_ids", ids);
  const std::vector<int> shift_ints = ToInts(b, "boundary_shift_px", shifts);
  if (id_ints.size() != shift_ints.size()) {
    b.Fail("boundary_shift_px", "needs one entry per boundary_shift_class_ids entry");
  }
  o.boundary_shifts.clear();
  for (std::size_t k = 0; k < id_ints.size(); ++k) {
    if (id_ints[k] < 0 || id_ints[k] >= kUnknownClassId) {
      b.Fail("boundary_shift_class_ids", "class ids must lie in [0, 65534]");
    }
    o.boundary_shifts.push_back({static_cast<std::uint16_t>(id_ints[k]), shift_ints[k]});
  }
  b.Field("blobs_per_frame", o.blobs_per_frame);
  b.Field("blob_min_radius_px", o.blob_min_radius_px);
  b.Field("blob_max_radius_px", o.blob_max_radius_px);
  b.Field("blob_random_class", o.blob_random_class);
  b.Field("blob_lifetime_frames", o.blob_lifetime_frames);
  b.Field("blob_speed_px", o.blob_speed_px);
  b.Field("similar_classes", o.similar_classes);
  b.Field("similar_confusion", o.similar_confusion);
  b.Field("confusion_scale_px", o.confusion_scale_px);
  b.Field("boundary_error_px", o.boundary_error_px);
  b.Field("boundary_scale_px", o.boundary_scale_px);
  b.Field("temporal_correlation", o.temporal_correlation);
}

void Bind(FieldBinder& b, PoseDriftOptions& o) {
  b.Field("translation_sigma_m_per_sqrt_m", o.translation_sigma_m_per_sqrt_m);
  b.Field("yaw_sigma_rad_per_sqrt_m", o.yaw_sigma_rad_per_sqrt_m);
}

void Bind(FieldBinder& b, LawnmowerOptions& o) {
  b.Field("x_min_m", o.x_min_m);
  b.Field("x_max_m", o.x_max_m);
  b.Field("y_min_m", o.y_min_m);
  b.Field("y_max_m", o.y_max_m);
  b.Field("line_spacing_m", o.line_spacing_m);
  b.Field("altitude_z_m", o.altitude_z_m);
}

void Bind(FieldBinder& b, OrbitOptions& o) {
  BindVector3(b, "centre_m", o.centre_m);
  b.Field("radius_m", o.radius_m);
  b.Field("height_above_m", o.height_above_m);
  b.Field("revolutions", o.revolutions);
}

void Bind(FieldBinder& b, StraightLineOptions& o) {
  BindVector3(b, "start_m", o.start_m);
  BindVector3(b, "end_m", o.end_m);
  b.Field("pitch_down_deg", o.pitch_down_deg);
}

void Bind(FieldBinder& b, LoopOptions& o) {
  BindVector3(b, "centre_m", o.centre_m);
  b.Field("radius_m", o.radius_m);
  b.Field("pitch_down_deg", o.pitch_down_deg);
}

}  // namespace reefmap
