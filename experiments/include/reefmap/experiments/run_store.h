#pragma once
// The fixed run layout runs/<experiment>/<dataset>/<method>/<seed>/ and its guarantees:
// a run is written into a hidden staging folder and renamed into place when complete, so a
// folder at the final path is always a complete run; its run.json records the hash of the
// resolved config, so a re-run skips it when nothing changed and refuses to mix results of
// different configs.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "reefmap/datasets/io/file_lock.h"
#include "reefmap/datasets/io/staged_folder.h"
#include "reefmap/experiments/experiment_config.h"
#include "reefmap/experiments/mapper_registry.h"

namespace reefmap {

enum class RunState {
  kMissing,          // not run yet
  kComplete,         // complete, same resolved config: skip
  kDifferentConfig,  // complete, but from a different resolved config
};

// State of `run` under `root` (e.g. "runs"). A run folder is complete when it holds run.json.
// The hash covers the config as written, so a run whose hash matches is still of a different
// config when the mapper's defaults moved since it ran: its config.resolved.yaml then holds an
// option value that the same options resolve differently today (ChangedMapperOptions); those
// are listed in *changed_options ("fusion.max_normal_angle_deg 30 → 60").
RunState InspectRun(const std::filesystem::path& root, const RunSpec& run,
                    std::string* hash_on_disk = nullptr, std::string* changed_options = nullptr);

// The leaves of `stored` (a run's resolved mapper options) whose value `current` (the same
// options resolved today) holds differently, as "key stored → current", sorted. Keys either
// side lacks are not differences: an option added since a run takes the default that keeps the
// old behaviour, and one removed no longer exists to differ.
std::vector<std::string> ChangedMapperOptions(const YAML::Node& stored, const YAML::Node& current);

// The run's mapper options resolved with today's defaults (an empty map for an external run).
YAML::Node CurrentMapperOptions(const RunSpec& run);

// What a run of `run`'s method would resolve today, to compare with what a stored run resolved.
struct CurrentDefaults {
  YAML::Node mapper_options;  // CurrentMapperOptions; null: not compared
  YAML::Node semantics;       // the method's semantics block as written
  OptionsSource source;       // for ResolveSemanticOptions' messages
  bool external = false;      // an external method: nothing is resolved
};
CurrentDefaults CurrentDefaultsOf(const RunSpec& run);

// The options of a run's stored method block (config.resolved.yaml's `method`) that today's
// defaults resolve differently (ChangedMapperOptions): its mapper options against
// `current.mapper_options`, and its semantics against the method's block resolved today for the
// classes the run had (ResolveSemanticOptions), those prefixed "semantics.". A semantics block
// today's code rejects is not compared (preflight reports it); nor is one of a run without
// classes.
std::vector<std::string> ChangedDefaults(const YAML::Node& stored_method, const CurrentDefaults& current);


// How long a run took, recorded in its run.json so later sweeps can estimate their cost.
struct RunTiming {
  double wall_s = 0.0;  // the run's wall time: mapping, evaluation and writing
  int threads = 1;      // threads its parallel regions could use (cores it held)
};

// A run being written. Files go to folder(), which starts with config.resolved.yaml; Commit()
// writes run.json (config hash, and the timing when given) and renames the staging folder to
// the final path. An existing run there is replaced only when `replace_existing` was given.
// Destroying an uncommitted RunStaging removes what it wrote.
class RunStaging {
 public:
  RunStaging(const std::filesystem::path& root, const RunSpec& run, bool replace_existing = false);

  const std::filesystem::path& folder() const { return staging_.path(); }
  const std::filesystem::path& final_folder() const { return staging_.final_path(); }
  void Commit(const RunTiming* timing = nullptr);

 private:
  StagedFolder staging_;
  std::string hash_;
};

// The lock a process holds while it computes `run` (runs/<exp>/<dataset>/<method>/.<seed>.lock,
// never deleted): two processes on one runs folder never compute one run at the same time, and
// a killed process's lock is gone with it. TryLockRun returns nullopt when another holds it.
std::optional<FileLock> TryLockRun(const std::filesystem::path& root, const RunSpec& run);
FileLock LockRun(const std::filesystem::path& root, const RunSpec& run);

// "i/N" with 1 ≤ i ≤ N; throws InputError otherwise.
struct Shard {
  int index = 1;
  int count = 1;
};
Shard ParseShard(const std::string& text);

// The runs of shard i/N: every N-th run of the stable matrix order, starting at i − 1, so the
// union of all shards is the full matrix and no run is in two shards.
std::vector<RunSpec> SelectShard(const std::vector<RunSpec>& runs, const Shard& shard);

// The timing a complete run's run.json records; false when it records none (runs written
// before timings were kept) or the file is unreadable.
bool ReadRunTiming(const std::filesystem::path& run_folder, RunTiming* timing);

// The resolved-config hash a complete run's run.json records; empty when it records none or the
// file is unreadable.
std::string ReadRunHash(const std::filesystem::path& run_folder);

// The commit of the build that made a complete run (run.json's reefmap_commit, BuildCommit() of
// that binary); empty when the run predates the field or the file is unreadable.
std::string ReadRunCommit(const std::filesystem::path& run_folder);

// Every complete run folder (one holding run.json) below `root`.
std::vector<std::filesystem::path> FindCompleteRuns(const std::filesystem::path& root);

// The config.resolved.yaml of a run folder, read with the strict loader (yaml_load.h): a missing,
// malformed or duplicate-keyed file is an InputError naming the file and line.
YAML::Node LoadRunConfig(const std::filesystem::path& run_folder);

}  // namespace reefmap
