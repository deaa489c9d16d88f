#include <cmath>
#include <map>

#include <gtest/gtest.h>

#include "reefmap/eval/metric_types.h"
#include "reefmap/eval/report/metrics_report.h"
#include "support/expect_error.h"
#include "support/temp_dir.h"

namespace reefmap {
namespace {

std::map<std::string, double> Flat(const MetricsReport& report) {
  const auto flat = FlattenMetricsJson(MetricsToJson(report), "test");
  return {flat.begin(), flat.end()};
}

TEST(MetricsReport, JsonPointersNameEveryNumber) {
  MetricsReport report;
  report.classes = ClassList({{1, "coral"}, {2, "sand"}});
  GeometryResult geometry;
  geometry.num_elements = 7;
  geometry.accuracy_m = ComputeDistributionStats({0.01, 0.03});
  geometry.thresholds = {{0.01, 0.5, 0.25, 1.0 / 3.0}, {0.02, 1.0, std::nan(""), std::nan("")}};
  report.geometry = geometry;
  ClassAreaResult area;
  area.classes = {{1, "coral", 1.1, 1.0, 0.1, 0.1, 0.1, 0.5, 0.5}};
  report.class_area = area;
  ConfusionMatrix confusion(2);
  confusion.Add(0, 0, 3.0);
  confusion.Add(1, confusion.no_prediction(), 1.0);
  MapSemanticsResult semantics;
  semantics.per_element = ScoreConfusion(confusion);
  report.map_semantics = semantics;
  report.navigation = NavigationMetrics{};
  report.navigation->diver_in_view_fraction = 0.75;

  const auto flat = Flat(report);
  EXPECT_EQ(flat.at("/geometry/num_elements"), 7.0);
  EXPECT_DOUBLE_EQ(flat.at("/geometry/accuracy_m/mean"), 0.02);
  EXPECT_DOUBLE_EQ(flat.at("/geometry/thresholds/0.01/completeness"), 0.25);
  EXPECT_TRUE(std::isnan(flat.at("/geometry/thresholds/0.02/completeness")));  // null in JSON
  EXPECT_DOUBLE_EQ(flat.at("/class_area/per_class/coral/relative_error"), 0.1);
  EXPECT_DOUBLE_EQ(flat.at("/map_semantics/per_element/per_class/coral/iou"), 1.0);
  EXPECT_DOUBLE_EQ(flat.at("/map_semantics/per_element/accuracy"), 0.75);
  EXPECT_EQ(flat.at("/map_semantics/per_element/confusion/rows/1/2"), 1.0);
  EXPECT_DOUBLE_EQ(flat.at("/navigation/diver_in_view_fraction"), 0.75);
  EXPECT_EQ(flat.count("/runtime/num_frames"), 0u);  // absent metrics are absent
  testing::ExpectContains(MetricsToJson(report), "\"no_prediction\"");
}

TEST(MetricsReport, WritesAtomicallyAndRejectsBrokenJson) {
  MetricsReport report;
  report.runtime = SummariseRuntime({}, MapperStats{}, -1);
  testing::TempDir dir;
  WriteMetricsJson(dir / "metrics.json", report);
  const auto flat = FlattenMetricsJson(testing::ReadTextFile(dir / "metrics.json"), "metrics.json");
  EXPECT_FALSE(flat.empty());
  testing::ExpectInputError([] { FlattenMetricsJson("{\"a\": ", "runs/x/metrics.json"); },
                            {"runs/x/metrics.json", "not valid JSON"});
}

TEST(MetricTypes, NamesRoundTripAndUnknownNamesListTheValidOnes) {
  for (TrajectoryAlignment a :
       {TrajectoryAlignment::kNone, TrajectoryAlignment::kSE3, TrajectoryAlignment::kSim3}) {
    TrajectoryAlignment parsed = TrajectoryAlignment::kNone;
    ASSERT_TRUE(ParseEnum(EnumName(a), &parsed).ok());
    EXPECT_EQ(parsed, a);
  }
  TableFormat format = TableFormat::kCsv;
  ASSERT_TRUE(ParseEnum("tex", &format).ok());
  EXPECT_EQ(format, TableFormat::kLatex);
  const Status bad = ParseEnum("html", &format);
  EXPECT_FALSE(bad.ok());
  testing::ExpectContains(bad.message(), "'html'");
  testing::ExpectContains(bad.message(), "md, tex, csv");
  MetricDirection direction;
  EXPECT_TRUE(ParseEnum("higher_is_better", &direction).ok());
  EXPECT_EQ(direction, MetricDirection::kHigherIsBetter);
  RpeDeltaUnit unit;
  EXPECT_FALSE(ParseEnum("meters", &unit).ok());
}

}  // namespace
}  // namespace reefmap
