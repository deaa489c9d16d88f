#include "reefmap/eval/table/metric_columns.h"

#include <cmath>
#include <map>
#include <set>
#include <unordered_map>

#include "reefmap/core/status.h"

namespace reefmap {

std::vector<MetricColumnSpec> StandardMapColumns() {
  constexpr auto kLower = MetricDirection::kLowerIsBetter;
  constexpr auto kHigher = MetricDirection::kHigherIsBetter;
  constexpr double kMiB = 1.0 / (1024.0 * 1024.0);
  return {
      {{"accuracy", "cm", kLower, 2}, "/geometry/accuracy_m/mean", 100.0},
      {{"completeness@2cm", "%", kHigher, 1}, "/geometry/thresholds/0.02/completeness", 100.0},
      {{"F@2cm", "%", kHigher, 1}, "/geometry/thresholds/0.02/fscore", 100.0},
      {{"mIoU", "%", kHigher, 1}, "/map_semantics/area_weighted/mean_iou", 100.0},
      {{"fusion gain", "pp", kHigher, 1}, "/fusion/gain", 100.0},
      {{"class area error", "%", kLower, 1}, "/class_area/mean_relative_error", 100.0},
      // Mean per-frame times: a run's total over its frames, what a sweep spends, and stable
      // where a mapper's per-frame cost is bimodal (OctoMap's near and far views), where the
      // median jumps between the two modes from seed to seed.
      {{"frame time", "ms", kLower, 1}, "/runtime/frame_ms/mean", 1.0},
      {{"frame CPU time", "ms", kLower, 1}, "/runtime/frame_cpu_ms/mean", 1.0},
      {{"fps", "Hz", kHigher, 1}, "/runtime/frames_per_second", 1.0},
      {{"map", "MiB", kLower, 1}, "/runtime/map_bytes", kMiB},
      {{"peak RSS", "MiB", kLower, 0}, "/runtime/peak_rss_bytes", kMiB},
  };
}

std::vector<MetricColumnSpec> StandardTrajectoryColumns() {
  constexpr auto kLower = MetricDirection::kLowerIsBetter;
  return {
      {{"input ATE", "cm", kLower, 2}, "/ate_input/translation_error_m/rmse", 100.0},
      {{"keyframe ATE", "cm", kLower, 2}, "/ate/translation_error_m/rmse", 100.0},
  };
}

RunGroup AverageSeedsOverDatasets(const std::string& method,
                                  const std::vector<DatasetSeedRun>& runs) {
  // seed → dataset → metrics, both in sorted order.
  std::map<std::string, std::map<std::string, const DatasetSeedRun*>> by_seed;
  for (const DatasetSeedRun& run : runs) {
    if (!by_seed[run.seed].emplace(run.dataset, &run).second) {
      throw InputError("table of method " + method + ": two runs of seed " + run.seed +
                       " on dataset " + run.dataset);
    }
  }
  RunGroup group;
  group.keys = {method};
  if (by_seed.empty()) return group;
  // Every seed must cover the union of the datasets.
  std::set<std::string> all_datasets;
  for (const auto& [seed, datasets] : by_seed) {
    for (const auto& entry : datasets) all_datasets.insert(entry.first);
  }
  for (const auto& [seed, datasets] : by_seed) {
    for (const std::string& dataset : all_datasets) {
      if (datasets.count(dataset) == 0) {
        throw InputError("table rows: method averages each seed over every dataset, but " +
                         method + " has no run of seed " + seed + " on dataset " + dataset +
                         " (complete the runs, or use rows: dataset/method)");
      }
    }
  }
  for (const auto& [seed, datasets] : by_seed) {
    std::map<std::string, std::pair<double, std::size_t>> sums;  // pointer → (sum, count)
    for (const auto& [dataset, run] : datasets) {
      for (const auto& [pointer, value] : run->metrics) {
        auto& [sum, count] = sums[pointer];
        sum += value;  // NaN propagates: a metric undefined on one dataset is undefined
        ++count;
      }
    }
    std::vector<std::pair<std::string, double>> averaged;
    for (const auto& [pointer, sum_count] : sums) {
      const auto& [sum, count] = sum_count;
      averaged.emplace_back(pointer, count == datasets.size() ? sum / double(count) : std::nan(""));
    }
    group.seeds.push_back(std::move(averaged));
  }
  return group;
}

ResultsTable BuildResultsTable(const std::vector<std::string>& key_headers,
                               const std::vector<MetricColumnSpec>& columns,
                               const std::vector<RunGroup>& groups) {
  ResultsTable table;
  table.key_headers = key_headers;
  for (const MetricColumnSpec& spec : columns) table.columns.push_back(spec.column);
  for (const RunGroup& group : groups) {
    TableRow row;
    row.keys = group.keys;
    row.values.resize(columns.size());
    for (const auto& seed : group.seeds) {
      const std::unordered_map<std::string, double> lookup(seed.begin(), seed.end());
      for (std::size_t c = 0; c < columns.size(); ++c) {
        const auto it = lookup.find(columns[c].json_pointer);
        row.values[c].push_back(it == lookup.end() ? std::nan("") : it->second * columns[c].scale);
      }
    }
    table.rows.push_back(std::move(row));
  }
  return table;
}

}  // namespace reefmap
