#include "reefmap/eval/table/metric_columns.h"

#include <cmath>
#include <unordered_map>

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
      {{"class area error", "%", kLower, 1}, "/class_area/mean_relative_error", 100.0},
      {{"frame time", "ms", kLower, 1}, "/runtime/frame_ms/median", 1.0},
      {{"fps", "Hz", kHigher, 1}, "/runtime/frames_per_second", 1.0},
      {{"map", "MiB", kLower, 1}, "/runtime/map_bytes", kMiB},
      {{"peak RSS", "MiB", kLower, 0}, "/runtime/peak_rss_bytes", kMiB},
  };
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
