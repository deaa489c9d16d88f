#pragma once
// Field checks shared by the scene Options::Validate implementations (private to datasets).

#include <cmath>
#include <string>

#include "reefmap/core/status.h"

namespace reefmap::scene_checks {

inline Status Positive(double value, const char* field) {
  if (std::isfinite(value) && value > 0.0) return Status::Ok();
  return Status::Error(std::string(field) + " must be finite and > 0 (got " +
                       std::to_string(value) + ")");
}

inline Status NonNegative(double value, const char* field) {
  if (std::isfinite(value) && value >= 0.0) return Status::Ok();
  return Status::Error(std::string(field) + " must be finite and >= 0 (got " +
                       std::to_string(value) + ")");
}

inline Status Finite(double value, const char* field) {
  if (std::isfinite(value)) return Status::Ok();
  return Status::Error(std::string(field) + " must be finite");
}

// Rejects grids that would need more than `max_cells` cells (a typo such as cell_m: 0.0001).
inline Status GridSize(double size_x, double size_y, double cell, const char* field) {
  const double cells = (size_x / cell) * (size_y / cell);
  if (cells <= 2.5e7) return Status::Ok();
  return Status::Error(std::string(field) + " is too small for the scene size (" +
                       std::to_string(cells) + " cells; at most 2.5e7)");
}

}  // namespace reefmap::scene_checks

// Returns the first failing check.
#define REEFMAP_RETURN_IF_ERROR(expr)  \
  do {                                 \
    ::reefmap::Status _st = (expr);    \
    if (!_st.ok()) return _st;         \
  } while (0)
