#include "reefmap/core/superpixel/slic_options.h"

#include <cmath>
#include <sstream>
#include <string>

namespace reefmap {
namespace {

Status FieldError(const std::string& field, const std::string& rule, double value) {
  std::ostringstream msg;
  msg << field << ": must be " << rule << " (got " << value << ")";
  return Status::Error(msg.str());
}

bool PositiveFinite(float v) { return std::isfinite(v) && v > 0.0f; }

}  // namespace

Status SlicOptions::Validate() const {
  if (grid_size_px < 2 || grid_size_px > 256) {
    return FieldError("grid_size_px", "in [2, 256]", grid_size_px);
  }
  if (num_iterations < 1 || num_iterations > 100) {
    return FieldError("num_iterations", "in [1, 100]", num_iterations);
  }
  if (!PositiveFinite(spatial_scale_grid)) {
    return FieldError("spatial_scale_grid", "finite and > 0", spatial_scale_grid);
  }
  if (!PositiveFinite(intensity_scale)) {
    return FieldError("intensity_scale", "finite and > 0", intensity_scale);
  }
  if (!PositiveFinite(inverse_depth_scale_per_m)) {
    return FieldError("inverse_depth_scale_per_m", "finite and > 0", inverse_depth_scale_per_m);
  }
  if (!PositiveFinite(min_depth_m)) return FieldError("min_depth_m", "finite and > 0", min_depth_m);
  if (!std::isfinite(max_depth_m) || !(max_depth_m > min_depth_m)) {
    return FieldError("max_depth_m", "finite and > min_depth_m", max_depth_m);
  }
  if (!PositiveFinite(depth_huber_m)) {
    return FieldError("depth_huber_m", "finite and > 0", depth_huber_m);
  }
  if (robust_iterations < 1 || robust_iterations > 100) {
    return FieldError("robust_iterations", "in [1, 100]", robust_iterations);
  }
  if (!PositiveFinite(plane_inlier_base_m)) {
    return FieldError("plane_inlier_base_m", "finite and > 0", plane_inlier_base_m);
  }
  if (!std::isfinite(plane_inlier_quadratic_per_m) || plane_inlier_quadratic_per_m < 0.0f) {
    return FieldError("plane_inlier_quadratic_per_m", "finite and >= 0",
                      plane_inlier_quadratic_per_m);
  }
  if (min_valid_depth_pixels < 3) {
    return FieldError("min_valid_depth_pixels", ">= 3 (a plane needs three points)",
                      min_valid_depth_pixels);
  }
  if (!(min_inlier_ratio >= 0.0f && min_inlier_ratio <= 1.0f)) {
    return FieldError("min_inlier_ratio", "in [0, 1]", min_inlier_ratio);
  }
  if (!(min_view_cos > 0.0f && min_view_cos < 1.0f)) {
    return FieldError("min_view_cos", "in (0, 1)", min_view_cos);
  }
  if (num_threads < 0) return FieldError("num_threads", ">= 0 (0 = all cores)", num_threads);
  return Status::Ok();
}

}  // namespace reefmap
