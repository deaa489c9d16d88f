#pragma once
// A fault scarp like the Bishop (Owens Valley) test site: a rough plain that climbs about 20 m
// over a steep, meandering rock face, for multirotor terrain following (thesis ch. 2).

#include <cstdint>

#include "reefmap/core/status.h"
#include "reefmap/datasets/scenes/scene.h"

namespace reefmap {

struct FaultScarpOptions {
  double size_x_m = 80.0;        // extent across the scarp (x), centred at the origin
  double size_y_m = 40.0;        // extent along the scarp (y), centred at the origin
  double cell_m = 0.25;          // heightfield grid spacing
  double base_z_m = 0.0;         // height of the lower plain
  double climb_m = 20.0;         // height gained across the scarp
  double scarp_width_m = 10.0;   // horizontal width of the steep face
  double fault_meander_m = 3.0;  // lateral wander of the fault line along y
  double roughness_m = 0.4;      // amplitude of the fractal surface roughness
  double rock_slope_deg = 30.0;  // ground steeper than this is rock, the rest sand
  Status Validate() const;
};

Scene BuildFaultScarp(const FaultScarpOptions& options, std::uint64_t seed);

}  // namespace reefmap
