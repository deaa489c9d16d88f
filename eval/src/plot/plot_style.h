#pragma once
// Sizes and colours shared by the line plot and the bar chart, so figures of one paper match.

#include <string>

#include "reefmap/eval/plot/canvas.h"
#include "reefmap/eval/plot/plot.h"

namespace reefmap::plot_style {

inline constexpr double kTickFont = 13.0;
inline constexpr double kLabelFont = 15.0;
inline constexpr double kTitleFont = 17.0;
inline constexpr double kLegendFont = 13.0;
inline constexpr double kTickLength = 5.0;
inline constexpr double kLegendRowPx = 21.0;
inline constexpr double kSeriesWidthPx = 2.0;
inline constexpr Rgb kText{30, 30, 30};
inline constexpr Rgb kAxis{70, 70, 70};
inline constexpr Rgb kGrid{228, 228, 228};
inline constexpr int kMinWidthPx = 200;
inline constexpr int kMinHeightPx = 150;

// Pixel edges land on half pixels so that 1-px axis and grid lines stay crisp.
inline double Crisp(double v) { return static_cast<double>(static_cast<long>(v)) + 0.5; }

// `text` shortened with "..." until it is at most `max_width_px` wide.
std::string Truncate(const std::string& text, double size_px, double max_width_px);

CanvasText Text(Point2 at, std::string text, double size_px, TextAnchor align,
                bool vertical = false, bool bold = false);
CanvasPolyline Line(Point2 a, Point2 b, Rgb colour, double width_px = 1.0,
                    const std::string& css_class = "");

// Horizontal grid lines, ticks and tick labels of the y axis (both chart kinds).
void DrawYAxisTicks(const PlotArea& area, const AxisMap& y, const AxisTicks& ticks, Canvas* canvas);

// Throws InputError (prefixed with `context`) when the laid-out plot area is under 20 px.
void CheckPlotAreaRoom(const PlotArea& area, int width_px, int height_px, const std::string& context);

}  // namespace reefmap::plot_style
