#include "reefmap/datasets/noise/noise_presets.h"

#include <map>

#include "io/yaml_util.h"
#include "reefmap/datasets/config_dir.h"

namespace reefmap {

DepthNoiseOptions LoadDepthNoisePreset(const std::string& name_or_file) {
  const std::filesystem::path file = ResolvePreset("noise", name_or_file);
  const YAML::Node root = LoadYamlFileStrict(file);
  if (!root.IsMap()) throw InputError(file.string() + ": a depth noise preset must be a YAML map");
  DepthNoiseOptions o;
  const std::map<std::string, double*> numbers = {
      {"min_depth_m", &o.min_depth_m},           {"max_depth_m", &o.max_depth_m},
      {"max_incidence_deg", &o.max_incidence_deg}, {"axial_base_m", &o.axial_base_m},
      {"axial_quadratic_m", &o.axial_quadratic_m}, {"axial_offset_m", &o.axial_offset_m},
      {"axial_angle_m", &o.axial_angle_m},       {"lateral_base_px", &o.lateral_base_px},
      {"lateral_angle_px", &o.lateral_angle_px}, {"baseline_m", &o.baseline_m},
      {"focal_px", &o.focal_px},                 {"disparity_sigma_px", &o.disparity_sigma_px},
      {"jitter_sigma_px", &o.jitter_sigma_px}};
  std::set<std::string> allowed = {"model", "subpixel_levels", "sensor"};
  for (const auto& entry : numbers) allowed.insert(entry.first);
  const std::string context = "depth noise preset: ";
  CheckYamlKeys(root, allowed, file, context);
  if (root["model"]) {
    const std::string name = yaml_util::Get<std::string>(root, "model", file, context);
    const Status parsed = ParseEnum(name, &o.model);
    if (!parsed.ok()) {
      throw InputError(YamlWhere(file, root["model"]) + ": " + context + "model: " +
                       parsed.message());
    }
  }
  for (const auto& [key, field] : numbers) *field = yaml_util::GetOr(root, key, *field, file, context);
  o.subpixel_levels = yaml_util::GetOr(root, "subpixel_levels", o.subpixel_levels, file, context);
  o.Validate().WithContext(file.string() + ": " + context).ThrowIfError();
  return o;
}

std::optional<SegmentationNoiseOptions> SegmentationNoisePreset(const std::string& name) {
  if (name == "none") return SegmentationNoiseOptions{};
  if (name != "cnn_like") return std::nullopt;
  SegmentationNoiseOptions o;
  // Classes a CNN mixes up: planar structure, objects among themselves, substrates, corals.
  o.similar_classes = {{"floor", "wall"},
                       {"furniture", "other_object", "blue_object"},
                       {"sand", "rock"},
                       {"coral_branching", "coral_mound", "coral_table"},
                       {"rock", "coral_mound"}};
  o.similar_confusion = 0.10;
  o.confusion_scale_px = 24.0;
  o.boundary_error_px = 3.0;
  o.boundary_scale_px = 6.0;
  o.temporal_correlation = 0.8;  // patches last about 5 frames
  o.blobs_per_frame = 3;
  o.blob_min_radius_px = 8.0;
  o.blob_max_radius_px = 30.0;
  o.blob_random_class = true;
  o.blob_lifetime_frames = 5.0;
  o.blob_speed_px = 4.0;
  return o;
}

std::vector<std::string> SegmentationNoisePresetNames() { return {"none", "cnn_like"}; }

}  // namespace reefmap
