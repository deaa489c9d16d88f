#include "reefmap/datasets/render/render_options.h"

#include <cmath>

namespace reefmap {
namespace {

bool NonNegativeFinite(const Eigen::Vector3d& v) { return v.allFinite() && v.minCoeff() >= 0.0; }
bool UnitRange(const Eigen::Vector3d& v) { return NonNegativeFinite(v) && v.maxCoeff() <= 1.0; }

}  // namespace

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
