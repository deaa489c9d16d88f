#include "reefmap/core/resource_limits.h"

#include <cmath>
#include <cstdio>
#include <string>

namespace reefmap {
namespace {

ResourceLimits& Limits() {
  static ResourceLimits limits;
  return limits;
}

}  // namespace

Status ResourceLimits::Validate() const {
  if (max_runs == 0) return Status::Error("max_runs must be ≥ 1");
  if (max_yaml_nodes == 0) return Status::Error("max_yaml_nodes must be ≥ 1");
  if (!(max_map_memory_gb > 0.0) || !std::isfinite(max_map_memory_gb)) {
    return Status::Error("max_map_memory_gb must be finite and > 0");
  }
  if (max_generated_frames == 0) return Status::Error("max_generated_frames must be ≥ 1");
  if (max_image_pixels == 0) return Status::Error("max_image_pixels must be ≥ 1");
  return Status::Ok();
}

Status CheckImageSizeLimit(long long width, long long height) {
  const long long limit = static_cast<long long>(Limits().max_image_pixels);
  if (width > 0 && height > 0 && width > limit / height) {
    // The product in floating point: two 32-bit PNG dimensions overflow any integer product.
    char pixels[32];
    std::snprintf(pixels, sizeof(pixels), "%.0f", static_cast<double>(width) * static_cast<double>(height));
    return Status::Error(std::to_string(width) + "x" + std::to_string(height) + " = " +
                         pixels + " pixels is above the limit " +
                         "max_image_pixels = " + std::to_string(limit) +
                         " (raise it with --limit max_image_pixels=N)");
  }
  return Status::Ok();
}

const ResourceLimits& CurrentResourceLimits() { return Limits(); }

void SetResourceLimits(const ResourceLimits& limits) {
  limits.Validate().WithContext("limits: ").ThrowIfError();
  Limits() = limits;
}

}  // namespace reefmap
