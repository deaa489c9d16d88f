#include "reefmap/eval/plot/canvas.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "reefmap/core/status.h"
#include "reefmap/datasets/io/tum_files.h"

namespace reefmap {
namespace fs = std::filesystem;

namespace {

constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
constexpr double kCapHeightPerEm = 0.716;  // Helvetica / DejaVu Sans capitals, per font size
constexpr int kShift = 4;                  // OpenCV sub-pixel bits
constexpr double kSubPixel = 1 << kShift;

double HersheyCapAtScaleOne() {
  static const double cap = [] {
    int baseline = 0;
    return static_cast<double>(cv::getTextSize("H", kFont, 1.0, 1, &baseline).height);
  }();
  return cap;
}

double HersheyScale(double size_px) { return CapHeightPx(size_px) / HersheyCapAtScaleOne(); }
int Thickness(bool bold) { return bold ? 2 : 1; }

// OpenCV's Hershey fonts are ASCII only: common symbols of axis labels are spelled out, any
// other non-ASCII character becomes '?'.
std::string AsciiForPng(const std::string& text) {
  static const std::pair<const char*, const char*> kSymbols[] = {
      {"µ", "u"},   {"±", "+/-"}, {"°", "deg"}, {"×", "x"},   {"τ", "tau"}, {"–", "-"},
      {"—", "-"},   {"²", "^2"},  {"³", "^3"},  {"≥", ">="},  {"≤", "<="},  {"↓", ""},
      {"↑", ""},    {"·", "*"},   {"σ", "sigma"}, {"Δ", "d"}, {"→", "->"},
  };
  std::string out;
  for (std::size_t i = 0; i < text.size();) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (c < 0x80) {
      out += text[i++];
      continue;
    }
    bool replaced = false;
    for (const auto& [utf8, ascii] : kSymbols) {
      const std::size_t n = std::char_traits<char>::length(utf8);
      if (text.compare(i, n, utf8) == 0) {
        out += ascii;
        i += n;
        replaced = true;
        break;
      }
    }
    if (replaced) continue;
    std::size_t n = 1;  // skip one whole UTF-8 sequence
    if ((c & 0xE0) == 0xC0) n = 2;
    else if ((c & 0xF0) == 0xE0) n = 3;
    else if ((c & 0xF8) == 0xF0) n = 4;
    out += '?';
    i += n;
  }
  return out;
}

std::string EscapeXml(const std::string& text) {
  std::string out;
  for (char ch : text) {
    switch (ch) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out += ch;
    }
  }
  return out;
}

// Shortest decimal text with at most 2 digits after the point.
std::string Num(double v) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.2f", v);
  std::string s = text;
  while (!s.empty() && s.back() == '0') s.pop_back();
  if (!s.empty() && s.back() == '.') s.pop_back();
  if (s == "-0") s = "0";
  return s;
}

std::string SvgColour(Rgb c) {
  return "rgb(" + std::to_string(c.r) + "," + std::to_string(c.g) + "," + std::to_string(c.b) + ")";
}

const char* SvgAnchor(TextAnchor a) {
  switch (a) {
    case TextAnchor::kStart: return "start";
    case TextAnchor::kMiddle: return "middle";
    case TextAnchor::kEnd: return "end";
  }
  return "start";
}

// Offset of the text start from the anchor along the reading direction.
double AlignOffset(TextAnchor a, double width) {
  switch (a) {
    case TextAnchor::kStart: return 0.0;
    case TextAnchor::kMiddle: return -0.5 * width;
    case TextAnchor::kEnd: return -width;
  }
  return 0.0;
}

void SvgItem(const CanvasPolyline& p, std::ostream& out) {
  out << "<polyline";
  if (!p.css_class.empty()) out << " class=\"" << EscapeXml(p.css_class) << "\"";
  out << " fill=\"none\" stroke=\"" << SvgColour(p.colour) << "\" stroke-width=\"" << Num(p.width_px)
      << "\" stroke-linejoin=\"round\" stroke-linecap=\"butt\"";
  if (p.dashed) out << " stroke-dasharray=\"8 5\"";
  out << " points=\"";
  for (std::size_t i = 0; i < p.points.size(); ++i) {
    out << (i ? " " : "") << Num(p.points[i].x) << "," << Num(p.points[i].y);
  }
  out << "\"/>\n";
}

