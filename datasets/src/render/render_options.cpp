#include "reefmap/datasets/render/render_options.h"

#include <cmath>

namespace reefmap {
namespace {

bool NonNegativeFinite(const Eigen::Vector3d& v) { return v.allFinite() && v.minCoeff() >= 0.0; }
bool UnitRange(const Eigen::Vector3d& v) { return NonNegativeFinite(v) && v.maxCoeff() <= 1.0; }

}  // namespace

bool RenderOptions::per_pixel_shading() const {
  return point_light_intensity > 0.0 || specular_weight > 0.0 || smooth_shading_crease_deg > 0.0;
}

Status RenderOptions::Validate() const {
  if (!light_direction_W.allFinite() || light_direction_W.norm() < 1e-9) {
    return Status::Error("light_direction_W must be a finite non-zero vector");
  }
  if (!(light_intensity >= 0.0) || !std::isfinite(light_intensity)) {
    return Status::Error("light_intensity must be finite and >= 0");
  }
  if (!(ambient >= 0.0) || !std::isfinite(ambient)) {
    return Status::Error("ambient must be finite and >= 0");
  }
  if (!UnitRange(background_rgb)) return Status::Error("background_rgb must lie in [0, 1]");
  if (!(point_light_intensity >= 0.0) || !std::isfinite(point_light_intensity)) {
    return Status::Error("point_light_intensity must be finite and >= 0");
  }
  if (!point_light_W.allFinite()) return Status::Error("point_light_W must be finite");
  if (!(point_light_reference_m > 0.0) || !std::isfinite(point_light_reference_m)) {
    return Status::Error("point_light_reference_m must be finite and > 0");
  }
  if (!(specular_weight >= 0.0) || !std::isfinite(specular_weight)) {
    return Status::Error("specular_weight must be finite and >= 0");
  }
  if (!(specular_exponent >= 1.0) || !std::isfinite(specular_exponent)) {
    return Status::Error("specular_exponent must be finite and >= 1");
  }
  if (!(smooth_shading_crease_deg >= 0.0 && smooth_shading_crease_deg < 180.0)) {
    return Status::Error("smooth_shading_crease_deg must lie in [0, 180)");
  }
  if (!NonNegativeFinite(attenuation_rgb_per_m)) {
    return Status::Error("attenuation_rgb_per_m must be finite and >= 0");
  }
  if (!NonNegativeFinite(backscatter_rgb_per_m)) {
    return Status::Error("backscatter_rgb_per_m must be finite and >= 0");
  }
  if (!UnitRange(veiling_light_rgb)) return Status::Error("veiling_light_rgb must lie in [0, 1]");
  if (!(near_clip_m >= 0.0) || !std::isfinite(near_clip_m)) {
    return Status::Error("near_clip_m must be finite and >= 0");
  }
  if (!(far_clip_m > near_clip_m) || !std::isfinite(far_clip_m)) {
    return Status::Error("far_clip_m must be finite and greater than near_clip_m");
  }
  if (!(max_backface_fraction >= 0.0 && max_backface_fraction <= 1.0)) {
    return Status::Error("max_backface_fraction must lie in [0, 1]");
  }
  if (num_threads < 0) return Status::Error("num_threads must be >= 0 (0 = the calling thread's default)");
  return Status::Ok();
}

}  // namespace reefmap
