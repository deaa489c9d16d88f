#pragma once
// `reefmap run`: every (dataset, method, seed) of an experiment config, into the fixed layout
// runs/<experiment>/<dataset>/<method>/<seed>/ holding config.resolved.yaml, metrics.json,
// timings.csv, map.ply and log.txt. Generated datasets are rendered once per (spec, overrides,
// seed) into runs/.cache/ and reused. Completed runs whose resolved config is unchanged are
// skipped; each run is staged and renamed, so a crash or Ctrl-C loses only the runs in flight.

#include <filesystem>
#include <map>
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
  int threads = 0;              // threads per run; 0 = ThreadsPerJob(jobs) (core/parallelism.h)
  Shard shard;                  // this process runs shard i of N
  bool replace_changed = false; // re-run complete runs whose resolved config differs
  bool show_progress = true;
};

struct RunnerSummary {
  std::size_t total = 0;      // runs in this shard
  std::size_t skipped = 0;    // complete with the same config
  std::size_t completed = 0;  // run now
  std::size_t done_elsewhere = 0;  // completed by another process while this one ran
  std::vector<std::string> failures;  // "<run folder>: <reason>"
  // "dataset <name>: <note>" for what runs of that dataset could not score (e.g. a label-free
  // recording: no semantic metrics), each line once however many runs gave it.
  std::set<std::string> notes;
  std::size_t datasets_generated = 0;  // rendered into runs/.cache/ by this process
  std::size_t datasets_reused = 0;     // found there (or an existing sequence)
  std::size_t stale_removed = 0;       // staging folders of dead processes deleted
  bool interrupted = false;            // a stop was requested (interrupt.h)
  std::vector<std::string> interrupted_work;  // what was in progress and removed
  double seconds = 0.0;
};

// Runs the runs of options.shard that are not complete yet. Before anything runs it checks the
// whole matrix (preflight.h) and throws InputError naming the config's file and line, and it
// throws when a complete run of a different config sits in a run folder and replace_changed is
// off. Two processes on one runs folder (two shards, or the same command twice) cooperate: a
// dataset is rendered once, a run is computed by whichever process locks it first (the other
// waits for it at the end and counts it done_elsewhere), and staging folders of dead processes
// are deleted. A stop request (interrupt.h) ends the sweep after removing the run in progress;
// complete runs stay and the next call resumes.
RunnerSummary RunExperiment(const ExperimentConfig& config, const RunnerOptions& options);

// The sequence folder a run maps: the existing sequence, or the cached generated one (rendered
// now if missing, under the cache entry's lock: a second process waits and reuses it).
// `generated` (optional) tells whether this call rendered it.
std::filesystem::path PrepareDataset(const DatasetSpec& dataset, std::uint64_t seed,
                                     const std::filesystem::path& runs_root, bool show_progress,
                                     bool* generated = nullptr);

// Executes one run into its folder (staged and renamed). Its notes (metrics it could not score
// on this sequence and why) go to log.txt and are appended to `notes` when given; its run.json
// records its wall time and `threads`, the threads its parallel regions were given. With
// `alone_in_process` (no other run maps in this process meanwhile), /runtime/peak_rss_bytes is
// the process's peak while this run mapped (ResetPeakRss at its start); otherwise the peak is
// shared with the other runs and is recorded as not measured (null), with a note.
void ExecuteRun(const RunSpec& run, const std::filesystem::path& sequence,
                const std::filesystem::path& runs_root, bool replace_existing,
                std::vector<std::string>* notes = nullptr, int threads = 1,
                bool alone_in_process = true);

// What a `reefmap run` is about to do, before it starts: the matrix, this shard's part of it,
// and the CPU time of the runs still to do, estimated from the run.json timings of complete
// runs already in the runs folder (an earlier sweep, another shard, a run of a changed config):
// a run to do costs what its own folder's earlier run cost, else the mean of the same method on
// the same dataset (other seeds), else the mean of the same method on any dataset; runs with
// none of these are counted as untimed. CPU time is wall time × threads held, which is what a
// scheduler charges an allocation.
struct SweepPlan {
  std::size_t matrix_runs = 0;  // the whole config
  std::size_t shard_runs = 0;   // this shard
  std::size_t complete = 0;     // of the shard's: complete with the same config (skipped)
  std::size_t to_run = 0;       // of the shard's: missing, or changed and to be replaced
  std::size_t timed = 0;        // of to_run: with an estimate
  double estimated_cpu_s = 0.0; // sum of the estimates of the timed runs
  std::size_t earlier_timings = 0;  // timed complete runs the estimate is drawn from
};
SweepPlan PlanSweep(const ExperimentConfig& config, const RunnerOptions& options);

