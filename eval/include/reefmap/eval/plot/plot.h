#pragma once
// Line plots and grouped bar charts for papers, written as PNG (OpenCV) or SVG (plain text)
// by the file extension. Axes get nice ticks (1-2-5 steps), grid lines and labels; series take
// the colour-blind-safe Okabe–Ito colours in order (dashed lines after the first eight); the
// legend sits right of the plot area, so it never hides data.

#include <filesystem>
#include <string>
#include <vector>

#include "reefmap/eval/plot/canvas.h"
#include "reefmap/eval/plot/ticks.h"

namespace reefmap {

struct PlotSeries {
  std::string label;              // legend entry ("" = not in the legend)
  std::vector<double> x, y;       // same length; NaN values break the line
  bool markers = false;           // false: polyline, true: point markers only
  bool dots = false;              // polyline with a dot at every point (markers = false only)
};

struct LinePlot {
  std::string title, x_label, y_label;   // labels carry units, e.g. "time [s]"
  std::vector<PlotSeries> series;
  bool equal_axes = false;               // same metres per pixel on x and y (trajectory plots)
  int width_px = 900, height_px = 500;
  bool y_from_zero = false;              // the y axis includes 0 (runtimes, errors)
};

// Writes .png (OpenCV imwrite) or .svg (plain text) chosen by the file extension; atomic
// (temp file + rename); throws InputError naming the file for an unknown extension, mismatched
// x/y lengths, or no finite data.
void WriteLinePlot(const LinePlot& plot, const std::filesystem::path& file);

struct BarGroup {
  std::string label;            // legend entry (e.g. a method)
  std::vector<double> values;   // one per category; NaN = no bar
  std::vector<double> errors;   // empty, or one per category: ± error bar (NaN or 0 = none)
};

struct BarChart {
  std::string title, y_label;            // the y label carries the unit, e.g. "IoU [%]"
  std::vector<std::string> categories;   // x axis (e.g. classes)
  std::vector<BarGroup> groups;          // one bar per category and group, side by side
  int width_px = 900, height_px = 500;
};

// Same rules as WriteLinePlot: PNG or SVG by extension, atomic; throws InputError naming the file
// for an unknown extension, no categories or groups, values/errors of the wrong length, negative
// errors, or no finite value.
void WriteBarChart(const BarChart& chart, const std::filesystem::path& file);

// --- Layout, exposed for tests and for callers that compose figures. ---

// Maps data values to pixels: data_min → px_min, data_max → px_max (px_min > px_max for y).
struct AxisMap {
  double data_min = 0.0, data_max = 1.0;
  double px_min = 0.0, px_max = 1.0;
  double ToPixel(double value) const {
    return px_min + (value - data_min) / (data_max - data_min) * (px_max - px_min);
  }
};

struct PlotArea {
  double left = 0.0, top = 0.0, right = 0.0, bottom = 0.0;  // pixel edges of the axes box
};

struct LinePlotLayout {
  PlotArea area;
  AxisMap x, y;
  AxisTicks x_ticks, y_ticks;
};

// Validates `plot` (messages start with `context`, e.g. the file name) and lays it out.
LinePlotLayout LayOutLinePlot(const LinePlot& plot, const std::string& context = "line plot");
Canvas DrawLinePlot(const LinePlot& plot, const std::string& context = "line plot");

struct BarChartLayout {
  PlotArea area;
  AxisMap y;
  AxisTicks y_ticks;
  double slot_width_px = 0.0;  // width of one category
  double bar_width_px = 0.0;
  bool vertical_category_labels = false;  // labels too wide for their slot are turned 90°
};

BarChartLayout LayOutBarChart(const BarChart& chart, const std::string& context = "bar chart");
Canvas DrawBarChart(const BarChart& chart, const std::string& context = "bar chart");

}  // namespace reefmap