void SvgItem(const CanvasRect& r, std::ostream& out) {
  out << "<rect x=\"" << Num(r.x) << "\" y=\"" << Num(r.y) << "\" width=\"" << Num(r.width)
      << "\" height=\"" << Num(r.height) << "\" fill=\"" << (r.filled ? SvgColour(r.fill) : "none")
      << "\"";
  if (r.filled && r.opacity < 1.0) out << " fill-opacity=\"" << Num(r.opacity) << "\"";
  if (r.stroked) {
    out << " stroke=\"" << SvgColour(r.stroke) << "\" stroke-width=\"" << Num(r.stroke_width_px) << "\"";
  }
  out << "/>\n";
}

void SvgItem(const CanvasCircle& c, std::ostream& out) {
  out << "<circle";
  if (!c.css_class.empty()) out << " class=\"" << EscapeXml(c.css_class) << "\"";
  out << " cx=\"" << Num(c.centre.x) << "\" cy=\"" << Num(c.centre.y) << "\" r=\"" << Num(c.radius_px)
      << "\" fill=\"" << SvgColour(c.fill) << "\"/>\n";
}

void SvgItem(const CanvasText& t, std::ostream& out) {
  // The baseline sits half a capital height below (horizontal) or right of (vertical) the anchor.
  const double half_cap = 0.5 * CapHeightPx(t.size_px);
  out << "<text x=\"" << Num(t.anchor.x) << "\" y=\"" << Num(t.anchor.y + half_cap)
      << "\" font-family=\"DejaVu Sans, Helvetica, Arial, sans-serif\" font-size=\"" << Num(t.size_px)
      << "\" fill=\"" << SvgColour(t.colour) << "\" text-anchor=\"" << SvgAnchor(t.align) << "\"";
  if (t.bold) out << " font-weight=\"bold\"";
  if (t.vertical) {
    out << " transform=\"rotate(-90 " << Num(t.anchor.x) << " " << Num(t.anchor.y) << ")\"";
  }
  out << ">" << EscapeXml(t.text) << "</text>\n";
}

cv::Scalar Bgr(Rgb c) { return cv::Scalar(c.b, c.g, c.r); }

// Canvas coordinates put pixel i on [i, i + 1]; OpenCV puts its centre at i.
cv::Point Fixed(Point2 p) {
  return cv::Point(static_cast<int>(std::lround((p.x - 0.5) * kSubPixel)),
                   static_cast<int>(std::lround((p.y - 0.5) * kSubPixel)));
}

// Splits a polyline into 8-on / 5-off dashes along its length.
std::vector<std::vector<Point2>> Dashes(const std::vector<Point2>& points) {
  constexpr double kOn = 8.0, kOff = 5.0;
  std::vector<std::vector<Point2>> out;
  std::vector<Point2> current;
  double phase = 0.0;  // position within the on+off period
  bool on = true;
  current.push_back(points.front());
  for (std::size_t i = 1; i < points.size(); ++i) {
    Point2 a = points[i - 1];
    const Point2 b = points[i];
    double remaining = std::hypot(b.x - a.x, b.y - a.y);
    while (remaining > 0.0) {
      const double left_in_phase = (on ? kOn : kOff) - phase;
      const double step = std::min(left_in_phase, remaining);
      const double t = step / remaining;
      a = {a.x + (b.x - a.x) * t, a.y + (b.y - a.y) * t};
      remaining -= step;
      phase += step;
      if (on) current.push_back(a);
      if (phase >= (on ? kOn : kOff) - 1e-9) {
        if (on) {
          out.push_back(std::move(current));
          current.clear();
        } else {
          current.push_back(a);
        }
        on = !on;
        phase = 0.0;
      }
    }
  }
  if (on && current.size() >= 2) out.push_back(std::move(current));
  return out;
}

