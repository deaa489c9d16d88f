#include "reefmap/experiments/runner.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <map>
#include <mutex>
#include <optional>
#include <thread>

#include "reefmap/core/parallelism.h"
#include "reefmap/datasets/io/file_lock.h"
#include "reefmap/datasets/io/output_path.h"
#include "reefmap/experiments/generate/generate_sequence.h"
#include "reefmap/experiments/generate/generator_spec.h"
#include "reefmap/experiments/interrupt.h"
#include "reefmap/experiments/preflight.h"
#include "reefmap/experiments/progress.h"

// The sweep over a config's runs (RunExperiment): its plan, its datasets rendered once into
// runs/.cache/ under a lock, the external methods' files checked, and the runs shared between
// worker threads and between processes by their locks.

namespace reefmap {
namespace fs = std::filesystem;

namespace {

// The lock of one cache entry (<entry>.lock beside it), held while it is rendered.
class CacheEntryLock {
 public:
  CacheEntryLock(const fs::path& entry, bool show_progress) {
    std::error_code ec;
    fs::create_directories(entry.parent_path(), ec);
    const fs::path file = entry.parent_path() / (entry.filename().string() + ".lock");
    std::optional<FileLock> lock = FileLock::TryAcquire(file);
    if (!lock) {
      if (show_progress) {
        std::fprintf(stderr, "waiting for another process that renders %s\n", entry.filename().c_str());
      }
      lock = FileLock::Acquire(file);
    }
    lock_ = std::move(lock);
  }

 private:
  std::optional<FileLock> lock_;
};

// Sets the process-wide limits for the lifetime of the object, then restores the previous ones.
class ScopedResourceLimits {
 public:
  explicit ScopedResourceLimits(const ResourceLimits& limits) : previous_(CurrentResourceLimits()) {
    SetResourceLimits(limits);
  }
  ~ScopedResourceLimits() { SetResourceLimits(previous_); }

