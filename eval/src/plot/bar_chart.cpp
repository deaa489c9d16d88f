#include <algorithm>
#include <cmath>
#include <limits>

#include "plot/plot_style.h"
#include "reefmap/core/status.h"
#include "reefmap/eval/plot/plot.h"

namespace reefmap {
namespace {

using namespace plot_style;

constexpr double kSwatchPx = 12.0;
constexpr double kGroupFill = 0.8;  // share of a category slot taken by its bars
constexpr Rgb kErrorBar{40, 40, 40};

// Groups beyond the palette repeat its colours, lightened.
Rgb GroupColour(std::size_t g) {
  const Rgb c = SeriesColour(g);
  return (g / SeriesPalette().size()) % 2 == 1 ? Lighten(c, 0.5) : c;
}

double ErrorOf(const BarGroup& g, std::size_t c) {
  if (g.errors.empty()) return 0.0;
  const double e = g.errors[c];
  return std::isfinite(e) ? e : 0.0;
}

void Validate(const BarChart& chart, const std::string& context, double* lo, double* hi) {
  if (chart.width_px < kMinWidthPx || chart.height_px < kMinHeightPx) {
    throw InputError(context + ": figure size " + std::to_string(chart.width_px) + "x" +
                     std::to_string(chart.height_px) + " px is below the minimum " +
                     std::to_string(kMinWidthPx) + "x" + std::to_string(kMinHeightPx));
  }
  if (chart.categories.empty()) throw InputError(context + ": bar chart without categories");
  if (chart.groups.empty()) throw InputError(context + ": bar chart without groups");
  *lo = 0.0;
  *hi = 0.0;
  bool any = false;
  for (std::size_t gi = 0; gi < chart.groups.size(); ++gi) {
    const BarGroup& g = chart.groups[gi];
    const std::string name = "group " + std::to_string(gi) + (g.label.empty() ? "" : " '" + g.label + "'");
    if (g.values.size() != chart.categories.size()) {
      throw InputError(context + ": " + name + " has " + std::to_string(g.values.size()) +
                       " values for " + std::to_string(chart.categories.size()) + " categories");
    }
    if (!g.errors.empty() && g.errors.size() != chart.categories.size()) {
      throw InputError(context + ": " + name + " has " + std::to_string(g.errors.size()) +
                       " error bars for " + std::to_string(chart.categories.size()) + " categories");
    }
    for (std::size_t c = 0; c < g.values.size(); ++c) {
      if (!g.errors.empty() && g.errors[c] < 0.0) {
        throw InputError(context + ": " + name + " has a negative error bar for '" +
                         chart.categories[c] + "'");
      }
      const double v = g.values[c];
      if (!std::isfinite(v)) continue;
      any = true;
      const double e = ErrorOf(g, c);
      *lo = std::min(*lo, v - e);
      *hi = std::max(*hi, v + e);
    }
  }
  if (!any) throw InputError(context + ": no finite value to plot");
}

double MaxWidth(const std::vector<std::string>& labels, double size_px) {
  double w = 0.0;
  for (const std::string& l : labels) w = std::max(w, TextWidthPx(l, size_px));
  return w;
}

std::vector<std::string> LegendLabels(const BarChart& chart) {
  std::vector<std::string> labels;
  for (const BarGroup& g : chart.groups) labels.push_back(Truncate(g.label, kLegendFont, 0.3 * chart.width_px));
  return labels;
}

std::vector<std::string> CategoryLabels(const BarChart& chart) {
  std::vector<std::string> labels;
  for (const std::string& c : chart.categories) labels.push_back(Truncate(c, kTickFont, 0.3 * chart.height_px));
  return labels;
}

}  // namespace

BarChartLayout LayOutBarChart(const BarChart& chart, const std::string& context) {
  double lo = 0.0, hi = 0.0;
  Validate(chart, context, &lo, &hi);
  BarChartLayout L;
  const std::vector<std::string> legend = LegendLabels(chart);
  const bool has_legend = std::any_of(legend.begin(), legend.end(), [](const auto& l) { return !l.empty(); });
  const double legend_width = has_legend ? 14.0 + kSwatchPx + 8.0 + MaxWidth(legend, kLegendFont) : 0.0;
  const double top = chart.title.empty() ? 16.0 : 22.0 + CapHeightPx(kTitleFont) + 8.0;
  const double right = chart.width_px - 16.0 - legend_width;

  // The left margin depends on the y ticks, which depend on the height, which depends on whether
  // the category labels must turn; the width estimate below settles that first.
  const std::vector<std::string> categories = CategoryLabels(chart);
  const double widest = MaxWidth(categories, kTickFont);
  const double y_label_room = chart.y_label.empty() ? 0.0 : CapHeightPx(kLabelFont) + 14.0;
  double left = 10.0 + y_label_room + 40.0 + 4.0 + kTickLength;
  for (int pass = 0; pass < 2; ++pass) {
    L.slot_width_px = (right - left) / static_cast<double>(chart.categories.size());
    L.vertical_category_labels = widest + 6.0 > L.slot_width_px;
    const double label_extent = L.vertical_category_labels ? widest : CapHeightPx(kTickFont);
    const double bottom = chart.height_px - (8.0 + label_extent + 12.0);
    L.y_ticks = NiceTicks(lo, hi, std::clamp(static_cast<int>((bottom - top) / 55.0), 2, 10));
    double tick_width = 0.0;
    for (double v : L.y_ticks.values) {
      tick_width = std::max(tick_width, TextWidthPx(FormatTick(v, L.y_ticks.decimals), kTickFont));
    }
    if (pass == 0) {
      left = 10.0 + y_label_room + tick_width + 4.0 + kTickLength;
    } else {
      L.area = {Crisp(left), Crisp(top), Crisp(right), Crisp(bottom)};
    }
  }
  CheckPlotAreaRoom(L.area, chart.width_px, chart.height_px, context);
  L.slot_width_px = (L.area.right - L.area.left) / static_cast<double>(chart.categories.size());
  L.bar_width_px = kGroupFill * L.slot_width_px / static_cast<double>(chart.groups.size());
  L.y = {L.y_ticks.min, L.y_ticks.max, L.area.bottom, L.area.top};
  return L;
}

Canvas DrawBarChart(const BarChart& chart, const std::string& context) {
  const BarChartLayout L = LayOutBarChart(chart, context);
  const PlotArea& a = L.area;
  Canvas c;
  c.width_px = chart.width_px;
  c.height_px = chart.height_px;

  DrawYAxisTicks(a, L.y, L.y_ticks, &c);
  const double zero = L.y.ToPixel(0.0);
  const std::vector<std::string> categories = CategoryLabels(chart);
  for (std::size_t k = 0; k < chart.categories.size(); ++k) {
    const double slot_left = a.left + L.slot_width_px * static_cast<double>(k);
    const double centre = slot_left + 0.5 * L.slot_width_px;
    const double bars_left = centre - 0.5 * kGroupFill * L.slot_width_px;
    for (std::size_t g = 0; g < chart.groups.size(); ++g) {
      const double v = chart.groups[g].values[k];
      if (!std::isfinite(v)) continue;
      const double x = bars_left + L.bar_width_px * static_cast<double>(g);
      const double y = L.y.ToPixel(v);
      CanvasRect bar;
      bar.x = x;
      bar.width = L.bar_width_px;
      bar.y = std::min(y, zero);
      bar.height = std::abs(zero - y);
      bar.fill = GroupColour(g);
      c.items.push_back(bar);
      if (bar.height < 1.0) {  // a zero would be invisible on the axis: say it
        const double above = v < 0.0 ? 9.0 : -9.0;
        c.items.push_back(Text({x + 0.5 * L.bar_width_px, zero + above}, FormatTick(v, 0), 11.0,
                               TextAnchor::kMiddle));
      }
      const double e = ErrorOf(chart.groups[g], k);
      if (e > 0.0) {
        const double mid = x + 0.5 * L.bar_width_px;
        const double cap = std::min(8.0, 0.5 * L.bar_width_px);
        const double y_lo = L.y.ToPixel(v - e), y_hi = L.y.ToPixel(v + e);
        c.items.push_back(Line({mid, y_lo}, {mid, y_hi}, kErrorBar, 1.5, "error"));
        c.items.push_back(Line({mid - 0.5 * cap, y_lo}, {mid + 0.5 * cap, y_lo}, kErrorBar, 1.5, "error"));
        c.items.push_back(Line({mid - 0.5 * cap, y_hi}, {mid + 0.5 * cap, y_hi}, kErrorBar, 1.5, "error"));
      }
    }
    c.items.push_back(Line({centre, a.bottom}, {centre, a.bottom + kTickLength}, kAxis, 1.0, "tick"));
    if (L.vertical_category_labels) {
      c.items.push_back(Text({centre, a.bottom + kTickLength + 3.0}, categories[k], kTickFont,
                             TextAnchor::kEnd, true));
    } else {
      c.items.push_back(Text({centre, a.bottom + kTickLength + 4.0 + 0.5 * CapHeightPx(kTickFont)},
                             categories[k], kTickFont, TextAnchor::kMiddle));
    }
  }
  if (L.y_ticks.min < 0.0) c.items.push_back(Line({a.left, zero}, {a.right, zero}, kAxis, 1.0, "zero"));

  const std::vector<std::string> legend = LegendLabels(chart);
  double row_y = a.top + 8.0;
  for (std::size_t g = 0; g < chart.groups.size(); ++g) {
    if (legend[g].empty()) continue;
    CanvasRect swatch;
    swatch.x = a.right + 14.0;
    swatch.y = row_y - 0.5 * kSwatchPx;
    swatch.width = swatch.height = kSwatchPx;
    swatch.fill = GroupColour(g);
    c.items.push_back(swatch);
    c.items.push_back(Text({a.right + 14.0 + kSwatchPx + 8.0, row_y}, legend[g], kLegendFont,
                           TextAnchor::kStart));
    row_y += kLegendRowPx;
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
  if (!chart.title.empty()) {
    c.items.push_back(Text({0.5 * (a.left + a.right), 16.0 + 0.5 * CapHeightPx(kTitleFont)},
                           Truncate(chart.title, kTitleFont, chart.width_px - 20.0), kTitleFont,
                           TextAnchor::kMiddle, false, true));
  }
  if (!chart.y_label.empty()) {
    c.items.push_back(Text({10.0 + 0.5 * CapHeightPx(kLabelFont), 0.5 * (a.top + a.bottom)},
                           chart.y_label, kLabelFont, TextAnchor::kMiddle, true));
  }
  return c;
}

void WriteBarChart(const BarChart& chart, const std::filesystem::path& file) {
  FigureFormatOf(file);
  WriteCanvas(DrawBarChart(chart, file.string()), file);
}

}  // namespace reefmap
