#pragma once
// A figure as a list of drawing primitives in pixel coordinates (origin at the top-left corner,
// y down), written either as SVG text or rasterised with OpenCV. Both back ends read the same
// list, so a PNG and an SVG of one figure show the same thing; text is laid out with one set of
// metrics (OpenCV's Hershey simplex font), which the SVG's sans-serif font does not exceed.

#include <filesystem>
#include <string>
#include <variant>
#include <vector>

#include <opencv2/core.hpp>

#include "reefmap/eval/plot/palette.h"

namespace reefmap {

struct Point2 {
  double x = 0.0, y = 0.0;
};

enum class TextAnchor { kStart, kMiddle, kEnd };

struct CanvasPolyline {
  std::vector<Point2> points;
  Rgb colour;
  double width_px = 1.0;
  bool dashed = false;      // 8 px on, 5 px off
  std::string css_class;    // SVG class attribute (e.g. "series"); ignored in PNG
};

struct CanvasRect {
  double x = 0.0, y = 0.0, width = 0.0, height = 0.0;
  bool filled = true;
  Rgb fill{255, 255, 255};
  bool stroked = false;
  Rgb stroke;
  double stroke_width_px = 1.0;
  double opacity = 1.0;     // of the fill
};

struct CanvasCircle {
  Point2 centre;
  double radius_px = 3.0;
  Rgb fill;
  std::string css_class;
};

// Horizontal text has the vertical middle of its capital letters at anchor.y; vertical text
// (turned 90° counter-clockwise, read bottom to top) has that middle at anchor.x, and `align`
// applies along the reading direction.
struct CanvasText {
  Point2 anchor;
  std::string text;         // UTF-8; the PNG shows a few common symbols in ASCII (µ → u, …)
  double size_px = 14.0;    // font size (em), as CSS font-size
  Rgb colour;
  TextAnchor align = TextAnchor::kStart;
  bool vertical = false;
  bool bold = false;
};

using CanvasItem = std::variant<CanvasPolyline, CanvasRect, CanvasCircle, CanvasText>;

struct Canvas {
  int width_px = 900;
  int height_px = 500;
  Rgb background{255, 255, 255};
  std::vector<CanvasItem> items;  // painted in order
};

// Text metrics shared by layout and both back ends.
double TextWidthPx(const std::string& text, double size_px, bool bold = false);
double CapHeightPx(double size_px);  // height of a capital letter

// The SVG document of `canvas`.
std::string CanvasToSvg(const Canvas& canvas);

// Paints `canvas` into a new 8-bit BGR image of its size.
cv::Mat RasteriseCanvas(const Canvas& canvas);
// Paints the items of `canvas` (not its background) over `image_bgr` (CV_8UC3).
void PaintCanvasOnto(const Canvas& canvas, cv::Mat* image_bgr);

// Lower-case extension of `file` if it is ".png" or ".svg"; otherwise throws InputError naming
// the file.
std::string FigureFormatOf(const std::filesystem::path& file);

// Writes `canvas` as PNG or SVG by the extension of `file`, through a temporary file and a
// rename; throws InputError naming the file for an unknown extension or a failed write.
void WriteCanvas(const Canvas& canvas, const std::filesystem::path& file);

// Writes an image as PNG atomically (temporary file and rename); throws InputError naming the
// file when `file` does not end in .png or the write fails.
void WritePngAtomically(const cv::Mat& image, const std::filesystem::path& file);

}  // namespace reefmap
