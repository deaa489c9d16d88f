#pragma once
// A map of values on a regular grid seen from above (e.g. an elevation map, thesis Fig. 3.5):
// each cell a square in the turbo colour map between the finite minimum and maximum, unknown
// cells left white, a colour bar with its ticks and unit right of the plot, and line series
// (a robot path, the grid's outline) drawn over it with the line plot's axes, ticks and legend.
// Written as PNG or SVG by the extension, like the other plots.

#include <filesystem>
#include <string>
#include <vector>

#include "reefmap/eval/plot/plot.h"

namespace reefmap {

struct HeatMapPlot {
  LinePlot frame;               // title, axis labels, size and the series drawn over the cells
  std::string value_label;      // the colour bar's label with its unit, e.g. "z [m]"
  int cols = 0, rows = 0;       // grid size
  double x_min = 0.0, y_min = 0.0;  // lower-left corner of cell (0, 0), data units
  double cell_size = 1.0;       // cell edge, data units
  std::vector<double> values;   // rows × cols, row-major, row 0 at y_min; NaN = unknown
};

// The colour of `t` ∈ [0, 1] (clamped) in the turbo colour map, as OpenCV draws it.
Rgb TurboColour(double t);

// Throws InputError (naming `context`, e.g. the file) for a grid whose size does not match its
// values, a non-positive cell size or no finite value.
Canvas DrawHeatMap(const HeatMapPlot& plot, const std::string& context = "heat map");
void WriteHeatMap(const HeatMapPlot& plot, const std::filesystem::path& file);

}  // namespace reefmap
