// Heat maps (the elevation map figure): cell colours from the turbo map, unknown cells blank,
// a colour bar, errors for malformed grids.

#include <cmath>

#include <gtest/gtest.h>

#include "reefmap/eval/plot/heat_map.h"
#include "support/expect_error.h"
#include "support/temp_dir.h"

namespace reefmap {
namespace {

HeatMapPlot TwoByTwo() {
  HeatMapPlot p;
  p.frame.title = "elevation";
  p.value_label = "z [m]";
  p.cols = p.rows = 2;
  p.x_min = -1.0;
  p.y_min = 2.0;
  p.cell_size = 0.5;
  p.values = {-3.0, -1.0, std::nan(""), -2.0};  // row 0: -3, -1; row 1: unknown, -2
  return p;
}

TEST(HeatMap, TurboEndsAreDarkBlueAndDarkRed) {
  // The published turbo colour map starts at (48, 18, 59) and ends at (122, 4, 3).
  const Rgb lo = TurboColour(0.0), hi = TurboColour(1.0), mid = TurboColour(0.5);
  EXPECT_NEAR(lo.r, 48, 3);
  EXPECT_NEAR(lo.g, 18, 3);
  EXPECT_NEAR(lo.b, 59, 3);
  EXPECT_NEAR(hi.r, 122, 3);
  EXPECT_NEAR(hi.g, 4, 3);
  EXPECT_NEAR(hi.b, 3, 3);
  EXPECT_GT(mid.g, 180);  // green-yellow in the middle
  EXPECT_EQ(TurboColour(-5.0).r, lo.r);  // clamped
}

TEST(HeatMap, EachKnownCellIsOneSquareInItsColourAtItsPlace) {
  const HeatMapPlot p = TwoByTwo();
  const Canvas c = DrawHeatMap(p);
  std::vector<CanvasRect> cells;
  for (const CanvasItem& item : c.items) {
    if (const auto* r = std::get_if<CanvasRect>(&item); r && r->filled && cells.size() < 3) {
      cells.push_back(*r);
    }
  }
  ASSERT_EQ(cells.size(), 3u);  // the unknown cell draws nothing
  // Minimum -3 → 0, maximum -1 → 1, -2 → 0.5.
  EXPECT_EQ(cells[0].fill.r, TurboColour(0.0).r);
  EXPECT_EQ(cells[1].fill.r, TurboColour(1.0).r);
  EXPECT_EQ(cells[2].fill.g, TurboColour(0.5).g);
  // Cell (1, 0) is right of cell (0, 0) by one cell; cell (1, 1) above cell (1, 0) (y up).
  EXPECT_NEAR(cells[1].x - cells[0].x, cells[0].width - 0.5, 1e-6);
  EXPECT_NEAR(cells[2].x, cells[1].x, 1e-6);
  EXPECT_LT(cells[2].y, cells[1].y);
  // Equal axes: squares (up to the half-pixel rounding of the plot area).
  EXPECT_NEAR(cells[0].width, cells[0].height, 0.01 * cells[0].width);
}

TEST(HeatMap, WritesPngAndSvgAndRejectsMalformedGrids) {
  testing::TempDir dir;
  WriteHeatMap(TwoByTwo(), dir / "map.png");
  WriteHeatMap(TwoByTwo(), dir / "map.svg");
  EXPECT_GT(std::filesystem::file_size(dir / "map.png"), 1000u);
  EXPECT_NE(testing::ReadTextFile(dir / "map.svg").find("z [m]"), std::string::npos);
  HeatMapPlot short_values = TwoByTwo();
  short_values.values.pop_back();
  testing::ExpectInputError([&] { WriteHeatMap(short_values, dir / "bad.png"); },
                            {"bad.png", "2x2", "got 3"});
  HeatMapPlot empty = TwoByTwo();
  for (double& v : empty.values) v = std::nan("");
  testing::ExpectInputError([&] { WriteHeatMap(empty, dir / "bad.png"); }, {"no finite value"});
  HeatMapPlot flat = TwoByTwo();
  flat.cell_size = 0.0;
  testing::ExpectInputError([&] { DrawHeatMap(flat); }, {"cell size"});
}

}  // namespace
}  // namespace reefmap
