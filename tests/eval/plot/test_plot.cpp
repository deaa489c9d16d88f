// Line plots and bar charts: layout, SVG content, PNG output, errors.

#include <cmath>
#include <regex>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "reefmap/eval/plot/plot.h"
#include "support/expect_error.h"
#include "support/temp_dir.h"

namespace reefmap {
namespace {

namespace fs = std::filesystem;
using testing::ExpectContains;
using testing::ExpectInputError;
using testing::ReadTextFile;
using testing::TempDir;

LinePlot TwoLines() {
  LinePlot p;
  p.title = "runtime";
  p.x_label = "frame index";
  p.y_label = "frame time [ms]";
  p.series.push_back({"surfel", {0, 1, 2, 3, 4}, {5, 6, 5.5, 7, 6}, false});
  p.series.push_back({"voxel", {0, 2, 4}, {2, 3, 2.5}, false});
  return p;
}

// Every <polyline class="series" …> and its point count.
std::vector<std::size_t> SeriesPolylinePoints(const std::string& svg) {
  std::vector<std::size_t> counts;
  const std::regex polyline(R"(<polyline class="series"[^>]* points="([^"]*)\")");
  for (auto it = std::sregex_iterator(svg.begin(), svg.end(), polyline); it != std::sregex_iterator(); ++it) {
    const std::string points = (*it)[1];
    counts.push_back(static_cast<std::size_t>(std::count(points.begin(), points.end(), ',')));
  }
  return counts;
}

std::size_t Count(const std::string& text, const std::string& fragment) {
  std::size_t n = 0;
  for (auto pos = text.find(fragment); pos != std::string::npos; pos = text.find(fragment, pos + 1)) ++n;
  return n;
}

const CanvasPolyline* FirstSeriesLine(const Canvas& c) {
  for (const CanvasItem& item : c.items) {
    const auto* p = std::get_if<CanvasPolyline>(&item);
    if (p != nullptr && p->css_class == "series") return p;
  }
  return nullptr;
}

TEST(LinePlotLayout, TheAxisMinimumMapsOntoTheAxes) {
  LinePlot p = TwoLines();
  p.y_from_zero = true;
  const LinePlotLayout L = LayOutLinePlot(p);
  EXPECT_DOUBLE_EQ(L.x_ticks.min, 0.0);
  EXPECT_DOUBLE_EQ(L.y_ticks.min, 0.0);
  EXPECT_DOUBLE_EQ(L.x.ToPixel(0.0), L.area.left);
  EXPECT_DOUBLE_EQ(L.y.ToPixel(0.0), L.area.bottom);
  EXPECT_DOUBLE_EQ(L.x.ToPixel(L.x_ticks.max), L.area.right);
  EXPECT_DOUBLE_EQ(L.y.ToPixel(L.y_ticks.max), L.area.top);
  EXPECT_LT(L.area.left, L.area.right);
  EXPECT_LT(L.area.top, L.area.bottom);
  EXPECT_LE(L.area.right, p.width_px - 1.0);
  EXPECT_LE(L.area.bottom, p.height_px - 1.0);

  // The data point (0, 0) is drawn where the axes meet.
  p.series[1].x = {0, 2, 4};
  p.series[1].y = {0, 3, 2.5};
  const Canvas c = DrawLinePlot(p);
  const CanvasPolyline* second = nullptr;
  int seen = 0;
  for (const CanvasItem& item : c.items) {
    const auto* q = std::get_if<CanvasPolyline>(&item);
    if (q != nullptr && q->css_class == "series" && ++seen == 2) second = q;
  }
  ASSERT_NE(second, nullptr);
  EXPECT_DOUBLE_EQ(second->points.front().x, L.area.left);
  EXPECT_DOUBLE_EQ(second->points.front().y, L.area.bottom);
}

TEST(LinePlotLayout, EqualAxesHaveTheSameUnitsPerPixel) {
  LinePlot p;
  p.equal_axes = true;
  p.series.push_back({"path", {0, 10, 10, 0}, {0, 0, 1, 1}, false});
  const LinePlotLayout L = LayOutLinePlot(p);
  const double x_per_px = (L.x.data_max - L.x.data_min) / (L.area.right - L.area.left);
  const double y_per_px = (L.y.data_max - L.y.data_min) / (L.area.bottom - L.area.top);
  EXPECT_NEAR(x_per_px / y_per_px, 1.0, 0.01);
  EXPECT_LE(L.x.data_min, 0.0);
  EXPECT_GE(L.x.data_max, 10.0);
  EXPECT_LE(L.y.data_min, 0.0);
  EXPECT_GE(L.y.data_max, 1.0);
  // Without equal axes the 10 × 1 path would stretch to fill the box.
  p.equal_axes = false;
  const LinePlotLayout free = LayOutLinePlot(p);
  EXPECT_GT((free.x.data_max - free.x.data_min) / (free.area.right - free.area.left) /
                ((free.y.data_max - free.y.data_min) / (free.area.bottom - free.area.top)),
            3.0);
}

TEST(LinePlotSvg, OnePolylinePerLineSeriesWithItsPoints) {
  TempDir dir;
  LinePlot p = TwoLines();
  p.series.push_back({"samples", {0, 1, 2, 3}, {1, 2, 3, 4}, true});
  p.series[1].dots = true;
  WriteLinePlot(p, dir / "plot.svg");
  const std::string svg = ReadTextFile(dir / "plot.svg");
  EXPECT_EQ(SeriesPolylinePoints(svg), (std::vector<std::size_t>{5, 3}));
  EXPECT_EQ(Count(svg, "class=\"series-marker\""), 4u);
  EXPECT_EQ(Count(svg, "class=\"series-dot\""), 3u) << "the line with dots";
  for (const char* text : {">surfel<", ">voxel<", ">samples<", ">frame index<", ">frame time [ms]<", ">runtime<"}) {
    ExpectContains(svg, text);
  }
  ExpectContains(svg, "rotate(-90");  // the y label reads bottom to top
}

TEST(LinePlotSvg, NanBreaksTheLine) {
  TempDir dir;
  LinePlot p;
  p.series.push_back({"gappy", {0, 1, 2, 3, 4, 5, 6}, {1, 2, NAN, 4, 5, 6, INFINITY}, false});
  p.series.push_back({"lonely", {0, 1, 2}, {NAN, 3, NAN}, false});
  WriteLinePlot(p, dir / "plot.svg");
  const std::string svg = ReadTextFile(dir / "plot.svg");
  EXPECT_EQ(SeriesPolylinePoints(svg), (std::vector<std::size_t>{2, 3}));
  EXPECT_EQ(Count(svg, "class=\"series-point\""), 1u) << "a lone finite point is still drawn";
}

TEST(LinePlotSvg, TextIsEscaped) {
  TempDir dir;
  LinePlot p = TwoLines();
  p.series[0].label = "a<b & \"c\"";
  WriteLinePlot(p, dir / "plot.svg");
  ExpectContains(ReadTextFile(dir / "plot.svg"), ">a&lt;b &amp; &quot;c&quot;<");
}

TEST(LinePlotPng, WrittenReloadableAndMatchingTheSvgGeometry) {
  TempDir dir;
  LinePlot p = TwoLines();
  p.width_px = 640;
  p.height_px = 360;
  WriteLinePlot(p, dir / "plot.png");
  const cv::Mat image = cv::imread((dir / "plot.png").string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(image.empty());
  EXPECT_EQ(image.cols, 640);
  EXPECT_EQ(image.rows, 360);
  // Along the first series' first segment (the geometry the SVG writes) the PNG shows its colour.
  const Canvas c = DrawLinePlot(p);
  const CanvasPolyline* line = FirstSeriesLine(c);
  ASSERT_NE(line, nullptr);
  const Rgb want = SeriesColour(0);
  int hits = 0;
  for (double t : {0.3, 0.5, 0.7}) {
    const double x = line->points[0].x + t * (line->points[1].x - line->points[0].x);
    const double y = line->points[0].y + t * (line->points[1].y - line->points[0].y);
    const cv::Vec3b px = image.at<cv::Vec3b>(static_cast<int>(y), static_cast<int>(x));
    if (std::abs(px[2] - want.r) < 60 && std::abs(px[1] - want.g) < 60 && std::abs(px[0] - want.b) < 60) ++hits;
  }
  EXPECT_GE(hits, 2);
  // Nothing but the figure is left in the folder (the temporary file was renamed).
  EXPECT_EQ(std::distance(fs::directory_iterator(dir.path()), fs::directory_iterator()), 1);
}

TEST(LinePlot, ErrorsNameTheFileAndWriteNothing) {
  TempDir dir;
  ExpectInputError([&] { WriteLinePlot(TwoLines(), dir / "plot.jpg"); }, {"plot.jpg", ".png or .svg"});
  LinePlot bad = TwoLines();
  bad.series[1].y.pop_back();
  ExpectInputError([&] { WriteLinePlot(bad, dir / "bad.svg"); },
                   {"bad.svg", "'voxel'", "3 x values but 2 y values"});
  LinePlot empty;
  ExpectInputError([&] { WriteLinePlot(empty, dir / "empty.png"); }, {"empty.png", "no finite data"});
  LinePlot all_nan;
  all_nan.series.push_back({"nan", {0, 1}, {NAN, NAN}, false});
  ExpectInputError([&] { WriteLinePlot(all_nan, dir / "nan.png"); }, {"nan.png", "no finite data"});
  LinePlot tiny = TwoLines();
  tiny.width_px = 50;
  ExpectInputError([&] { WriteLinePlot(tiny, dir / "tiny.png"); }, {"tiny.png", "minimum"});
  ExpectInputError([&] { WriteLinePlot(TwoLines(), dir / "missing" / "plot.svg"); }, {"plot.svg"});
  EXPECT_TRUE(fs::is_empty(dir.path()));
}

BarChart Iou() {
  BarChart b;
  b.title = "per-class IoU";
  b.y_label = "IoU [%]";
  b.categories = {"floor", "wall", "blue_object"};
  b.groups.push_back({"surfel", {90, 80, 70}, {1, 2, 3}});
  b.groups.push_back({"octomap", {85, NAN, 40}, {}});
  return b;
}

TEST(BarChart, BarsStandOnZeroAndReachTheirValue) {
  const BarChart b = Iou();
  const BarChartLayout L = LayOutBarChart(b);
  EXPECT_DOUBLE_EQ(L.y_ticks.min, 0.0);
  EXPECT_GE(L.y_ticks.max, 93.0);  // the largest value plus its error bar
  const Canvas c = DrawBarChart(b);
  std::vector<CanvasRect> bars;
  for (const CanvasItem& item : c.items) {
    const auto* r = std::get_if<CanvasRect>(&item);
    // Bars are the filled rectangles inside the plot area (legend swatches sit right of it).
    if (r != nullptr && r->filled && r->x < L.area.right) bars.push_back(*r);
  }
  ASSERT_EQ(bars.size(), 5u) << "3 + 2 bars: a NaN value draws none";
  EXPECT_NEAR(bars[0].y, L.y.ToPixel(90.0), 1e-9);
  EXPECT_NEAR(bars[0].y + bars[0].height, L.area.bottom, 1e-9);
  EXPECT_EQ(bars[0].fill, SeriesColour(0));
  EXPECT_EQ(bars[1].fill, SeriesColour(1));
  // Each bar lies inside its category's slot.
  for (std::size_t k = 0; k < bars.size(); ++k) {
    EXPECT_GE(bars[k].x, L.area.left);
    EXPECT_LE(bars[k].x + bars[k].width, L.area.right + 1e-9);
  }
  EXPECT_DOUBLE_EQ(L.bar_width_px, 0.8 * L.slot_width_px / 2.0);
}

TEST(BarChart, SvgHasErrorBarsAndPngHasTheRequestedSize) {
  TempDir dir;
  const BarChart b = Iou();
  WriteBarChart(b, dir / "iou.svg");
  const std::string svg = ReadTextFile(dir / "iou.svg");
  EXPECT_EQ(Count(svg, "class=\"error\""), 9u) << "3 error bars × (stem + 2 caps)";
  for (const char* text : {">floor<", ">blue_object<", ">surfel<", ">octomap<", ">IoU [%]<"}) ExpectContains(svg, text);
  WriteBarChart(b, dir / "iou.png");
  const cv::Mat image = cv::imread((dir / "iou.png").string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(image.empty());
  EXPECT_EQ(image.cols, 900);
  EXPECT_EQ(image.rows, 500);
}

TEST(BarChart, LongCategoryNamesTurn) {
  BarChart b = Iou();
  b.width_px = 400;
  b.categories = {"coral_branching_long_name", "coral_table_long_name", "sand_and_rubble_long"};
  EXPECT_TRUE(LayOutBarChart(b).vertical_category_labels);
  EXPECT_FALSE(LayOutBarChart(Iou()).vertical_category_labels);
}

TEST(BarChart, Errors) {
  TempDir dir;
  BarChart b = Iou();
  ExpectInputError([&] { WriteBarChart(b, dir / "x.gif"); }, {"x.gif", ".png or .svg"});
  BarChart no_categories = b;
  no_categories.categories.clear();
  ExpectInputError([&] { WriteBarChart(no_categories, dir / "c.svg"); }, {"c.svg", "without categories"});
  BarChart short_values = b;
  short_values.groups[1].values.pop_back();
  ExpectInputError([&] { WriteBarChart(short_values, dir / "v.svg"); }, {"v.svg", "'octomap'", "2 values for 3 categories"});
  BarChart negative = b;
  negative.groups[0].errors[1] = -1;
  ExpectInputError([&] { WriteBarChart(negative, dir / "e.png"); }, {"e.png", "negative error bar", "'wall'"});
  BarChart nothing = b;
  for (auto& g : nothing.groups) g.values.assign(3, NAN);
  ExpectInputError([&] { WriteBarChart(nothing, dir / "n.png"); }, {"n.png", "no finite value"});
  EXPECT_TRUE(fs::is_empty(dir.path()));
}

// The PNG text geometry follows the canvas: horizontal text is centred on its anchor's y,
// vertical text runs along y centred on its anchor's x.
TEST(CanvasPng, TextSitsOnItsAnchor) {
  const auto ink_box = [](const cv::Mat& image) {
    cv::Mat grey, mask;
    cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
    cv::threshold(grey, mask, 200, 255, cv::THRESH_BINARY_INV);
    return cv::boundingRect(mask);
  };
  Canvas c;
  c.width_px = 300;
  c.height_px = 300;
  CanvasText t;
  t.anchor = {150, 100};
  t.text = "HELLO";
  t.size_px = 20;
  t.align = TextAnchor::kMiddle;
  c.items = {t};
  const cv::Rect h = ink_box(RasteriseCanvas(c));
  EXPECT_GT(h.width, 2 * h.height);
  EXPECT_NEAR(h.y + 0.5 * h.height, 100.0, 2.0);
  EXPECT_NEAR(h.x + 0.5 * h.width, 150.0, 3.0);
  EXPECT_NEAR(h.width, TextWidthPx("HELLO", 20), 3.0);
  t.vertical = true;
  c.items = {t};
  const cv::Rect v = ink_box(RasteriseCanvas(c));
  EXPECT_GT(v.height, 2 * v.width);
  EXPECT_NEAR(v.x + 0.5 * v.width, 150.0, 2.0);
  EXPECT_NEAR(v.y + 0.5 * v.height, 100.0, 3.0);
}

}  // namespace
}  // namespace reefmap
