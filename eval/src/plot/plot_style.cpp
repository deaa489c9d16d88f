#include "plot/plot_style.h"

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

}  // namespace reefmap::plot_style