 private:
  ResourceLimits previous_;
};

}  // namespace

fs::path PrepareDataset(const DatasetSpec& dataset, std::uint64_t seed, const fs::path& runs_root,
                        bool show_progress, bool* generated) {
  if (generated != nullptr) *generated = false;
  if (!dataset.sequence.empty()) return dataset.sequence;
  const GeneratorSpec spec = LoadGeneratorSpec(dataset.generate, dataset.overrides, seed);
  // The layout version keys the cache too: folders of an older layout are generated anew.
  YAML::Node key;
  key["spec"] = YAML::Clone(spec.resolved);
  key["layout"] = kGeneratedSequenceLayout;
  const fs::path folder = runs_root / ".cache" /
                          (dataset.name + "-seed" + std::to_string(seed) + "-" + StableHash(key));
  if (fs::exists(folder / "sequence.yaml")) return folder;  // committed folders are complete
  // One process renders a cache entry; another one waits for it and then reuses it.
  const CacheEntryLock lock(folder, show_progress);
  if (fs::exists(folder / "sequence.yaml")) return folder;
  GenerateOptions options;
  options.overwrite = true;
  options.show_progress = show_progress;
  GenerateSequence(spec, folder, options);
  if (generated != nullptr) *generated = true;
  return folder;
}

SweepPlan PlanSweep(const ExperimentConfig& config, const RunnerOptions& options) {
  SweepPlan plan;
  const std::vector<RunSpec> all = config.Runs();
  const std::vector<RunSpec> runs = SelectShard(all, options.shard);
  plan.matrix_runs = all.size();
  plan.shard_runs = runs.size();

  // Earlier timings below runs/<experiment>/<dataset>/<method>/<seed>/, by folder.
  struct Mean {
    double sum = 0.0;
    std::size_t n = 0;
    void Add(double v) { sum += v, ++n; }
  };
  std::map<std::string, double> by_folder;
  std::map<std::pair<std::string, std::string>, Mean> by_dataset_method;
  std::map<std::string, Mean> by_method;
  const fs::path root = options.runs_root / config.experiment;
  for (const fs::path& folder : FindCompleteRuns(root)) {
    RunTiming t;
    if (!ReadRunTiming(folder, &t)) continue;
    const fs::path rel = fs::relative(folder, root);
    std::vector<std::string> parts;
    for (const fs::path& p : rel) parts.push_back(p.string());
    if (parts.size() != 3) continue;  // not <dataset>/<method>/<seed>
    const double cpu_s = t.wall_s * t.threads;
    ++plan.earlier_timings;
    by_folder[rel.generic_string()] = cpu_s;
    by_dataset_method[{parts[0], parts[1]}].Add(cpu_s);
    by_method[parts[1]].Add(cpu_s);
  }

  for (const RunSpec& run : runs) {
    if (InspectRun(options.runs_root, run) == RunState::kComplete) {
      ++plan.complete;
      continue;
    }
    ++plan.to_run;
    const std::string dataset = run.dataset.name, method = run.method.name;
    double estimate = -1.0;
    if (const auto it = by_folder.find(dataset + "/" + method + "/" + std::to_string(run.seed));
        it != by_folder.end()) {
      estimate = it->second;
    } else if (const auto dm = by_dataset_method.find({dataset, method});
               dm != by_dataset_method.end()) {
      estimate = dm->second.sum / dm->second.n;
    } else if (const auto m = by_method.find(method); m != by_method.end()) {
      estimate = m->second.sum / m->second.n;
    }
    if (estimate >= 0.0) {
      ++plan.timed;
      plan.estimated_cpu_s += estimate;
    }
  }
  return plan;
}

namespace {

std::string Duration(double seconds) {
  char buffer[64];
  if (seconds < 120.0) {
    std::snprintf(buffer, sizeof(buffer), "%.0f s", seconds);
  } else if (seconds < 7200.0) {
    std::snprintf(buffer, sizeof(buffer), "%.1f min", seconds / 60.0);
  } else {
    std::snprintf(buffer, sizeof(buffer), "%.1f h", seconds / 3600.0);
  }
  return buffer;
}

}  // namespace

std::string DescribeSweepPlan(const std::string& experiment, const Shard& shard,
                              const SweepPlan& plan) {
  std::ostringstream out;
  out << experiment << ": " << plan.matrix_runs << " runs";
  if (shard.count > 1) {
    char share[32];
    std::snprintf(share, sizeof(share), "%.1f", plan.matrix_runs == 0 ? 0.0
                  : 100.0 * static_cast<double>(plan.shard_runs) / plan.matrix_runs);
    out << "; shard " << shard.index << "/" << shard.count << ": " << plan.shard_runs
        << " runs (" << share << " %)";
  }
  out << ", " << plan.complete << " complete, " << plan.to_run << " to run";
  if (plan.to_run == 0) return out.str();
  if (plan.timed == 0) {
    out << "; no earlier timings to estimate the CPU time from";
    return out.str();
  }
  out << "; estimated CPU time " << Duration(plan.estimated_cpu_s);
  if (plan.timed < plan.to_run) {
    out << " for " << plan.timed << " of them (" << plan.to_run - plan.timed
        << " without an earlier timing)";
  }
  out << ", from " << plan.earlier_timings << " earlier runs' timings";
  return out.str();
}

void PrepareExternalInputs(std::vector<RunSpec>* runs, std::set<std::string>* unreadable) {
  std::map<std::string, std::vector<std::string>> missing;  // file → the runs that need it
  for (RunSpec& run : *runs) {
    if (!run.method.external.enabled()) continue;
    std::vector<fs::path> files = {run.ExternalMap()};
    if (!run.method.external.trajectory.empty()) files.push_back(run.ExternalTrajectory());
    if (!run.method.external.class_map.empty()) files.push_back(run.method.external.class_map);
    std::string fingerprint;
    for (const fs::path& f : files) {
      if (!fs::is_regular_file(f)) {
        missing[f.string()].push_back(run.RelativeFolder().generic_string());
        continue;
      }
      std::ifstream in(f, std::ios::binary);
      YAML::Node content;
      content = std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      fingerprint += StableHash(content);
    }
    run.method.external.inputs_hash = fingerprint;
  }
  if (missing.empty()) return;
  if (unreadable) {
    for (const auto& entry : missing) unreadable->insert(entry.second.begin(), entry.second.end());
    return;
  }
  std::string text = std::to_string(missing.size()) + " file(s) of external methods not found:";
  for (const auto& [file, ids] : missing) {
    text += "\n  " + file + " (run" + (ids.size() > 1 ? "s " : " ");
    for (std::size_t i = 0; i < ids.size(); ++i) text += (i ? ", " : "") + ids[i];
    text += ")";
  }
  throw InputError(text);
}

RunnerSummary RunExperiment(const ExperimentConfig& config, const RunnerOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  RunnerSummary summary;
  const ScopedResourceLimits limits(config.limits);
  // Every dataset's spec and overrides, every method's options and every map's memory are
  // checked before anything runs, naming the config's lines.
  PreflightExperiment(config);
  PrepareRunsFolder(options.runs_root);
  summary.stale_removed = RemoveStaleStagingFolders(options.runs_root, true);
  std::vector<RunSpec> runs = SelectShard(config.Runs(), options.shard);
  summary.total = runs.size();
  PrepareExternalInputs(&runs);

  // Decide everything before running anything: a stale run folder is an error up front.
  std::vector<const RunSpec*> pending;
  for (const RunSpec& run : runs) {
    std::string on_disk, changed;
    switch (InspectRun(options.runs_root, run, &on_disk, &changed)) {
      case RunState::kComplete:
        ++summary.skipped;
        break;
      case RunState::kDifferentConfig:
        if (!options.replace_changed) {
          const std::string what =
              changed.empty() ? "of a different config (hash " + on_disk + ", this config " +
                                    run.Hash() + ")"
                              : "made with other defaults (" + changed + ")";
          throw InputError((options.runs_root / run.RelativeFolder()).string() +
                           ": holds a complete run " + what +
                           "; use --replace-changed to re-run it, or another runs folder");
        }
        pending.push_back(&run);
        break;
      case RunState::kMissing:
        pending.push_back(&run);
        break;
    }
  }

  // Datasets first, serially and once each.
  std::map<std::string, fs::path> sequences;
  for (const RunSpec* run : pending) {
    const std::string key = run->dataset.name + "#" + std::to_string(run->seed);
    if (sequences.count(key) == 0) {
      if (InterruptRequested()) {
        summary.interrupted = true;
        return summary;
      }
      bool generated = false;
      try {
        sequences[key] = PrepareDataset(run->dataset, run->seed, options.runs_root,
                                        options.show_progress, &generated);
      } catch (const InterruptedError&) {
        summary.interrupted = true;
        summary.interrupted_work.push_back("dataset " + run->dataset.name + " (seed " +
                                           std::to_string(run->seed) + ")");
        return summary;
      }
      ++(generated ? summary.datasets_generated : summary.datasets_reused);
    }
  }
  {
    std::vector<RunSpec> pending_runs;
    for (const RunSpec* run : pending) pending_runs.push_back(*run);
    PreflightMappers(config, pending_runs, sequences);
  }

  ProgressBar progress(config.experiment, pending.size(), options.show_progress);
  std::atomic<std::size_t> next{0};
  std::mutex mutex;
  std::vector<const RunSpec*> deferred;  // locked by another process when their turn came
  const int jobs = std::max(1, std::min<int>(options.jobs, static_cast<int>(pending.size())));
  const int threads_per_run = options.threads > 0 ? options.threads : ThreadsPerJob(jobs);
  // Runs `run` under its lock: a run another process completed meanwhile is not redone.
  auto execute_locked = [&](const RunSpec& run) {
    std::string on_disk;
    const RunState state = InspectRun(options.runs_root, run, &on_disk);
    if (state == RunState::kComplete || (state == RunState::kDifferentConfig && !options.replace_changed)) {
      std::lock_guard<std::mutex> lock(mutex);
      if (state == RunState::kComplete) {
        ++summary.done_elsewhere;
      } else {
        summary.failures.push_back(run.RelativeFolder().string() +
                                   ": another process wrote a run of a different config (hash " +
                                   on_disk + ") while this one waited");
      }
      return;
    }
    std::vector<std::string> notes;
    const auto execute = run.method.external.enabled() ? ExecuteExternalRun : ExecuteRun;
    execute(run, sequences.at(run.dataset.name + "#" + std::to_string(run.seed)),
            options.runs_root, options.replace_changed, &notes, threads_per_run, jobs == 1);
    std::lock_guard<std::mutex> lock(mutex);
    ++summary.completed;
    for (const std::string& n : notes) summary.notes.insert("dataset " + run.dataset.name + ": " + n);
  };
  auto attempt = [&](const RunSpec& run, bool wait) {
    try {
      std::optional<FileLock> lock = TryLockRun(options.runs_root, run);
      if (!lock && !wait) {
        std::lock_guard<std::mutex> guard(mutex);
        deferred.push_back(&run);
        return false;
      }
      if (!lock) lock = LockRun(options.runs_root, run);
      execute_locked(run);
    } catch (const InterruptedError&) {
      std::lock_guard<std::mutex> guard(mutex);
      summary.interrupted = true;
      summary.interrupted_work.push_back("run " + run.RelativeFolder().generic_string());
    } catch (const std::bad_alloc&) {
      std::lock_guard<std::mutex> guard(mutex);
      summary.failures.push_back(run.RelativeFolder().string() +
                                 ": out of memory (the run's map or its evaluation did not fit)");
    } catch (const std::exception& e) {
      std::lock_guard<std::mutex> guard(mutex);
      summary.failures.push_back(run.RelativeFolder().string() + ": " + e.what());
    }
    return true;
  };
  auto worker = [&] {
    // Each concurrent run gets its share of the cores; a parallel loop never waits for a helper
    // that another process holds (core/parallelism.h).
    ConfigureParallelismForThisThread(threads_per_run);
    for (std::size_t i = next++; i < pending.size(); i = next++) {
      if (InterruptRequested()) break;
      if (attempt(*pending[i], false)) progress.Advance();
    }
    // Then the runs other processes were computing: wait for each, and redo it only when that
    // process died before completing it.
    for (;;) {
      const RunSpec* run = nullptr;
      {
        std::lock_guard<std::mutex> guard(mutex);
        if (deferred.empty() || InterruptRequested()) break;
        run = deferred.back();
        deferred.pop_back();
      }
      attempt(*run, true);
      progress.Advance();
    }
  };
  std::vector<std::thread> threads;
  for (int j = 1; j < jobs; ++j) threads.emplace_back(worker);
  worker();
  for (auto& t : threads) t.join();
  if (InterruptRequested()) summary.interrupted = true;
  summary.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

}  // namespace reefmap
