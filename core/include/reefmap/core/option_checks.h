#pragma once
// Field checks shared by every Options::Validate().
//
// Each check names the field and the value it got; a Validate() lists its checks in order and
// returns the first failure:
//
//   REEFMAP_RETURN_IF_ERROR(Positive(max_range_m, "max_range_m"));
//   REEFMAP_RETURN_IF_ERROR(camera.Validate().WithContext("camera."));
//
// Nested Options are reported with the "field." prefix of their member (WithContext), so a
// message names the full path of the offending field, e.g. "fusion.min_depth_m must be …".

#include <cmath>
#include <string>

#include "reefmap/core/status.h"

namespace reefmap {

// value is finite and > 0.
inline Status Positive(double value, const char* field) {
  if (std::isfinite(value) && value > 0.0) return Status::Ok();
  return Status::Error(std::string(field) + " must be finite and > 0 (got " +
                       std::to_string(value) + ")");
}

// value is finite and >= 0.
inline Status NonNegative(double value, const char* field) {
  if (std::isfinite(value) && value >= 0.0) return Status::Ok();
  return Status::Error(std::string(field) + " must be finite and >= 0 (got " +
                       std::to_string(value) + ")");
}

// value is finite.
inline Status Finite(double value, const char* field) {
  if (std::isfinite(value)) return Status::Ok();
  return Status::Error(std::string(field) + " must be finite");
}

}  // namespace reefmap
