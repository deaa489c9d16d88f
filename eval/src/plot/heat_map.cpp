#include "reefmap/eval/plot/heat_map.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include <opencv2/imgproc.hpp>

#include "plot/plot_style.h"
#include "reefmap/core/status.h"

namespace reefmap {

using namespace plot_style;

Rgb TurboColour(double t) {
  static const cv::Mat lut = [] {
    cv::Mat ramp(1, 256, CV_8UC1);
    for (int i = 0; i < 256; ++i) ramp.at<std::uint8_t>(0, i) = static_cast<std::uint8_t>(i);
    cv::Mat bgr;
    cv::applyColorMap(ramp, bgr, cv::COLORMAP_TURBO);
    return bgr;
  }();
  const int i = static_cast<int>(std::lround(std::clamp(std::isfinite(t) ? t : 0.0, 0.0, 1.0) * 255.0));
  const cv::Vec3b c = lut.at<cv::Vec3b>(0, i);
  return Rgb{c[2], c[1], c[0]};
}

Canvas DrawHeatMap(const HeatMapPlot& plot, const std::string& context) {
  if (plot.cols <= 0 || plot.rows <= 0 ||
      plot.values.size() != static_cast<std::size_t>(plot.cols) * plot.rows) {
    throw InputError(context + ": a " + std::to_string(plot.cols) + "x" + std::to_string(plot.rows) +
                     " grid needs that many values, got " + std::to_string(plot.values.size()));
  }
  if (!(plot.cell_size > 0.0) || !std::isfinite(plot.x_min) || !std::isfinite(plot.y_min)) {
    throw InputError(context + ": the grid needs a finite corner and a positive cell size");
  }
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (double v : plot.values) {
    if (!std::isfinite(v)) continue;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  if (!(lo <= hi)) throw InputError(context + ": no finite value in the grid");

  // The grid's outline is a series, so the axes cover the whole grid and show its extent.
  LinePlot frame = plot.frame;
  frame.equal_axes = true;
  const double x1 = plot.x_min + plot.cols * plot.cell_size, y1 = plot.y_min + plot.rows * plot.cell_size;
  PlotSeries outline;
  outline.label = "map window";
  outline.x = {plot.x_min, x1, x1, plot.x_min, plot.x_min};
  outline.y = {plot.y_min, plot.y_min, y1, y1, plot.y_min};
  frame.series.insert(frame.series.begin(), outline);
  // The colour bar goes under the legend, in the room the outline's legend entry makes.
  const LinePlotLayout L = LayOutLinePlot(frame, context);
  Canvas line = DrawLinePlot(frame, context);

  Canvas c;
  c.width_px = line.width_px;
  c.height_px = line.height_px;
  const double span = std::max(hi - lo, 1e-12);
  const double px = std::abs(L.x.ToPixel(plot.cell_size) - L.x.ToPixel(0.0));
  const double py = std::abs(L.y.ToPixel(plot.cell_size) - L.y.ToPixel(0.0));
  for (int row = 0; row < plot.rows; ++row) {
    for (int col = 0; col < plot.cols; ++col) {
      const double v = plot.values[static_cast<std::size_t>(row) * plot.cols + col];
      if (!std::isfinite(v)) continue;
      CanvasRect r;
      r.x = L.x.ToPixel(plot.x_min + col * plot.cell_size);
      r.y = L.y.ToPixel(plot.y_min + (row + 1) * plot.cell_size);
      r.width = px + 0.5;  // overlap by half a pixel: no hairline gaps in the PNG
      r.height = py + 0.5;
      r.fill = TurboColour((v - lo) / span);
      c.items.push_back(r);
    }
  }
  c.items.insert(c.items.end(), line.items.begin(), line.items.end());

  // Colour bar below the legend (one row per labelled series).
  std::size_t legend_rows = 0;
  for (const PlotSeries& s : frame.series) legend_rows += !s.label.empty();
  const double bar_x = L.area.right + 22.0, bar_w = 18.0;
  const double bar_top = L.area.top + 8.0 + kLegendRowPx * legend_rows + 16.0 + CapHeightPx(kLegendFont);
  const double bar_bottom = L.area.bottom;
  if (bar_bottom - bar_top > 40.0) {
    const int steps = 64;
    const double h = (bar_bottom - bar_top) / steps;
    for (int k = 0; k < steps; ++k) {
      CanvasRect r;
      r.x = bar_x;
      r.y = bar_bottom - (k + 1) * h;
      r.width = bar_w;
      r.height = h + 0.5;
      r.fill = TurboColour((k + 0.5) / steps);
      c.items.push_back(r);
    }
    CanvasRect box;
    box.x = bar_x;
    box.y = bar_top;
    box.width = bar_w;
    box.height = bar_bottom - bar_top;
    box.filled = false;
    box.stroked = true;
    box.stroke = kAxis;
    c.items.push_back(box);
    c.items.push_back(Text({bar_x, bar_top - 10.0}, plot.value_label, kLegendFont, TextAnchor::kStart));
    const AxisTicks ticks = TicksWithin(lo, hi, 4);
    for (double v : ticks.values) {
      const double y = bar_bottom - (v - lo) / span * (bar_bottom - bar_top);
      c.items.push_back(Line({bar_x + bar_w, y}, {bar_x + bar_w + kTickLength, y}, kAxis));
      c.items.push_back(Text({bar_x + bar_w + kTickLength + 3.0, y}, FormatTick(v, ticks.decimals),
                             kTickFont, TextAnchor::kStart));
    }
  }
  return c;
}

void WriteHeatMap(const HeatMapPlot& plot, const std::filesystem::path& file) {
  FigureFormatOf(file);
  WriteCanvas(DrawHeatMap(plot, file.string()), file);
}

}  // namespace reefmap
