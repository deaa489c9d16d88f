#pragma once
// Builds a ResultsTable from the metrics.json files of many runs: each column names the JSON
// pointer of one number (see report/metrics_report.h) and a display scale.

#include <string>
#include <utility>
#include <vector>

#include "reefmap/eval/table/results_table.h"

namespace reefmap {

struct MetricColumnSpec {
  TableColumn column;        // header, unit, direction, decimals
  std::string json_pointer;  // e.g. "/geometry/accuracy_m/mean"
  double scale = 1.0;        // display = value × scale (m → cm: 100, fraction → %: 100)
};

// The columns of the mapping comparison: accuracy (mean, cm), completeness and F-score at 2 cm
// (%), area-weighted mIoU (%), fusion gain (percentage points: the mIoU of the map's labels
// rendered into the input frames minus that of the input labels, on the same pixels —
// /fusion/gain, semantics/fusion_gain.h), mean class-area relative error (%), median frame time
// (wall, ms), median frame CPU time (of the mapping thread(s), ms: the one to quote when the
// machine was shared), frames per second, map size (MiB) and peak RSS (MiB).
std::vector<MetricColumnSpec> StandardMapColumns();

// The trajectory columns (cm, RMSE after SE(3) alignment, metrics.json's /ate_input and /ate):
// "input ATE", the poses the mapper was given (the dataset's pose source, the same for every
// method of a dataset), and "keyframe ATE", a pose-graph mapper's keyframes after its last
// optimisation (a dash for mappers without keyframes).
std::vector<MetricColumnSpec> StandardTrajectoryColumns();

// One table row's runs: its keys and, per seed, the flattened metrics of that run
// (FlattenMetricsJson).
struct RunGroup {
  std::vector<std::string> keys;
  std::vector<std::vector<std::pair<std::string, double>>> seeds;
};

// One run of a method for a method-only table: its dataset, seed and flattened metrics.
struct DatasetSeedRun {
  std::string dataset;
  std::string seed;
  std::vector<std::pair<std::string, double>> metrics;
};

// The row of a method over several datasets (table rows: method): per seed, every metric is
// the mean over the datasets of that seed's runs (a macro average, each dataset weighted
// equally), so the row's ± is the spread over seeds alone, not over datasets. A metric missing
// or NaN on one dataset is missing for that seed. Throws InputError naming the method, the seed
// and the dataset when the seeds do not all cover the same datasets (an incomplete matrix
// cannot be averaged fairly).
RunGroup AverageSeedsOverDatasets(const std::string& method,
                                  const std::vector<DatasetSeedRun>& runs);

// A pointer missing from a seed's metrics is a missing value (NaN) for that seed, so a column
// that a method does not produce shows a dash rather than failing.
ResultsTable BuildResultsTable(const std::vector<std::string>& key_headers,
                               const std::vector<MetricColumnSpec>& columns,
                               const std::vector<RunGroup>& groups);

}  // namespace reefmap