void Paint(const CanvasPolyline& p, cv::Mat* image) {
  if (p.points.empty()) return;
  const int thickness = std::max(1, static_cast<int>(std::lround(p.width_px)));
  std::vector<std::vector<Point2>> pieces;
  if (p.dashed && p.points.size() >= 2) {
    pieces = Dashes(p.points);
  } else {
    pieces.push_back(p.points);
  }
  std::vector<std::vector<cv::Point>> contours;
  for (const auto& piece : pieces) {
    std::vector<cv::Point> c;
    for (const Point2& q : piece) c.push_back(Fixed(q));
    if (c.size() == 1) c.push_back(c.front());
    contours.push_back(std::move(c));
  }
  cv::polylines(*image, contours, false, Bgr(p.colour), thickness, cv::LINE_AA, kShift);
}

void Paint(const CanvasRect& r, cv::Mat* image) {
  const cv::Rect bounds(0, 0, image->cols, image->rows);
  if (r.filled) {
    // Pixels whose centres lie inside the rectangle.
    const int x0 = static_cast<int>(std::lround(r.x)), y0 = static_cast<int>(std::lround(r.y));
    const int x1 = static_cast<int>(std::lround(r.x + r.width));
    const int y1 = static_cast<int>(std::lround(r.y + r.height));
    const cv::Rect box = cv::Rect(x0, y0, x1 - x0, y1 - y0) & bounds;
    if (box.area() > 0) {
      cv::Mat roi = (*image)(box);
      if (r.opacity >= 1.0) {
        roi.setTo(Bgr(r.fill));
      } else {
        const cv::Mat fill(roi.size(), roi.type(), Bgr(r.fill));
        cv::addWeighted(fill, r.opacity, roi, 1.0 - r.opacity, 0.0, roi);
      }
    }
  }
  if (r.stroked) {
    const std::vector<Point2> outline = {{r.x, r.y},
                                         {r.x + r.width, r.y},
                                         {r.x + r.width, r.y + r.height},
                                         {r.x, r.y + r.height},
                                         {r.x, r.y}};
    CanvasPolyline p;
    p.points = outline;
    p.colour = r.stroke;
    p.width_px = r.stroke_width_px;
    Paint(p, image);
  }
}

void Paint(const CanvasCircle& c, cv::Mat* image) {
  cv::circle(*image, Fixed(c.centre), static_cast<int>(std::lround(c.radius_px * kSubPixel)),
             Bgr(c.fill), cv::FILLED, cv::LINE_AA, kShift);
}

