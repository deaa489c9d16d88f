#include "reefmap/core/surfel/surfel_fusion_options.h"

#include <array>
#include <cmath>
#include <utility>

namespace reefmap {
namespace {

constexpr std::array<std::pair<FusionWeight, const char*>, 2> kFusionWeightNames{{
    {FusionWeight::kInverseSquareDepth, "inverse_square_depth"},
    {FusionWeight::kUnit, "unit"},
}};
constexpr std::array<std::pair<FreeSpacePolicy, const char*>, 3> kFreeSpaceNames{{
    {FreeSpacePolicy::kRemove, "remove"},
    {FreeSpacePolicy::kDownWeight, "down_weight"},
    {FreeSpacePolicy::kIgnore, "ignore"},
}};

bool Positive(float v) { return std::isfinite(v) && v > 0.0f; }

}  // namespace

std::string ToString(FusionWeight weight) {
  for (const auto& [value, name] : kFusionWeightNames) {
    if (value == weight) return name;
  }
  return "unknown";
}

std::optional<FusionWeight> ParseFusionWeight(const std::string& name) {
  for (const auto& [value, n] : kFusionWeightNames) {
    if (name == n) return value;
  }
  return std::nullopt;
}

std::string ToString(FreeSpacePolicy policy) {
  for (const auto& [value, name] : kFreeSpaceNames) {
    if (value == policy) return name;
  }
  return "unknown";
}

std::optional<FreeSpacePolicy> ParseFreeSpacePolicy(const std::string& name) {
  for (const auto& [value, n] : kFreeSpaceNames) {
    if (name == n) return value;
  }
  return std::nullopt;
}

Status SurfelFusionOptions::Validate() const {
  if (!Positive(min_depth_m)) return Status::Error("min_depth_m must be > 0");
  if (!(std::isfinite(max_depth_m) && max_depth_m > min_depth_m)) {
    return Status::Error("max_depth_m must be finite and > min_depth_m");
  }
  if (!Positive(disparity_error_px)) return Status::Error("disparity_error_px must be > 0");
  if (!Positive(baseline_m)) return Status::Error("baseline_m must be > 0");
  if (!(std::isfinite(min_depth_tolerance_m) && min_depth_tolerance_m >= 0.0f)) {
    return Status::Error("min_depth_tolerance_m must be >= 0");
  }
  if (!(max_normal_angle_deg > 0.0f && max_normal_angle_deg <= 180.0f)) {
    return Status::Error("max_normal_angle_deg must be in (0, 180]");
  }
  if (!(free_space_tolerance_factor >= 1.0f && std::isfinite(free_space_tolerance_factor))) {
    return Status::Error("free_space_tolerance_factor must be >= 1");
  }
  if (!(free_space_down_weight_factor > 0.0f && free_space_down_weight_factor < 1.0f)) {
    return Status::Error("free_space_down_weight_factor must be in (0, 1)");
  }
  return Status::Ok();
}

}  // namespace reefmap
