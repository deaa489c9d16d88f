// reefmap run <experiment.yaml>: the matrix of datasets × methods × seeds, then its table.
// reefmap table <runs folder>…: the table of complete runs (merging shards).

#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "commands/commands.h"
#include "reefmap/core/parallelism.h"
#include "reefmap/experiments/load_monitor.h"
#include "reefmap/datasets/io/output_path.h"
#include "reefmap/experiments/interrupt.h"
#include "reefmap/experiments/limits.h"
#include "reefmap/experiments/mapper_registry.h"
#include "reefmap/datasets/io/tum_files.h"
#include "reefmap/experiments/mission_table.h"
#include "reefmap/experiments/runner.h"

namespace reefmap::cli {
namespace {

TableFormat TableFormatFromName(const std::string& name) {
  TableFormat format = TableFormat::kMarkdown;
  ParseEnum(name, &format).ThrowIfError();
  return format;
}

struct RunArgs {
  std::string config;
  std::string runs = "runs";
  int jobs = 1;
  int threads = 0;
  std::string shard = "1/1";
  std::string format = "md";
  bool replace_changed = false;
  bool quiet = false;
  bool dry_run = false;
  std::vector<std::string> limits;
};

struct TableArgs {
  std::vector<std::string> folders;
  std::string format = "md";
  std::string out;
  std::string config;  // optional: its table block (rows, metrics)
  std::string name;    // macros: the table's name in \reefmapvalue{name}{…}{…}
  bool missions = false;  // the folders are `reefmap simulate` outputs
};

// A column no run has a value for is almost always a pointer or threshold that does not exist
// (e.g. completeness@2cm with evaluation.geometry.thresholds_m lacking 0.02): say so.
void NoteEmptyColumns(const ResultsTable& table) {
  for (std::size_t c = 0; c < table.columns.size(); ++c) {
    bool any = false;
    for (const TableRow& row : table.rows) {
      for (double v : row.values[c]) any = any || std::isfinite(v);
    }
    if (!any && !table.rows.empty()) {
      std::fprintf(stderr, "note: column '%s' has no value in any run (not in their metrics.json)\n",
                   table.columns[c].name.c_str());
    }
  }
}

// The notes beside a results table, on stderr: runs left out as another config, the builds the
// tabled runs come from, and columns without any value.
void PrintTableNotes(const ResultsTable& table, const std::vector<std::string>& left_out,
                     const std::map<std::string, std::size_t>& builds) {
  std::fputs(DescribeLeftOutRuns(left_out).c_str(), stderr);
  std::fputs(DescribeBuilds(builds).c_str(), stderr);
  NoteEmptyColumns(table);
}

int RunRun(const RunArgs& a) {
  SetLimitsFromCommandLine(a.limits);
  InstallInterruptHandlers();
  ProtectInputPath(a.config);
  const ExperimentConfig config = LoadExperimentConfig(a.config, MapperNames());
  RunnerOptions options;
  options.runs_root = a.runs;
  options.jobs = a.jobs;
  options.threads = a.threads;
  options.shard = ParseShard(a.shard);
  options.replace_changed = a.replace_changed;
  options.show_progress = !a.quiet;
  // Before anything runs: how much there is, and what it will cost (for a scheduler's time limit).
  std::fprintf(stderr, "%s\n",
               DescribeSweepPlan(config.experiment, options.shard, PlanSweep(config, options)).c_str());
  if (a.dry_run) return kExitOk;
  LoadMonitor load;
  const RunnerSummary s = RunExperiment(config, options);
  const double max_load = load.Stop();
  if (s.stale_removed > 0) {
    std::fprintf(stderr, "note: removed %zu unfinished folder(s) left by processes that died\n",
                 s.stale_removed);
  }
  std::fprintf(stderr, "%s: %zu runs in shard %s: %zu run, %zu skipped (complete), %zu failed; %.1f s\n",
               config.experiment.c_str(), s.total, a.shard.c_str(), s.completed, s.skipped,
               s.failures.size(), s.seconds);
  for (const std::string& n : s.notes) std::cerr << "note: " << n << "\n";
  if (s.done_elsewhere > 0) {
    std::fprintf(stderr, "note: %zu run(s) were completed by another process on %s meanwhile\n",
                 s.done_elsewhere, a.runs.c_str());
  }
  std::fprintf(stderr, "datasets: %zu generated, %zu reused\n", s.datasets_generated, s.datasets_reused);
  if (s.completed > 0) {
    if (const auto warning = LoadWarning(max_load, HardwareThreads())) {
      std::fprintf(stderr, "%s\n", warning->c_str());
    }
  }
  for (const std::string& f : s.failures) std::cerr << "failed: " << f << "\n";
  if (s.interrupted) {
    std::string what;
    for (const std::string& w : s.interrupted_work) what += (what.empty() ? "" : ", ") + w;
    std::fprintf(stderr,
                 "stopped: interrupted%s%s; nothing half-written is left, the %zu complete run(s) "
                 "are kept; run the same command again to resume\n",
                 what.empty() ? "" : "; removed the unfinished ", what.c_str(),
                 s.completed + s.skipped);
    return kExitInterrupted;
  }
  const std::map<std::string, ExpectedRun> ids = ExpectedRuns(config);
  std::vector<std::string> left_out;
  std::map<std::string, std::size_t> builds;
  const int status = s.failures.empty() ? kExitOk : kExitInputError;
  if (FindCompleteRuns(options.runs_root / config.experiment).empty()) {
    std::fprintf(stderr, "note: no complete run of %s to tabulate\n", config.experiment.c_str());
    return status;
  }
  ResultsTable table;
  try {
    table = CollectResultsTable({options.runs_root / config.experiment}, config.table, &ids,
                                &left_out, &builds);
  } catch (const IncompleteTableError& e) {
    // A method table averages over the whole matrix: one shard, or a run that failed, cannot
    // fill it. The runs themselves are fine; the table waits for the rest. Any other error
    // (an unreadable metrics.json, …) still fails the command.
    std::fprintf(stderr,
                 "note: no table yet: %s\nnote: once every shard has run, `reefmap table <runs "
                 "folders…> --config %s` prints it\n",
                 e.what(), a.config.c_str());
    return status;
  }
  PrintTableNotes(table, left_out, builds);
  std::cout << RenderTable(table, TableFormatFromName(a.format));
  return status;
}

int RunTable(const TableArgs& a) {
  std::vector<std::filesystem::path> folders(a.folders.begin(), a.folders.end());
  TableSpec spec;
  std::string name = a.name;
  // With a config: its matrix only, and only runs of its current resolved configs.
  std::optional<std::map<std::string, ExpectedRun>> matrix;
  if (!a.config.empty()) {
    const ExperimentConfig config = LoadExperimentConfig(a.config, MapperNames());
    spec = config.table;
    matrix = ExpectedRuns(config);
    if (name.empty()) name = config.experiment;
  }
  if (name.empty()) name = std::filesystem::path(a.folders.front()).lexically_normal().filename().string();
  if (name.empty()) name = std::filesystem::path(a.folders.front()).lexically_normal().parent_path().filename().string();
  if (a.missions && !a.config.empty()) throw InputError("--missions takes no --config");
  std::vector<std::string> left_out;
  std::map<std::string, std::size_t> builds;
  const ResultsTable table =
      a.missions ? CollectMissionTable(folders)
                 : CollectResultsTable(folders, spec, matrix ? &*matrix : nullptr, &left_out, &builds);
  PrintTableNotes(table, left_out, builds);
  const std::string text = a.format == "macros" ? RenderLatexMacros(table, name)
                                                : RenderTable(table, TableFormatFromName(a.format));
  if (a.out.empty()) {
    std::cout << text;
  } else {
    WriteFileAtomically(a.out, text);
    std::fprintf(stderr, "written %s\n", a.out.c_str());
  }
  return kExitOk;
}

}  // namespace

void RegisterRunCommand(CLI::App& app, int* exit_code) {
  auto a = std::make_shared<RunArgs>();
  CLI::App* cmd = app.add_subcommand(
      "run", "Run an experiment config: every dataset × method × seed, then print the table");
  cmd->add_option("config", a->config, "Experiment YAML (see experiments/configs/)")->required();
  cmd->add_option("--runs", a->runs, "Root of runs/<experiment>/<dataset>/<method>/<seed>/")
      ->capture_default_str();
  cmd->add_option("--jobs", a->jobs, "Runs in parallel")->check(CLI::PositiveNumber)->capture_default_str();
  cmd->add_option("--threads", a->threads,
                  "Threads per run (0 = the cores, or OMP_NUM_THREADS if set, divided among the "
                  "--jobs; give 1 to each of several shard processes sharing a machine); no "
                  "result but the timings depends on it")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--shard", a->shard, "Run shard i of N (e.g. a Slurm array index), as i/N")
      ->capture_default_str();
  cmd->add_option("--format", a->format, "Table format")
      ->check(CLI::IsMember(EnumChoices<TableFormat>()))
      ->capture_default_str();
  cmd->add_flag("--replace-changed", a->replace_changed,
                "Re-run complete runs whose resolved config changed (default: refuse)");
  cmd->add_flag("--quiet", a->quiet, "No progress bars");
  cmd->add_flag("--dry-run", a->dry_run,
                "Print the number of runs, this shard's share and the estimated CPU time, then stop");
  AddLimitOption(cmd, &a->limits);
  cmd->callback([a, exit_code] { *exit_code = RunRun(*a); });
}

void RegisterTableCommand(CLI::App& app, int* exit_code) {
  auto a = std::make_shared<TableArgs>();
  CLI::App* cmd = app.add_subcommand(
      "table", "Table of every complete run below the folders: mean ± std over seeds, best in bold");
  cmd->add_option("folders", a->folders, "Runs folders (e.g. runs/quickstart, or one per shard)")
      ->required();
  cmd->add_option("--format", a->format,
                  "md, tex, csv, or macros: every cell as a LaTeX macro for sentences "
                  "(\\reefmapvalue{name}{dataset/method}{column})")
      ->check(CLI::IsMember([] {
        std::vector<std::string> formats = EnumChoices<TableFormat>();
        formats.push_back("macros");
        return formats;
      }()))
      ->capture_default_str();
  cmd->add_option("--out", a->out, "Write to this file (atomically) instead of stdout");
  cmd->add_option("--config", a->config,
                  "Experiment YAML whose table block (rows, metrics) lays out the table");
  cmd->add_flag("--missions", a->missions,
                "The folders are `reefmap simulate` outputs: one row per mission with its "
                "navigation metrics");
  cmd->add_option("--name", a->name,
                  "macros: the table's name (default: the config's experiment, else the "
                  "folder's name)");
  cmd->callback([a, exit_code] { *exit_code = RunTable(*a); });
}

}  // namespace reefmap::cli