void Paint(const CanvasText& t, cv::Mat* image) {
  const std::string text = AsciiForPng(t.text);
  if (text.empty()) return;
  const double scale = HersheyScale(t.size_px);
  const int thickness = Thickness(t.bold);
  int baseline = 0;
  const cv::Size size = cv::getTextSize(text, kFont, scale, thickness, &baseline);
  const double half_cap = 0.5 * CapHeightPx(t.size_px);
  const double start = AlignOffset(t.align, size.width);
  if (!t.vertical) {
    const cv::Point origin(static_cast<int>(std::lround(t.anchor.x + start - 0.5)),
                           static_cast<int>(std::lround(t.anchor.y + half_cap - 0.5)));
    cv::putText(*image, text, origin, kFont, scale, Bgr(t.colour), thickness, cv::LINE_AA);
    return;
  }
  // Vertical: draw into a mask, turn it counter-clockwise, blend the colour through it.
  const int pad = 2 + thickness;
  cv::Mat mask = cv::Mat::zeros(size.height + baseline + 2 * pad, size.width + 2 * pad, CV_8UC1);
  cv::putText(mask, text, cv::Point(pad, pad + size.height), kFont, scale, cv::Scalar(255), thickness,
              cv::LINE_AA);
  cv::Mat turned;
  cv::rotate(mask, turned, cv::ROTATE_90_COUNTERCLOCKWISE);
  // In `turned`, the baseline is column pad + size.height and the text starts at the bottom row
  // mask.cols − 1 − pad, running upwards.
  const int left = static_cast<int>(std::lround(t.anchor.x + half_cap - 0.5)) - (pad + size.height);
  const int start_row = static_cast<int>(std::lround(t.anchor.y - start - 0.5));
  const int top = start_row - (mask.cols - 1 - pad);
  const cv::Rect target = cv::Rect(left, top, turned.cols, turned.rows) &
                          cv::Rect(0, 0, image->cols, image->rows);
  for (int y = target.y; y < target.y + target.height; ++y) {
    for (int x = target.x; x < target.x + target.width; ++x) {
      const double a = turned.at<std::uint8_t>(y - top, x - left) / 255.0;
      if (a <= 0.0) continue;
      cv::Vec3b& px = image->at<cv::Vec3b>(y, x);
      const double colour[3] = {static_cast<double>(t.colour.b), static_cast<double>(t.colour.g),
                                static_cast<double>(t.colour.r)};
      for (int k = 0; k < 3; ++k) {
        px[k] = cv::saturate_cast<std::uint8_t>(px[k] * (1.0 - a) + colour[k] * a);
      }
    }
  }
}

}  // namespace

double CapHeightPx(double size_px) { return kCapHeightPerEm * size_px; }

double TextWidthPx(const std::string& text, double size_px, bool bold) {
  const std::string ascii = AsciiForPng(text);
  if (ascii.empty()) return 0.0;
  int baseline = 0;
  return cv::getTextSize(ascii, kFont, HersheyScale(size_px), Thickness(bold), &baseline).width;
}

std::string CanvasToSvg(const Canvas& canvas) {
  std::ostringstream out;
  out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << canvas.width_px << "\" height=\""
      << canvas.height_px << "\" viewBox=\"0 0 " << canvas.width_px << " " << canvas.height_px
      << "\">\n";
  out << "<rect x=\"0\" y=\"0\" width=\"" << canvas.width_px << "\" height=\"" << canvas.height_px
      << "\" fill=\"" << SvgColour(canvas.background) << "\"/>\n";
  for (const CanvasItem& item : canvas.items) {
    std::visit([&](const auto& x) { SvgItem(x, out); }, item);
  }
  out << "</svg>\n";
  return out.str();
}

void PaintCanvasOnto(const Canvas& canvas, cv::Mat* image_bgr) {
  for (const CanvasItem& item : canvas.items) {
    std::visit([&](const auto& x) { Paint(x, image_bgr); }, item);
  }
}

cv::Mat RasteriseCanvas(const Canvas& canvas) {
  cv::Mat image(canvas.height_px, canvas.width_px, CV_8UC3, Bgr(canvas.background));
  PaintCanvasOnto(canvas, &image);
  return image;
}

std::string FigureFormatOf(const fs::path& file) {
  std::string ext = file.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  if (ext != ".png" && ext != ".svg") {
    throw InputError(file.string() + ": unknown figure format '" + file.extension().string() +
                     "' (expected .png or .svg)");
  }
  return ext;
}

void WritePngAtomically(const cv::Mat& image, const fs::path& file) {
  if (FigureFormatOf(file) != ".png") {
    throw InputError(file.string() + ": expected a .png file name for an image");
  }
  std::vector<std::uint8_t> bytes;
  if (image.empty() || !cv::imencode(".png", image, bytes)) {
    throw InputError(file.string() + ": PNG encoding failed");
  }
  WriteFileAtomically(file, std::string(bytes.begin(), bytes.end()));
}

void WriteCanvas(const Canvas& canvas, const fs::path& file) {
  if (FigureFormatOf(file) == ".svg") {
    WriteFileAtomically(file, CanvasToSvg(canvas));
  } else {
    WritePngAtomically(RasteriseCanvas(canvas), file);
  }
}

}  // namespace reefmap
