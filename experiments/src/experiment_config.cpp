#include "reefmap/experiments/experiment_config.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "reefmap/core/status.h"
#include "reefmap/datasets/io/quoted_bytes.h"
#include "reefmap/datasets/io/yaml_load.h"
#include "reefmap/experiments/config_dir.h"
#include "reefmap/experiments/evaluation_options.h"
#include "reefmap/experiments/limits.h"
#include "experiment_config_internal.h"

// Loading a config: its includes and merge keys, its top-level keys and the checks across its
// lists. The datasets and methods lists are config_blocks.cpp's; sweeps and the run matrix are
// config_matrix.cpp's.

namespace reefmap {
namespace fs = std::filesystem;
using config_internal::As;
using config_internal::CheckedName;
using config_internal::Fail;
using config_internal::ParseDatasets;
using config_internal::ParseMethods;
using config_internal::ResolvePath;

std::vector<MetricColumnSpec> DefaultTableColumns() {
  std::vector<MetricColumnSpec> columns = StandardMapColumns();
  for (MetricColumnSpec& c : StandardTrajectoryColumns()) columns.push_back(std::move(c));
  return columns;
}

std::vector<MetricColumnSpec> NamedTableColumns() {
  std::vector<MetricColumnSpec> columns = DefaultTableColumns();
  // The share of the map within 2 cm of the surface (extent-based by default): F@2cm's other
  // half, for tables that set precision against completeness.
  columns.push_back({{"precision@2cm", "%", MetricDirection::kHigherIsBetter, 1},
                     "/geometry/thresholds/0.02/precision", 100.0});
  return columns;
}

std::vector<std::string> TableColumnNames() {
  std::vector<std::string> names;
  for (const MetricColumnSpec& spec : NamedTableColumns()) names.push_back(spec.column.name);
  return names;
}

namespace {

constexpr std::size_t kMaxNameLength = 200;  // of one folder name; file systems take 255 bytes

}  // namespace

namespace config_internal {

[[noreturn]] void Fail(const fs::path& file, const YAML::Node& node, const std::string& what) {
  throw InputError(YamlWhere(file, node) + ": " + what);
}

fs::path ResolvePath(const std::string& path, const fs::path& config_file) {
  const fs::path p(path);
  if (p.is_absolute()) return p;
  const fs::path beside = config_file.parent_path() / p;
  // The error-code overloads: a name the file system refuses (too long, say) is a missing file,
  // reported by the caller with the config's line, not a std::filesystem_error.
  std::error_code ec;
  if (fs::exists(beside, ec)) return fs::absolute(beside).lexically_normal();
  const fs::path shipped = ExperimentConfigDir() / p;
  if (fs::exists(shipped, ec)) return fs::absolute(shipped).lexically_normal();
  return fs::absolute(beside).lexically_normal();  // reported as missing by the caller
}

std::string CheckedName(const std::string& text, const fs::path& file, const YAML::Node& node,
                        const std::string& what) {
  const std::string name = FolderSafe(text);
  if (name.empty() || name[0] == '.') {
    Fail(file, node, what + " '" + text + "' cannot name a folder (empty, '.', '..' or starting "
                     "with '.'); use letters, digits, '_', '-', '+', '='");
  }
  if (name.size() > kMaxNameLength) {
    Fail(file, node, what + " '" + name.substr(0, 40) + "…' is " + std::to_string(name.size()) +
                     " characters; folder names are limited to " +
                     std::to_string(kMaxNameLength) + " (shorten the name or the swept values)");
  }
  return name;
}

}  // namespace config_internal

namespace {

// Resolves YAML merge keys (`<<: *anchor` or `<<: [*a, *b]`) in place: yaml-cpp keeps them as
// plain keys. Nodes are edited rather than rebuilt so that they keep their line numbers. Every
// `<<` key is removed (an empty `<<: []` merges nothing), so key checks never see one.
void ResolveMerges(YAML::Node node) {
  if (node.IsSequence()) {
    for (YAML::Node item : node) ResolveMerges(item);
    return;
  }
  if (!node.IsMap()) return;
  std::vector<YAML::Node> bases;
  bool merges = false;
  for (const auto& kv : node) {
    if (kv.first.as<std::string>() != "<<") continue;
    merges = true;
    if (kv.second.IsSequence()) {
      for (const auto& b : kv.second) bases.push_back(b);
    } else {
      bases.push_back(kv.second);
    }
  }
  if (merges) {
    node.remove("<<");
    // Copies with plain string keys: yaml-cpp does not find keys that are alias nodes.
    for (const YAML::Node& base : bases) {
      if (!base.IsMap()) continue;
      for (const auto& kv : base) {
        const std::string key = kv.first.as<std::string>();
        if (!node[key]) node[key] = YAML::Clone(kv.second);
      }
    }
  }
  for (auto kv : node) ResolveMerges(kv.second);
}

// Merges `include:` files (depth-first; the including file wins).
YAML::Node LoadWithIncludes(const fs::path& file, std::set<fs::path>* visiting) {
  const fs::path canonical = fs::weakly_canonical(file);
  if (!visiting->insert(canonical).second) {
    throw InputError(file.string() + ": include cycle");
  }
  YAML::Node root = LoadYamlFileStrict(file);
  ResolveMerges(root);
  if (!root.IsMap()) throw InputError(file.string() + ": expected a mapping at the top level");
  YAML::Node merged(YAML::NodeType::Map);
  if (const YAML::Node inc = root["include"]) {
    std::vector<std::string> files;
    if (inc.IsScalar()) {
      files.push_back(inc.as<std::string>());
    } else if (inc.IsSequence()) {
      for (const auto& f : inc) files.push_back(As<std::string>(f, file, "include"));
    } else {
      Fail(file, inc, "include must be a file or a list of files");
    }
    for (const std::string& f : files) {
      const fs::path path = ResolvePath(f, file);
      std::error_code ec;
      if (!fs::is_regular_file(path, ec)) {
        Fail(file, inc, "include: " + path.string() + (ec ? ": " + ec.message() : " not found"));
      }
      const YAML::Node sub = LoadWithIncludes(path, visiting);
      for (const auto& kv : sub) merged[kv.first] = kv.second;
    }
  }
  for (const auto& kv : root) {
    if (kv.first.as<std::string>() != "include") merged[kv.first] = kv.second;
  }
  visiting->erase(canonical);
  return merged;
}

}  // namespace

const std::vector<std::string>& KnownMetricGroups() {
  static const std::vector<std::string> kGroups = {"geometry", "semantics", "class_area",
                                                   "runtime", "memory", "trajectory"};
  return kGroups;
}

namespace {

// One table.metrics entry: a standard column's header name, or a map naming any metrics.json
// number by its JSON pointer.
MetricColumnSpec ParseTableColumn(const YAML::Node& entry, const fs::path& file) {
  if (entry.IsScalar()) {
    const std::string name = entry.as<std::string>();
    for (const MetricColumnSpec& spec : NamedTableColumns()) {
      if (spec.column.name == name) return spec;
    }
    std::string known;
    for (const std::string& n : TableColumnNames()) known += (known.empty() ? "" : ", ") + n;
    Fail(file, entry, "table.metrics: unknown column '" + name + "' (known: " + known +
                          "; or a map {name, pointer, unit, scale, better, decimals})");
  }
  if (!entry.IsMap()) Fail(file, entry, "table.metrics entries are column names or maps");
  CheckYamlKeys(entry, {"name", "pointer", "unit", "scale", "better", "decimals"}, file, "table.metrics[].");
  if (!entry["name"] || !entry["pointer"]) Fail(file, entry, "table.metrics: a column map needs name and pointer");
  MetricColumnSpec spec;
  spec.column.name = As<std::string>(entry["name"], file, "table.metrics[].name");
  spec.json_pointer = As<std::string>(entry["pointer"], file, "table.metrics[].pointer");
  if (spec.json_pointer.empty() || spec.json_pointer[0] != '/') {
    Fail(file, entry["pointer"], "table.metrics[].pointer must be a JSON pointer such as /geometry/accuracy_m/mean");
  }
  if (entry["unit"]) spec.column.unit = As<std::string>(entry["unit"], file, "table.metrics[].unit");
  if (entry["scale"]) spec.scale = As<double>(entry["scale"], file, "table.metrics[].scale");
  if (!(spec.scale > 0.0) || !std::isfinite(spec.scale)) {
    Fail(file, entry["scale"], "table.metrics[].scale must be finite and > 0");
  }
  if (!entry["better"]) Fail(file, entry, "table.metrics: a column map needs better: higher or lower");
  if (entry["decimals"]) spec.column.decimals = As<int>(entry["decimals"], file, "table.metrics[].decimals");
  if (spec.column.decimals < 0 || spec.column.decimals > 12) {
    Fail(file, entry["decimals"], "table.metrics[].decimals must be in [0, 12]");
  }
  const std::string better = As<std::string>(entry["better"], file, "table.metrics[].better");
  if (better != "higher" && better != "lower") Fail(file, entry["better"], "table.metrics[].better must be higher or lower");
  spec.column.direction = better == "higher" ? MetricDirection::kHigherIsBetter : MetricDirection::kLowerIsBetter;
  return spec;
}

}  // namespace

namespace {

ExperimentConfig ParseExperimentConfig(const fs::path& file_in,
                                       const std::vector<std::string>& known_mappers) {
  const fs::path file = fs::absolute(file_in).lexically_normal();
  std::set<fs::path> visiting;
  const YAML::Node root = LoadWithIncludes(file, &visiting);
  CheckYamlKeys(root, {"experiment", "definitions", "datasets", "methods", "seeds", "repeats", "metrics", "evaluation", "table", "limits"},
            file, "");
  ExperimentConfig c;
  c.file = file;
  c.limits = LimitsWithBlock(root["limits"], file);
  if (!root["experiment"]) Fail(file, root, "experiment (the experiment's name) is required");
  c.experiment = CheckedName(As<std::string>(root["experiment"], file, "experiment"), file,
                             root["experiment"], "experiment");
  c.datasets = ParseDatasets(root["datasets"], file, c.limits);
  c.methods = ParseMethods(root["methods"], file, known_mappers, c.limits);

  if (root["seeds"] && root["repeats"]) Fail(file, root["repeats"], "give seeds or repeats, not both");
  if (root["seeds"]) {
    if (!root["seeds"].IsSequence() || root["seeds"].size() == 0) {
      Fail(file, root["seeds"], "seeds must be a non-empty list");
    }
    if (root["seeds"].size() > c.limits.max_runs) {
      Fail(file, root["seeds"], std::to_string(root["seeds"].size()) + " seeds: more runs than " +
                                    LimitHint("max_runs", c.limits));
    }
    for (const auto& s : root["seeds"]) c.seeds.push_back(As<std::uint64_t>(s, file, "seeds[]"));
  } else {
    const int repeats = root["repeats"] ? As<int>(root["repeats"], file, "repeats") : 1;
    if (repeats < 1) Fail(file, root["repeats"], "repeats must be ≥ 1");
    if (static_cast<std::size_t>(repeats) > c.limits.max_runs) {
      Fail(file, root["repeats"], "repeats: " + std::to_string(repeats) + " seeds: more runs than " +
                                      LimitHint("max_runs", c.limits));
    }
    for (int s = 1; s <= repeats; ++s) c.seeds.push_back(static_cast<std::uint64_t>(s));
  }
  if (std::set<std::uint64_t>(c.seeds.begin(), c.seeds.end()).size() != c.seeds.size()) {
    Fail(file, root["seeds"], "seeds must be distinct");
  }
  {
    // The whole matrix, before anything is built from it: the dataset × method pairs that the
    // methods' `datasets:` keep, times the seeds.
    double pairs = 0.0;
    for (const MethodSpec& m : c.methods) {
      for (const DatasetSpec& d : c.datasets) pairs += m.RunsOn(d) ? 1.0 : 0.0;
    }
    const double runs = pairs * static_cast<double>(c.seeds.size());
    if (runs > static_cast<double>(c.limits.max_runs)) {
      throw InputError(file.string() + ": the matrix has " +
                       std::to_string(static_cast<unsigned long long>(pairs)) + " dataset × method pairs (" +
                       std::to_string(c.datasets.size()) + " datasets, " +
                       std::to_string(c.methods.size()) + " methods) × " +
                       std::to_string(c.seeds.size()) + " seeds = " +
                       std::to_string(static_cast<unsigned long long>(runs)) + " runs (" +
                       LimitHint("max_runs", c.limits) + ")");
    }
  }

  if (root["metrics"]) {
    if (!root["metrics"].IsSequence()) Fail(file, root["metrics"], "metrics must be a list");
    for (const auto& m : root["metrics"]) {
      const std::string g = As<std::string>(m, file, "metrics[]");
      const auto& known = KnownMetricGroups();
      if (std::find(known.begin(), known.end(), g) == known.end()) {
        std::string list;
        for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
        Fail(file, m, "unknown metric '" + g + "' (known: " + list + ")");
      }
      c.metrics.push_back(g);
    }
  } else {
    c.metrics = KnownMetricGroups();
  }

  if (const YAML::Node e = root["evaluation"]) {
    ReadEvaluationOptions(e, file);  // errors now, with lines, not in every run
    c.evaluation = YAML::Clone(e);
  }

  if (const YAML::Node t = root["table"]) {
    CheckYamlKeys(t, {"rows", "metrics"}, file, "table.");
    if (t["rows"]) {
      c.table.rows = As<std::string>(t["rows"], file, "table.rows");
      if (c.table.rows != "method" && c.table.rows != "dataset/method") {
        Fail(file, t["rows"], "table.rows must be 'method' or 'dataset/method'");
      }
    }
    if (const YAML::Node m = t["metrics"]) {
      if (!m.IsSequence()) Fail(file, m, "table.metrics must be a list");
      for (std::size_t i = 0; i < m.size(); ++i) c.table.columns.push_back(ParseTableColumn(m[i], file));
    }
  }

  std::set<std::string> names;
  for (const auto& d : c.datasets) {
    if (!names.insert("d/" + d.name).second) {
      throw InputError(file.string() + ": two datasets are both named '" + d.name + "'");
    }
  }
  for (const auto& m : c.methods) {
    if (!names.insert("m/" + m.name).second) {
      throw InputError(file.string() + ": two methods are both named '" + m.name +
                       "' (give each a distinct name)");
    }
    for (const std::string& only : m.datasets) {
      if (std::none_of(c.datasets.begin(), c.datasets.end(),
                       [&](const DatasetSpec& d) { return NamesDataset(only, d); })) {
        std::string known;
        for (const auto& d : c.datasets) known += (known.empty() ? "" : ", ") + d.name;
        throw InputError(m.datasets_where + ": no dataset named '" + only + "' (datasets: " +
                         known + ")");
      }
    }
    if (!m.datasets.empty() && c.table.rows == "method") {
      throw InputError(m.datasets_where + ": table.rows: method averages every method over every " +
                       "dataset; with a datasets: list give table.rows: dataset/method");
    }
  }
  return c;
}

}  // namespace

ExperimentConfig LoadExperimentConfig(const fs::path& file_in,
                                      const std::vector<std::string>& known_mappers) {
  try {
    return ParseExperimentConfig(file_in, known_mappers);
  } catch (const fs::filesystem_error& e) {
    // A path the file system refuses (a name too long, a loop of links) in a config or one of
    // its includes: the config's error, not an unexplained end (found by fuzzing).
    throw InputError(file_in.string() + ": " + QuoteBytes(e.path1().string()) + ": " +
                     e.code().message());
  }
}

}  // namespace reefmap
