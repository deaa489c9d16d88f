#pragma once
// `reefmap run`: every (dataset, method, seed) of an experiment config, into the fixed layout
// runs/<experiment>/<dataset>/<method>/<seed>/ holding config.resolved.yaml, metrics.json,
// timings.csv, map.ply and log.txt. Generated datasets are rendered once per (spec, overrides,
// seed) into runs/.cache/ and reused. Completed runs whose resolved config is unchanged are
// skipped; each run is staged and renamed, so a crash or Ctrl-C loses only the runs in flight.

#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "reefmap/eval/table/results_table.h"
#include "reefmap/experiments/experiment_config.h"
#include "reefmap/experiments/run_store.h"

namespace reefmap {

struct RunnerOptions {
  std::filesystem::path runs_root = "runs";
  int jobs = 1;                 // runs executed in parallel
  Shard shard;                  // this process runs shard i of N
  bool replace_changed = false; // re-run complete runs whose resolved config differs
  bool show_progress = true;
};

struct RunnerSummary {
  std::size_t total = 0;      // runs in this shard
  std::size_t skipped = 0;    // complete with the same config
  std::size_t completed = 0;  // run now
  std::vector<std::string> failures;  // "<run folder>: <reason>"
  // "dataset <name>: <note>" for what runs of that dataset could not score (e.g. a label-free
  // recording: no semantic metrics), each line once however many runs gave it.
  std::set<std::string> notes;
  double seconds = 0.0;
};

// Throws InputError before running anything when a complete run of a different config sits in
// a run folder and replace_changed is off.
RunnerSummary RunExperiment(const ExperimentConfig& config, const RunnerOptions& options);

// The sequence folder a run maps: the existing sequence, or the cached generated one (rendered
// now if missing).
std::filesystem::path PrepareDataset(const DatasetSpec& dataset, std::uint64_t seed,
                                     const std::filesystem::path& runs_root, bool show_progress);

// Executes one run into its folder (staged and renamed). Its notes (metrics it could not score
// on this sequence and why) go to log.txt and are appended to `notes` when given.
void ExecuteRun(const RunSpec& run, const std::filesystem::path& sequence,
                const std::filesystem::path& runs_root, bool replace_existing,
                std::vector<std::string>* notes = nullptr);

// Executes one run of an external method (MethodSpec::external): nothing is mapped; the run's
// files are scored (map_input.h ScoreMapFiles) into the same layout: config.resolved.yaml,
// metrics.json (with "input": what was read), map.ply (the elements as scored; a mesh's
// surface samples), trajectory.tum (when given, as scored: with the time offset), log.txt.
void ExecuteExternalRun(const RunSpec& run, const std::filesystem::path& sequence,
                        const std::filesystem::path& runs_root, bool replace_existing,
                        std::vector<std::string>* notes = nullptr);

// Before anything runs: every external run's files must exist — an InputError lists each
// missing file once, with the runs it belongs to — and each run gets the fingerprint of its
// files (ExternalSpec::inputs_hash), so that a changed file makes its complete run stale.
void PrepareExternalInputs(std::vector<RunSpec>* runs);

// A results table over every complete run below the given folders, mean ± std over seeds: one
// row per (dataset, method), best per dataset in bold; with spec.rows = "method" one row per
// method whose value per seed is the mean over the datasets (AverageSeedsOverDatasets), so its
// ± is the spread over seeds; methods must cover the same datasets and every seed every dataset
// (InputError otherwise). Columns: spec.columns, or DefaultTableColumns().
// With `only_runs`, runs whose "<experiment>/<dataset>/<method>/<seed>" is not in the set are
// left out (a config's current matrix, not stale folders of an earlier sweep).
// Thrown by CollectResultsTable when a method table (rows: method) of a config's matrix lacks
// some of its runs (another shard, or a failed run): the table waits, nothing is wrong.
class IncompleteTableError : public InputError {
 public:
  using InputError::InputError;
};

ResultsTable CollectResultsTable(const std::vector<std::filesystem::path>& run_folders,
                                 const TableSpec& spec = {},
                                 const std::set<std::string>* only_runs = nullptr);

// The ids of `config`'s runs, for CollectResultsTable's only_runs.
std::set<std::string> RunIds(const ExperimentConfig& config);

}  // namespace reefmap
