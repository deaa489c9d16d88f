#include <algorithm>

#include <gtest/gtest.h>

#include "reefmap/eval/report/metrics_report.h"
#include "reefmap/eval/table/metric_columns.h"

namespace reefmap {
namespace {

// Two seeds of one method, one seed of another that has no geometry: JSON → flat → table.
TEST(MetricColumns, TableFromMetricsJsonOfSeveralRuns) {
  const auto run = [](double accuracy_m, double fps) {
    MetricsReport report;
    GeometryResult geometry;
    geometry.accuracy_m = ComputeDistributionStats({accuracy_m});
    geometry.thresholds = {{0.02, 1.0, 0.5, 2.0 / 3.0}};
    report.geometry = geometry;
    RuntimeResult runtime;
    runtime.frames_per_second = fps;
    report.runtime = runtime;
    return FlattenMetricsJson(MetricsToJson(report), "run");
  };
  auto no_geometry = run(0.0, 30.0);
  no_geometry.erase(std::remove_if(no_geometry.begin(), no_geometry.end(),
                                   [](const auto& kv) { return kv.first.rfind("/geometry", 0) == 0; }),
                    no_geometry.end());

  std::vector<MetricColumnSpec> columns;
  for (const MetricColumnSpec& spec : StandardMapColumns()) {
    if (spec.column.name == "accuracy" || spec.column.name == "fps") columns.push_back(spec);
  }
  ASSERT_EQ(columns.size(), 2u);
  const ResultsTable table = BuildResultsTable(
      {"method"}, columns,
      {{{"surfel"}, {run(0.010, 20.0), run(0.012, 22.0)}}, {{"voxel"}, {no_geometry}}});
  EXPECT_EQ(RenderTable(table, TableFormat::kMarkdown),
            "| method | accuracy [cm] ↓ | fps [Hz] ↑ |\n"
            "|---|---:|---:|\n"
            "| surfel | 1.10 ± 0.14 | 21.0 ± 1.4 |\n"
            "| voxel | – | **30.0** |\n");
}

}  // namespace
}  // namespace reefmap
