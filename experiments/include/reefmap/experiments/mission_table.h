#pragma once
// The results table of `reefmap simulate` outputs (`reefmap table --missions`): one row per
// mission output folder, named by the folder, with the diver-following metrics of its
// metrics.json — altitude RMSE, tracker RMSE, following-distance RMSE [m] and the fraction of
// steps with the diver in view [%] — or, for terrain-following missions, the clearance RMSE and
// the median NMPC solve time. A metric a mission does not report is a dash.

#include <filesystem>
#include <vector>

#include "reefmap/eval/table/metric_columns.h"
#include "reefmap/eval/table/results_table.h"

namespace reefmap {

std::vector<MetricColumnSpec> MissionTableColumns();

// Throws InputError naming the folder when it holds no metrics.json of a mission, or the file
// is not valid JSON.
ResultsTable CollectMissionTable(const std::vector<std::filesystem::path>& mission_folders);

}  // namespace reefmap
