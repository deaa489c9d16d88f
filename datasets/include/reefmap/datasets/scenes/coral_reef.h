#pragma once
// A procedural coral reef: a multi-octave fractal heightfield with a reef-crest drop-off, sand and
// rock, and coral colonies of three classes (branching, mound, table).

#include <cstdint>

#include "reefmap/core/status.h"
#include "reefmap/datasets/scenes/scene.h"

namespace reefmap {

struct CoralReefOptions {
  double size_x_m = 40.0;             // extent along x, centred at the origin
  double size_y_m = 40.0;             // extent along y, centred at the origin
  double cell_m = 0.125;              // heightfield grid spacing (0.125 m → ~205k seabed triangles)
  double base_z_m = 0.0;              // mean height of the deep side of the reef
  double relief_amplitude_m = 1.2;    // amplitude of the fractal relief (metre-scale)
  double relief_wavelength_m = 16.0;  // wavelength of the coarsest relief octave
  int relief_octaves = 6;             // number of fBm octaves (each halves the wavelength)
  double drop_height_m = 3.0;         // height of the drop-off between reef flat and slope
  double drop_width_m = 0.8;          // horizontal width of the drop (smaller = steeper)
  double drop_meander_m = 4.0;        // lateral wander of the drop line along x
  double rock_slope_deg = 35.0;       // seabed steeper than this is rock
  double rock_fraction = 0.25;        // approximate share of gentle seabed covered by rock patches
  int branching_colonies = 60;        // branching corals (recursive branches)
  int mound_colonies = 60;            // massive mound corals (bumpy half-buried ellipsoids)
  int table_colonies = 15;            // table corals (a stalk carrying a flat disc)
  double colony_scale = 1.0;          // multiplies every colony's size
  double max_colony_slope_deg = 30.0;  // colonies only settle on gentler seabed
  Status Validate() const;
};

// Pure function of the options and the seed. Every coral colony has its own instance id (1…).
Scene BuildCoralReef(const CoralReefOptions& options, std::uint64_t seed);

}  // namespace reefmap
