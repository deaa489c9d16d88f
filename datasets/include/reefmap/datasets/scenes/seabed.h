#pragma once
// The thesis' simple terrains (§3.6): a flat seabed and a sinusoidal seabed, both sand.

#include <cstdint>

#include "reefmap/core/status.h"
#include "reefmap/datasets/scenes/scene.h"

namespace reefmap {

struct FlatSeabedOptions {
  double size_x_m = 40.0;   // extent along x, centred at the origin
  double size_y_m = 40.0;   // extent along y, centred at the origin
  double depth_z_m = 0.0;   // height of the seabed plane (world z)
  double cell_m = 0.5;      // triangle grid spacing (finer grids give finer "seen" statistics)
  Status Validate() const;
};

// z = depth_z_m + amplitude_m · sin(2π x / wavelength_m) · cos(2π y / wavelength_m).
struct SinusoidalSeabedOptions {
  double size_x_m = 40.0;      // extent along x, centred at the origin
  double size_y_m = 40.0;      // extent along y, centred at the origin
  double depth_z_m = 0.0;      // mean height of the seabed (world z)
  double amplitude_m = 1.0;    // peak height above the mean
  double wavelength_m = 10.0;  // period of the sine along x and y
  double cell_m = 0.2;         // triangle grid spacing; ≤ wavelength_m / 8 to resolve the sine
  Status Validate() const;
};

// The seed varies only the sand colour.
Scene BuildFlatSeabed(const FlatSeabedOptions& options, std::uint64_t seed);
Scene BuildSinusoidalSeabed(const SinusoidalSeabedOptions& options, std::uint64_t seed);

}  // namespace reefmap
