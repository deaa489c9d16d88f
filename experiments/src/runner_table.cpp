#include "reefmap/experiments/runner.h"

#include <fstream>
#include <iterator>
#include <map>
#include <set>

#include "reefmap/eval/report/metrics_report.h"
#include "reefmap/eval/table/metric_columns.h"

// The results table over the complete runs below run folders (CollectResultsTable).

namespace reefmap {
namespace fs = std::filesystem;

std::map<std::string, ExpectedRun> ExpectedRuns(const ExperimentConfig& config) {
  std::vector<RunSpec> runs = config.Runs();
  // External methods' hashes include their input files; without the files, any hash goes.
  std::set<std::string> unreadable;
  PrepareExternalInputs(&runs, &unreadable);
  std::map<std::string, ExpectedRun> expected;
  for (const RunSpec& run : runs) {
    const std::string id = run.RelativeFolder().generic_string();
    expected[id] = {unreadable.count(id) ? std::string() : run.Hash(), CurrentDefaultsOf(run)};
  }
  return expected;
}

std::string DescribeLeftOutRuns(const std::vector<std::string>& left_out) {
  if (left_out.empty()) return {};
  return "note: left out " + std::to_string(left_out.size()) + " complete run(s) of another " +
         "config (an option, or a mapper or semantics default, changed since they ran), e.g. " + left_out.front() +
         "; `reefmap run <config> --replace-changed` re-runs them\n";
}

std::string DescribeBuilds(const std::map<std::string, std::size_t>& builds) {
  bool modified = false;
  for (const auto& [commit, count] : builds) {
    modified = modified || commit.find("+modified") != std::string::npos;
  }
  if (builds.size() < 2 && !modified) return {};
  std::string list;
  for (const auto& [commit, count] : builds) {
    list += (list.empty() ? "" : ", ") + (commit.empty() ? std::string("not recorded") : commit) +
            " (" + std::to_string(count) + ")";
  }
  std::string text = "note: the tabled runs come from " + std::to_string(builds.size()) +
                     (builds.size() == 1 ? " build" : " builds") + ", by commit (runs): " + list;
  if (modified) text += "; +modified: built with uncommitted changes";
  if (builds.count("")) text += "; not recorded: made before run.json recorded the build";
  if (builds.count("unknown")) text += "; unknown: built outside a git checkout or without git";
  return text + "\n";
}

ResultsTable CollectResultsTable(const std::vector<fs::path>& run_folders, const TableSpec& spec,
                                 const std::map<std::string, ExpectedRun>* only_runs,
                                 std::vector<std::string>* left_out,
                                 std::map<std::string, std::size_t>* builds) {
  const bool per_dataset = spec.rows != "method";
  std::map<std::pair<std::string, std::string>, RunGroup> groups;  // rows: dataset/method
  std::map<std::string, std::vector<DatasetSeedRun>> method_runs;  // rows: method
  std::set<std::string> seen;
  for (const fs::path& root : run_folders) {
    if (!fs::is_directory(root)) throw InputError(root.string() + ": runs folder not found");
    for (const fs::path& folder : FindCompleteRuns(root)) {
      YAML::Node config = LoadRunConfig(folder);
      const std::string dataset = config["dataset"]["name"].as<std::string>("?");
      const std::string method = config["method"]["name"].as<std::string>("?");
      const std::string id = config["experiment"].as<std::string>("?") + "/" + dataset + "/" +
                             method + "/" + config["seed"].as<std::string>("?");
      if (only_runs) {
        const auto expected = only_runs->find(id);
        if (expected == only_runs->end()) continue;  // not in the config's matrix
        const ExpectedRun& want = expected->second;
        const bool other_hash = !want.hash.empty() && ReadRunHash(folder) != want.hash;
        const bool other_defaults =
            !other_hash && !ChangedDefaults(config["method"], want.defaults).empty();
        if (other_hash || other_defaults) {
          if (left_out) left_out->push_back(id);
          continue;
        }
      }
      if (!seen.insert(id).second) continue;  // the same run merged from two shard copies
      if (builds) ++(*builds)[ReadRunCommit(folder)];
      std::ifstream in(folder / "metrics.json");
      const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      auto metrics = FlattenMetricsJson(text, (folder / "metrics.json").string());
      if (per_dataset) {
        RunGroup& g = groups[{dataset, method}];
        g.keys = {dataset, method};
        g.seeds.push_back(std::move(metrics));
      } else {
        // Datasets of different experiments are different datasets of the average.
        method_runs[method].push_back({config["experiment"].as<std::string>("?") + "/" + dataset,
                                       config["seed"].as<std::string>("?"), std::move(metrics)});
      }
    }
  }
  const std::vector<MetricColumnSpec> columns = spec.columns.empty() ? DefaultTableColumns() : spec.columns;
  std::vector<RunGroup> list;
  if (per_dataset) {
    for (auto& [key, g] : groups) list.push_back(std::move(g));
    ResultsTable table = BuildResultsTable({"dataset", "method"}, columns, list);
    table.group_key_count = 1;  // bold: the best method per dataset
    return table;
  }
  // A method row of a config's table averages over its whole matrix: every run must be there.
  if (only_runs) {
    std::size_t missing = 0;
    std::string first_missing;
    for (const auto& entry : *only_runs) {
      if (seen.count(entry.first) == 0 && missing++ == 0) first_missing = entry.first;
    }
    if (missing > 0) {
      throw IncompleteTableError("table rows: method averages over every run of the config, and " +
                       std::to_string(missing) + " of " + std::to_string(only_runs->size()) +
                       " are not here (e.g. " + first_missing + ")");
    }
  }
  // Method rows compare like with like only when every method covers the same datasets.
  std::set<std::string> first_datasets;
  for (const auto& [method, runs] : method_runs) {
    std::set<std::string> datasets;
    for (const DatasetSeedRun& run : runs) datasets.insert(run.dataset);
    if (list.empty()) first_datasets = datasets;
    if (datasets != first_datasets) {
      std::string only_one;  // a dataset one of the two methods lacks
      for (const std::string& d : datasets) {
        if (first_datasets.count(d) == 0) only_one = d + " (only " + method + ")";
      }
      for (const std::string& d : first_datasets) {
        if (datasets.count(d) == 0) only_one = d + " (only " + method_runs.begin()->first + ")";
      }
      throw InputError("table rows: method: methods " + method_runs.begin()->first + " and " +
                       method + " ran on different datasets, e.g. " + only_one +
                       "; use rows: dataset/method");
    }
    list.push_back(AverageSeedsOverDatasets(method, runs));
  }
  return BuildResultsTable({"method"}, columns, list);
}

}  // namespace reefmap
