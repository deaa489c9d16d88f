#include "reefmap/experiments/run_store.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "reefmap/core/status.h"
#include "reefmap/core/version.h"
#include "reefmap/datasets/io/yaml_load.h"
#include "reefmap/experiments/build_info.h"
#include "reefmap/experiments/mapper_registry.h"

namespace reefmap {
namespace fs = std::filesystem;

namespace {

constexpr const char* kRunFile = "run.json";

// run.json's string field `key`; empty when absent, not a string or the file is unreadable.
std::string ReadRunField(const fs::path& folder, const char* key) {
  std::ifstream in(folder / kRunFile);
  if (!in) return {};
  try {
    const nlohmann::json j = nlohmann::json::parse(in);
    const auto it = j.find(key);
    return it != j.end() && it->is_string() ? it->get<std::string>() : std::string();
  } catch (const nlohmann::json::exception&) {
    return {};
  }
}

void CollectChanged(const YAML::Node& stored, const YAML::Node& current, const std::string& prefix,
                    std::vector<std::string>* out) {
  // A key a stored file lacks reads as an invalid node from a const parent: nothing to compare.
  if (!stored || !current || !stored.IsMap() || !current.IsMap()) return;
  for (const auto& entry : stored) {
    const std::string key = entry.first.as<std::string>();
    const YAML::Node now = current[key];
    if (!now) continue;  // removed since
    const YAML::Node& then = entry.second;
    if (then.IsMap()) {
      CollectChanged(then, now, prefix + key + ".", out);
    } else if (YAML::Dump(then) != YAML::Dump(now)) {
      out->push_back(prefix + key + " " + YAML::Dump(then) + " → " + YAML::Dump(now));
    }
  }
}

// ChangedDefaults between the run folder's config.resolved.yaml and `current`, joined with
// "; " (empty: none, or the folder has no readable resolved config: the hash decides alone).
std::string DescribeChangedDefaults(const fs::path& run_folder, const CurrentDefaults& current) {
  YAML::Node stored;
  try {
    stored = LoadRunConfig(run_folder)["method"];
  } catch (const std::exception&) {
    return {};
  }
  std::string text;
  for (const std::string& c : ChangedDefaults(stored, current)) {
    text += (text.empty() ? "" : "; ") + c;
  }
  return text;
}

OptionsSource SourceOf(const RunSpec& run) {
  return {run.dataset.generate, "methods[" + run.method.name + "]."};
}

}  // namespace

std::string ReadRunHash(const fs::path& folder) { return ReadRunField(folder, "config_hash"); }

std::string ReadRunCommit(const fs::path& folder) { return ReadRunField(folder, "reefmap_commit"); }

std::vector<std::string> ChangedMapperOptions(const YAML::Node& stored, const YAML::Node& current) {
  std::vector<std::string> out;
  CollectChanged(stored, current, "", &out);
  std::sort(out.begin(), out.end());
  return out;
}

YAML::Node CurrentMapperOptions(const RunSpec& run) {
  if (run.method.external.enabled()) return YAML::Node(YAML::NodeType::Map);
  return ResolveMapperOptions(run.method.mapper, run.method.options, SourceOf(run),
                              run.method.source_where);
}

CurrentDefaults CurrentDefaultsOf(const RunSpec& run) {
  CurrentDefaults current;
  current.external = run.method.external.enabled();
  current.semantics = run.method.semantics;
  current.source = SourceOf(run);
  try {
    current.mapper_options = CurrentMapperOptions(run);
  } catch (const InputError&) {
    // Options today's mapper rejects: preflight reports them; the hash decides.
  }
  return current;
}

std::vector<std::string> ChangedDefaults(const YAML::Node& stored_method, const CurrentDefaults& current) {
  std::vector<std::string> out;
  if (current.external || !stored_method || !stored_method.IsMap()) return out;
  if (current.mapper_options) out = ChangedMapperOptions(stored_method["options"], current.mapper_options);
  YAML::Node semantics;
  try {
    semantics = ResolveSemanticOptions(current.semantics, stored_method["semantics"], current.source);
  } catch (const InputError&) {
    return out;
  } catch (const YAML::Exception&) {
    return out;  // a stored block this code cannot read (hand-edited): the hash decides
  }
  if (semantics) {
    for (const std::string& c : ChangedMapperOptions(stored_method["semantics"], semantics)) {
      out.push_back("semantics." + c);
    }
  }
  return out;
}

RunState InspectRun(const fs::path& root, const RunSpec& run, std::string* hash_on_disk,
                    std::string* changed_options) {
  const fs::path folder = root / run.RelativeFolder();
  if (!fs::exists(folder / kRunFile)) return RunState::kMissing;
  const std::string hash = ReadRunHash(folder);
  if (hash_on_disk != nullptr) *hash_on_disk = hash;
  if (hash != run.Hash()) return RunState::kDifferentConfig;
  const std::string changed = DescribeChangedDefaults(folder, CurrentDefaultsOf(run));
  if (changed_options != nullptr) *changed_options = changed;
  return changed.empty() ? RunState::kComplete : RunState::kDifferentConfig;
}

RunStaging::RunStaging(const fs::path& root, const RunSpec& run, bool replace_existing)
    : staging_(root / run.RelativeFolder(), replace_existing), hash_(run.Hash()) {
  const fs::path file = staging_.path() / "config.resolved.yaml";
  std::ofstream out(file);
  out << YAML::Dump(run.Resolved()) << "\n";
  out.flush();
  if (!out) throw InputError(file.string() + ": write failed");
}

void RunStaging::Commit(const RunTiming* timing) {
  nlohmann::json j;
  j["config_hash"] = hash_;
  j["status"] = "complete";
  j["reefmap_version"] = kReefmapVersion;
  j["reefmap_commit"] = BuildCommit();
  if (timing != nullptr) {
    j["wall_s"] = timing->wall_s;
    j["threads"] = timing->threads;
  }
  {
    std::ofstream out(staging_.path() / kRunFile);
    out << j.dump(2) << "\n";
    out.flush();
    if (!out) throw InputError((staging_.path() / kRunFile).string() + ": write failed");
  }
  staging_.Commit();
}

namespace {

fs::path RunLockFile(const fs::path& root, const RunSpec& run) {
  const fs::path folder = root / run.RelativeFolder();
  std::error_code ec;
  fs::create_directories(folder.parent_path(), ec);
  if (ec) {
    throw InputError(folder.parent_path().string() + ": cannot create the run's folder: " + ec.message());
  }
  return folder.parent_path() / ("." + folder.filename().string() + ".lock");
}

}  // namespace

std::optional<FileLock> TryLockRun(const fs::path& root, const RunSpec& run) {
  return FileLock::TryAcquire(RunLockFile(root, run));
}

FileLock LockRun(const fs::path& root, const RunSpec& run) {
  return FileLock::Acquire(RunLockFile(root, run));
}

Shard ParseShard(const std::string& text) {
  Shard s;
  char slash = 0;
  std::istringstream in(text);
  if (!(in >> s.index >> slash >> s.count) || slash != '/' || !in.eof() || s.count < 1 ||
      s.index < 1 || s.index > s.count) {
    throw InputError("--shard '" + text + "': expected i/N with 1 ≤ i ≤ N (e.g. 2/8)");
  }
  return s;
}

std::vector<RunSpec> SelectShard(const std::vector<RunSpec>& runs, const Shard& shard) {
  std::vector<RunSpec> out;
  for (std::size_t k = static_cast<std::size_t>(shard.index - 1); k < runs.size();
       k += static_cast<std::size_t>(shard.count)) {
    out.push_back(runs[k]);
  }
  return out;
}

bool ReadRunTiming(const fs::path& run_folder, RunTiming* timing) {
  std::ifstream in(run_folder / kRunFile);
  if (!in) return false;
  try {
    const nlohmann::json j = nlohmann::json::parse(in);
    if (!j.contains("wall_s") || !j["wall_s"].is_number()) return false;
    RunTiming t;
    t.wall_s = j["wall_s"].get<double>();
    t.threads = j.value("threads", 1);
    if (!std::isfinite(t.wall_s) || t.wall_s < 0.0 || t.threads < 1) return false;
    *timing = t;
    return true;
  } catch (const nlohmann::json::exception&) {
    return false;
  }
}

std::vector<fs::path> FindCompleteRuns(const fs::path& root) {
  std::vector<fs::path> out;
  if (!fs::is_directory(root)) return out;
  for (auto it = fs::recursive_directory_iterator(root); it != fs::recursive_directory_iterator(); ++it) {
    const std::string name = it->path().filename().string();
    if (it->is_directory() && !name.empty() && name[0] == '.') {
      it.disable_recursion_pending();  // staging folders of unfinished runs
      continue;
    }
    if (it->is_regular_file() && name == kRunFile) out.push_back(it->path().parent_path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

YAML::Node LoadRunConfig(const fs::path& run_folder) {
  return LoadYamlFileStrict(run_folder / "config.resolved.yaml");
}

}  // namespace reefmap