// One line for the terminal, e.g. "comparison: 351 runs; shard 2/8: 44 runs (12.5 %), 4
// complete, 40 to run; estimated CPU time 3.1 h, from 40 earlier runs' timings" (with "for k of
// them (m without an earlier timing)" when some runs have no estimate).
std::string DescribeSweepPlan(const std::string& experiment, const Shard& shard,
                              const SweepPlan& plan);

// Executes one run of an external method (MethodSpec::external): nothing is mapped; the run's
// files are scored (map_input.h ScoreMapFiles) into the same layout: config.resolved.yaml,
// metrics.json (with "input": what was read), map.ply (the elements as scored; a mesh's
// surface samples), trajectory.tum (when given, as scored: with the time offset), log.txt.
void ExecuteExternalRun(const RunSpec& run, const std::filesystem::path& sequence,
                        const std::filesystem::path& runs_root, bool replace_existing,
                        std::vector<std::string>* notes = nullptr, int threads = 1,
                        bool alone_in_process = true);

// Before anything runs: every external run's files must exist — an InputError lists each
// missing file once, with the runs it belongs to — and each run gets the fingerprint of its
// files (ExternalSpec::inputs_hash), so that a changed file makes its complete run stale. With
// `unreadable`, missing files are no error: the ids of the runs that need them go there.
void PrepareExternalInputs(std::vector<RunSpec>* runs, std::set<std::string>* unreadable = nullptr);

// A results table over every complete run below the given folders, mean ± std over seeds: one
// row per (dataset, method), best per dataset in bold; with spec.rows = "method" one row per
// method whose value per seed is the mean over the datasets (AverageSeedsOverDatasets), so its
// ± is the spread over seeds; methods must cover the same datasets and every seed every dataset
// (InputError otherwise). Columns: spec.columns, or DefaultTableColumns().
// With `only_runs` (ExpectedRuns(config), by run id "<experiment>/<dataset>/<method>/<seed>"),
// runs not in the map are left out (a config's current matrix, not folders of an earlier
// sweep), and so are runs of a matrix id that are of another config: their run.json records
// another hash (an option changed since they ran), or their config.resolved.yaml holds a mapper
// or semantics option that today's defaults resolve differently (ChangedDefaults). Averaging them with
// current runs would mix two configs in one cell. Their ids go to `left_out` when it is not null.
// Thrown by CollectResultsTable when a method table (rows: method) of a config's matrix lacks
// some of its runs (another shard, or a failed run): the table waits, nothing is wrong.
class IncompleteTableError : public InputError {
 public:
  using InputError::InputError;
};

// What a config expects of one of its runs.
struct ExpectedRun {
  std::string hash;          // of its resolved config; empty: any (an external run's files are missing)
  CurrentDefaults defaults;  // what its options resolve to today (ChangedDefaults)
};

// `builds`, when not null, counts the tabled runs by the build that made them (ReadRunCommit;
// "" for runs that predate the record).
ResultsTable CollectResultsTable(const std::vector<std::filesystem::path>& run_folders,
                                 const TableSpec& spec = {},
                                 const std::map<std::string, ExpectedRun>* only_runs = nullptr,
                                 std::vector<std::string>* left_out = nullptr,
                                 std::map<std::string, std::size_t>* builds = nullptr);

// The ids of `config`'s runs with what each is expected to be, for CollectResultsTable.
std::map<std::string, ExpectedRun> ExpectedRuns(const ExperimentConfig& config);

// "note: …" lines for runs CollectResultsTable left out as runs of another config (empty: none).
std::string DescribeLeftOutRuns(const std::vector<std::string>& left_out);

// A "note: …" line when the tabled runs (CollectResultsTable's `builds`) come from more than one
// build, or from a build with uncommitted changes: which builds and how many runs each, so that a
// published table says which code made its numbers (empty otherwise).
std::string DescribeBuilds(const std::map<std::string, std::size_t>& builds);

}  // namespace reefmap
