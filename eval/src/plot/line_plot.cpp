#include <algorithm>
#include <cmath>
#include <limits>

#include "plot/plot_style.h"
#include "reefmap/core/status.h"
#include "reefmap/eval/plot/plot.h"

namespace reefmap {
namespace {

using namespace plot_style;

struct DataRange {
  double x_min = std::numeric_limits<double>::infinity();
  double x_max = -std::numeric_limits<double>::infinity();
  double y_min = std::numeric_limits<double>::infinity();
  double y_max = -std::numeric_limits<double>::infinity();
  bool any = false;
};

bool Finite(double x, double y) { return std::isfinite(x) && std::isfinite(y); }

std::string SeriesName(const PlotSeries& s, std::size_t index) {
  return "series " + std::to_string(index) + (s.label.empty() ? "" : " '" + s.label + "'");
}

DataRange Validate(const LinePlot& plot, const std::string& context) {
  if (plot.width_px < kMinWidthPx || plot.height_px < kMinHeightPx) {
    throw InputError(context + ": figure size " + std::to_string(plot.width_px) + "x" +
                     std::to_string(plot.height_px) + " px is below the minimum " +
                     std::to_string(kMinWidthPx) + "x" + std::to_string(kMinHeightPx));
  }
  DataRange r;
  for (std::size_t i = 0; i < plot.series.size(); ++i) {
    const PlotSeries& s = plot.series[i];
    if (s.x.size() != s.y.size()) {
      throw InputError(context + ": " + SeriesName(s, i) + " has " + std::to_string(s.x.size()) +
                       " x values but " + std::to_string(s.y.size()) + " y values");
    }
    for (std::size_t k = 0; k < s.x.size(); ++k) {
      if (!Finite(s.x[k], s.y[k])) continue;
      r.any = true;
      r.x_min = std::min(r.x_min, s.x[k]);
      r.x_max = std::max(r.x_max, s.x[k]);
      r.y_min = std::min(r.y_min, s.y[k]);
      r.y_max = std::max(r.y_max, s.y[k]);
    }
  }
  if (!r.any) throw InputError(context + ": no finite data to plot");
  if (plot.y_from_zero) {
    r.y_min = std::min(r.y_min, 0.0);
    r.y_max = std::max(r.y_max, 0.0);
  }
  return r;
}

std::vector<std::string> LegendLabels(const LinePlot& plot) {
  std::vector<std::string> labels;
  for (const PlotSeries& s : plot.series) {
    if (!s.label.empty()) labels.push_back(Truncate(s.label, kLegendFont, 0.3 * plot.width_px));
  }
  return labels;
}

constexpr double kLegendSamplePx = 28.0;

double LegendWidth(const std::vector<std::string>& labels) {
  double w = 0.0;
  for (const std::string& l : labels) w = std::max(w, TextWidthPx(l, kLegendFont));
  return labels.empty() ? 0.0 : 14.0 + kLegendSamplePx + 8.0 + w;
}

double MaxTickLabelWidth(const AxisTicks& t) {
  double w = 0.0;
  for (double v : t.values) w = std::max(w, TextWidthPx(FormatTick(v, t.decimals), kTickFont));
  return w;
}

int TargetIntervals(double pixels, double spacing_px) {
  return std::clamp(static_cast<int>(pixels / spacing_px), 2, 10);
}

}  // namespace

LinePlotLayout LayOutLinePlot(const LinePlot& plot, const std::string& context) {
  const DataRange r = Validate(plot, context);
  LinePlotLayout L;
  const double top = plot.title.empty() ? 16.0 : 22.0 + CapHeightPx(kTitleFont) + 8.0;
  const double bottom_margin = 8.0 + kTickLength + CapHeightPx(kTickFont) +
                               (plot.x_label.empty() ? 10.0 : 14.0 + CapHeightPx(kLabelFont) + 12.0);
  const double legend = LegendWidth(LegendLabels(plot));
  const double right_margin = 16.0 + legend;
  const double bottom = plot.height_px - bottom_margin;
  const double height = bottom - top;

  // y first: its tick labels decide the left margin, which decides the width available to x.
  L.y_ticks = NiceTicks(r.y_min, r.y_max, TargetIntervals(height, 55.0));
  const double y_label_room = plot.y_label.empty() ? 0.0 : CapHeightPx(kLabelFont) + 14.0;
  double left = 10.0 + y_label_room + MaxTickLabelWidth(L.y_ticks) + 4.0 + kTickLength;
  double right = plot.width_px - right_margin;
  L.x_ticks = NiceTicks(r.x_min, r.x_max, TargetIntervals(right - left, 90.0));

  if (plot.equal_axes) {
    // Same data units per pixel on both axes: the range with pixels to spare is widened. The
    // second pass uses the left margin that the first pass's y tick labels need.
    const double x_span = std::max(r.x_max - r.x_min, 1e-9), y_span = std::max(r.y_max - r.y_min, 1e-9);
    const double x_mid = 0.5 * (r.x_min + r.x_max), y_mid = 0.5 * (r.y_min + r.y_max);
    for (int pass = 0; pass < 2; ++pass) {
      const double w = right - left, h = height;
      const double scale = std::min(w / x_span, h / y_span) / 1.05;  // pixels per unit, 5 % margin
      L.x_ticks = TicksWithin(x_mid - 0.5 * w / scale, x_mid + 0.5 * w / scale, TargetIntervals(w, 90.0));
      L.y_ticks = TicksWithin(y_mid - 0.5 * h / scale, y_mid + 0.5 * h / scale, TargetIntervals(h, 55.0));
      if (pass == 0) left = 10.0 + y_label_room + MaxTickLabelWidth(L.y_ticks) + 4.0 + kTickLength;
    }
  }

  L.area = {Crisp(left), Crisp(top), Crisp(right), Crisp(bottom)};
  L.x = {L.x_ticks.min, L.x_ticks.max, L.area.left, L.area.right};
  L.y = {L.y_ticks.min, L.y_ticks.max, L.area.bottom, L.area.top};
  CheckPlotAreaRoom(L.area, plot.width_px, plot.height_px, context);
  return L;
}

Canvas DrawLinePlot(const LinePlot& plot, const std::string& context) {
  const LinePlotLayout L = LayOutLinePlot(plot, context);
  const PlotArea& a = L.area;
  Canvas c;
  c.width_px = plot.width_px;
  c.height_px = plot.height_px;

  for (double v : L.x_ticks.values) {
    const double x = L.x.ToPixel(v);
    c.items.push_back(Line({x, a.top}, {x, a.bottom}, kGrid, 1.0, "grid"));
    c.items.push_back(Line({x, a.bottom}, {x, a.bottom + kTickLength}, kAxis, 1.0, "tick"));
    c.items.push_back(Text({x, a.bottom + kTickLength + 4.0 + 0.5 * CapHeightPx(kTickFont)},
                           FormatTick(v, L.x_ticks.decimals), kTickFont, TextAnchor::kMiddle));
  }
  DrawYAxisTicks(a, L.y, L.y_ticks, &c);

  std::size_t legend_row = 0;
  const double legend_x = a.right + 14.0;
  const std::vector<std::string> legend_labels = LegendLabels(plot);
  for (std::size_t i = 0; i < plot.series.size(); ++i) {
    const PlotSeries& s = plot.series[i];
    const Rgb colour = SeriesColour(i);
    const bool dashed = (i / SeriesPalette().size()) % 2 == 1;
    if (s.markers) {
      for (std::size_t k = 0; k < s.x.size(); ++k) {
        if (!Finite(s.x[k], s.y[k])) continue;
        c.items.push_back(CanvasCircle{{L.x.ToPixel(s.x[k]), L.y.ToPixel(s.y[k])}, 3.5, colour, "series-marker"});
      }
    } else {
      // Each run of finite points is one polyline; a lone point between gaps is a dot.
      std::vector<Point2> run;
      const auto flush = [&] {
        if (run.size() == 1) {
          c.items.push_back(CanvasCircle{run.front(), kSeriesWidthPx, colour, "series-point"});
        } else if (run.size() >= 2) {
          CanvasPolyline p;
          p.points = run;
          p.colour = colour;
          p.width_px = kSeriesWidthPx;
          p.dashed = dashed;
          p.css_class = "series";
          c.items.push_back(std::move(p));
        }
        run.clear();
      };
      for (std::size_t k = 0; k < s.x.size(); ++k) {
        if (Finite(s.x[k], s.y[k])) {
          run.push_back({L.x.ToPixel(s.x[k]), L.y.ToPixel(s.y[k])});
        } else {
          flush();
        }
      }
      flush();
      if (s.dots) {
        for (std::size_t k = 0; k < s.x.size(); ++k) {
          if (!Finite(s.x[k], s.y[k])) continue;
          c.items.push_back(CanvasCircle{{L.x.ToPixel(s.x[k]), L.y.ToPixel(s.y[k])}, 3.5, colour, "series-dot"});
        }
      }
    }
    if (!s.label.empty()) {
      const double y = a.top + 8.0 + kLegendRowPx * static_cast<double>(legend_row);
      if (s.markers) {
        c.items.push_back(CanvasCircle{{legend_x + 0.5 * kLegendSamplePx, y}, 3.5, colour, "legend"});
      } else {
        CanvasPolyline p = Line({legend_x, y}, {legend_x + kLegendSamplePx, y}, colour, kSeriesWidthPx, "legend");
        p.dashed = dashed;
        c.items.push_back(std::move(p));
      }
      c.items.push_back(Text({legend_x + kLegendSamplePx + 8.0, y}, legend_labels[legend_row],
                             kLegendFont, TextAnchor::kStart));
      ++legend_row;
    }
  }

  CanvasRect box;
  box.x = a.left;
  box.y = a.top;
  box.width = a.right - a.left;
  box.height = a.bottom - a.top;
  box.filled = false;
  box.stroked = true;
  box.stroke = kAxis;
  c.items.push_back(box);

  const double centre_x = 0.5 * (a.left + a.right);
  if (!plot.title.empty()) {
    c.items.push_back(Text({centre_x, 16.0 + 0.5 * CapHeightPx(kTitleFont)},
                           Truncate(plot.title, kTitleFont, plot.width_px - 20.0), kTitleFont,
                           TextAnchor::kMiddle, false, true));
  }
  if (!plot.x_label.empty()) {
    const double y = a.bottom + kTickLength + 4.0 + CapHeightPx(kTickFont) + 14.0 +
                     0.5 * CapHeightPx(kLabelFont);
    c.items.push_back(Text({centre_x, y}, plot.x_label, kLabelFont, TextAnchor::kMiddle));
  }
  if (!plot.y_label.empty()) {
    c.items.push_back(Text({10.0 + 0.5 * CapHeightPx(kLabelFont), 0.5 * (a.top + a.bottom)},
                           plot.y_label, kLabelFont, TextAnchor::kMiddle, true));
  }
  return c;
}

void WriteLinePlot(const LinePlot& plot, const std::filesystem::path& file) {
  FigureFormatOf(file);  // an unknown extension fails before any work
  WriteCanvas(DrawLinePlot(plot, file.string()), file);
}

}  // namespace reefmap
