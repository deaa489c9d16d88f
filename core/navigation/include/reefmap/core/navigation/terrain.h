#pragma once
// Terrain description shared by the navigation modules.
//
// World frame convention for all of core/navigation: z up (the thesis' chapter 3 and eq. 2.2
// use a z-up inertial frame; depths below the surface are negative z). A terrain is a height
// field z = h(x, y) in metres; NaN means "no terrain here" and is reported as an error by the
// mission runner.

#include <functional>

namespace reefmap {

// Terrain surface height z (metres, world frame, z up) at world (x, y); NaN where undefined.
using TerrainHeightFn = std::function<double(double x_m, double y_m)>;

}  // namespace reefmap
