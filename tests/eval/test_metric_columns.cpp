#include <algorithm>
#include <cmath>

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
            "| method | accuracy [cm] ↓ | fps [Hz] ↑ | seeds |\n"
            "|---|---:|---:|---:|\n"
            "| surfel | 1.10 ± 0.14 | 21.0 ± 1.4 | 2 |\n"
            "| voxel | – | **30.0** | 1 |\n");
}

// The time columns are the mean per-frame times (the total over the frames), not the median:
// with a bimodal per-frame cost the median is one mode's.
TEST(MetricColumns, FrameTimeColumnsAreTheMeanPerFrame) {
  MetricsReport report;
  RuntimeResult runtime;
  runtime.frame_ms = ComputeDistributionStats({1.0, 1.0, 1.0, 9.0, 9.0});
  runtime.frame_cpu_ms = ComputeDistributionStats({2.0, 2.0, 2.0, 12.0, 12.0});
  report.runtime = runtime;
  const auto flat = FlattenMetricsJson(MetricsToJson(report), "run");
  std::vector<MetricColumnSpec> columns;
  for (const MetricColumnSpec& spec : StandardMapColumns()) {
    if (spec.column.name == "frame time" || spec.column.name == "frame CPU time") columns.push_back(spec);
  }
  ASSERT_EQ(columns.size(), 2u);
  const ResultsTable table = BuildResultsTable({"method"}, columns, {{{"octomap"}, {flat}}});
  EXPECT_EQ(RenderTable(table, TableFormat::kMarkdown),
            "| method | frame time [ms] ↓ | frame CPU time [ms] ↓ |\n|---|---:|---:|\n"
            "| octomap | 4.2 | 6.0 |\n");
}

// The standard "fusion gain" column: metrics.json /fusion/gain, the difference of the two mIoUs
// written beside it, in percentage points.
TEST(MetricColumns, FusionGainColumnReadsTheGainOfTheSamePixels) {
  MetricsReport report;
  FusionGainResult fusion;
  ConfusionMatrix frame(2), map(2);
  frame.Add(0, 0, 6.0);  // frame: IoU 6/8 and 2/4 → mIoU 0.625
  frame.Add(1, 0, 2.0);
  frame.Add(1, 1, 2.0);
  map.Add(0, 0, 6.0);    // map: IoU 1 and 1 → mIoU 1
  map.Add(1, 1, 4.0);
  fusion.frame = ScoreConfusion(frame);
  fusion.map = ScoreConfusion(map);
  fusion.gain = fusion.map.mean_iou - fusion.frame.mean_iou;
  fusion.class_names = {"rest", "blue_object"};
  report.fusion = fusion;
  const auto flat = FlattenMetricsJson(MetricsToJson(report), "run");
  const auto value = [&](const std::string& pointer) {
    for (const auto& [p, v] : flat) {
      if (p == pointer) return v;
    }
    return std::nan("");
  };
  EXPECT_DOUBLE_EQ(value("/fusion/frame_miou"), 0.625);
  EXPECT_DOUBLE_EQ(value("/fusion/map_miou"), 1.0);
  EXPECT_DOUBLE_EQ(value("/fusion/gain"), 0.375);
  EXPECT_DOUBLE_EQ(value("/fusion/frame/per_class/blue_object/iou"), 0.5);
  std::vector<MetricColumnSpec> columns;
  for (const MetricColumnSpec& spec : StandardMapColumns()) {
    if (spec.column.name == "fusion gain") columns.push_back(spec);
  }
  ASSERT_EQ(columns.size(), 1u);
  const ResultsTable table = BuildResultsTable({"method"}, columns, {{{"surfel"}, {flat}}});
  EXPECT_EQ(RenderTable(table, TableFormat::kMarkdown),
            "| method | fusion gain [pp] ↑ |\n|---|---:|\n| surfel | 37.5 |\n");
}

// rows: method — a seed's value is the mean over datasets, so ± spreads over seeds only. Two
// datasets whose accuracy differs by 10 with a seed effect of ±1: pooling all four runs would
// give a std of about 5.8; the macro average gives exactly the seed spread.
TEST(MetricColumns, MethodRowsAverageEachSeedOverDatasets) {
  const auto run = [](const std::string& dataset, const std::string& seed, double accuracy) {
    DatasetSeedRun r{dataset, seed, {{"/geometry/accuracy_m/mean", accuracy}}};
    if (dataset == "reef") r.metrics.emplace_back("/only/on/reef", 1.0);
    return r;
  };
  const std::vector<DatasetSeedRun> runs = {run("room", "1", 1.0), run("reef", "1", 11.0),
                                            run("room", "2", 3.0), run("reef", "2", 13.0)};
  const RunGroup g = AverageSeedsOverDatasets("surfel", runs);
  ASSERT_EQ(g.keys, std::vector<std::string>{"surfel"});
  const std::vector<MetricColumnSpec> columns = {
      {{"accuracy", "m", MetricDirection::kLowerIsBetter, 2}, "/geometry/accuracy_m/mean", 1.0},
      {{"reef only", "", MetricDirection::kLowerIsBetter, 2}, "/only/on/reef", 1.0}};
  const ResultsTable table = BuildResultsTable({"method"}, columns, {g});
  ASSERT_EQ(table.rows.size(), 1u);
  EXPECT_EQ(table.rows[0].values[0], (std::vector<double>{6.0, 8.0}));
  const SeedSummary cell = SummariseOverSeeds(table.rows[0].values[0]);
  EXPECT_DOUBLE_EQ(cell.mean, 7.0);
  EXPECT_DOUBLE_EQ(cell.std_dev, std::sqrt(2.0));
  // A metric one dataset lacks is missing for the seed, not the other dataset's value.
  for (double v : table.rows[0].values[1]) EXPECT_TRUE(std::isnan(v));

  // An incomplete matrix names the method, the seed and the dataset.
  std::vector<DatasetSeedRun> incomplete = runs;
  incomplete.pop_back();
  try {
    AverageSeedsOverDatasets("surfel", incomplete);
    FAIL() << "an incomplete matrix must be an error";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("surfel has no run of seed 2 on dataset reef"), std::string::npos) << m;
    EXPECT_NE(m.find("rows: dataset/method"), std::string::npos) << m;
  }
  std::vector<DatasetSeedRun> doubled = runs;
  doubled.push_back(run("room", "1", 2.0));
  EXPECT_THROW(AverageSeedsOverDatasets("surfel", doubled), InputError);
}

}  // namespace
}  // namespace reefmap
