#include "reefmap/experiments/mission_table.h"

#include <cmath>
#include <fstream>
#include <iterator>

#include "reefmap/core/status.h"
#include "reefmap/eval/report/metrics_report.h"

namespace reefmap {
namespace fs = std::filesystem;

std::vector<MetricColumnSpec> MissionTableColumns() {
  const MetricDirection lower = MetricDirection::kLowerIsBetter;
  const MetricDirection higher = MetricDirection::kHigherIsBetter;
  return {{{"altitude RMSE", "m", lower, 3}, "/metrics/altitude_rmse_m", 1.0},
          {{"tracker RMSE", "m", lower, 2}, "/metrics/tracker_rmse_m", 1.0},
          {{"following RMSE", "m", lower, 2}, "/metrics/following_distance_rmse_m", 1.0},
          {{"diver in view", "%", higher, 0}, "/metrics/diver_in_view_fraction", 100.0},
          {{"clearance RMSE", "m", lower, 3}, "/metrics/clearance_rmse_m", 1.0},
          {{"NMPC solve", "ms", lower, 2}, "/metrics/median_solve_time_ms", 1.0}};
}

ResultsTable CollectMissionTable(const std::vector<fs::path>& mission_folders) {
  std::vector<RunGroup> groups;
  for (const fs::path& folder : mission_folders) {
    const fs::path file = folder / "metrics.json";
    std::ifstream in(file);
    if (!in) throw InputError(file.string() + ": not found (not a `reefmap simulate` output folder)");
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    auto metrics = FlattenMetricsJson(text, file.string());
    bool is_mission = false;
    for (const auto& [pointer, value] : metrics) is_mission = is_mission || pointer.rfind("/metrics/", 0) == 0;
    if (!is_mission || text.find("\"mission\"") == std::string::npos) {
      throw InputError(file.string() + ": holds no mission metrics (not a `reefmap simulate` output)");
    }
    RunGroup g;
    g.keys = {fs::path(folder).lexically_normal().filename().string()};
    if (g.keys[0].empty()) g.keys[0] = fs::path(folder).lexically_normal().parent_path().filename().string();
    g.seeds.push_back(std::move(metrics));
    groups.push_back(std::move(g));
  }
  std::vector<MetricColumnSpec> columns = MissionTableColumns();
  ResultsTable table = BuildResultsTable({"mission"}, columns, groups);
  // Columns no mission reports (terrain columns in a table of diver missions) are left out.
  for (std::size_t c = table.columns.size(); c-- > 0;) {
    bool any = false;
    for (const TableRow& row : table.rows) {
      for (double v : row.values[c]) any = any || !std::isnan(v);
    }
    if (any) continue;
    table.columns.erase(table.columns.begin() + c);
    for (TableRow& row : table.rows) row.values.erase(row.values.begin() + c);
  }
  return table;
}

}  // namespace reefmap
