#pragma once
// Field checks of the scene Options::Validate implementations (private to datasets): the shared
// ones (Positive, NonNegative, Finite, REEFMAP_RETURN_IF_ERROR) and the grid-size limit.

#include <string>

#include "reefmap/core/option_checks.h"

namespace reefmap::scene_checks {

// Rejects grids that would need more than 2.5e7 cells (a typo such as cell_m: 0.0001).
inline Status GridSize(double size_x, double size_y, double cell, const char* field) {
  const double cells = (size_x / cell) * (size_y / cell);
  if (cells <= 2.5e7) return Status::Ok();
  return Status::Error(std::string(field) + " is too small for the scene size (" +
                       std::to_string(cells) + " cells; at most 2.5e7)");
}

}  // namespace reefmap::scene_checks
