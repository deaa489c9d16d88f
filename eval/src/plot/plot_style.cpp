#include "plot/plot_style.h"

#include "reefmap/core/status.h"

namespace reefmap::plot_style {

std::string Truncate(const std::string& text, double size_px, double max_width_px) {
  if (TextWidthPx(text, size_px) <= max_width_px) return text;
  std::string s = text;
  while (!s.empty() && TextWidthPx(s + "...", size_px) > max_width_px) {
    // One whole UTF-8 character: its continuation bytes, then its lead byte.
    unsigned char c = 0;
    do {
      c = static_cast<unsigned char>(s.back());
      s.pop_back();
    } while (!s.empty() && (c & 0xC0) == 0x80);
  }
  return s + "...";
}

CanvasText Text(Point2 at, std::string text, double size_px, TextAnchor align, bool vertical,
                bool bold) {
  CanvasText t;
  t.anchor = at;
  t.text = std::move(text);
  t.size_px = size_px;
  t.colour = kText;
  t.align = align;
  t.vertical = vertical;
  t.bold = bold;
  return t;
}

CanvasPolyline Line(Point2 a, Point2 b, Rgb colour, double width_px, const std::string& css_class) {
  CanvasPolyline p;
  p.points = {a, b};
  p.colour = colour;
  p.width_px = width_px;
  p.css_class = css_class;
  return p;
}

void DrawYAxisTicks(const PlotArea& area, const AxisMap& y, const AxisTicks& ticks, Canvas* canvas) {
  for (double v : ticks.values) {
    const double py = y.ToPixel(v);
    canvas->items.push_back(Line({area.left, py}, {area.right, py}, kGrid, 1.0, "grid"));
    canvas->items.push_back(Line({area.left - kTickLength, py}, {area.left, py}, kAxis, 1.0, "tick"));
    canvas->items.push_back(Text({area.left - kTickLength - 4.0, py}, FormatTick(v, ticks.decimals),
                                 kTickFont, TextAnchor::kEnd));
  }
}

void CheckPlotAreaRoom(const PlotArea& area, int width_px, int height_px, const std::string& context) {
  if (area.right - area.left < 20.0 || area.bottom - area.top < 20.0) {
    throw InputError(context + ": figure of " + std::to_string(width_px) + "x" +
                     std::to_string(height_px) + " px leaves no room for the plot area");
  }
}

}  // namespace reefmap::plot_style
