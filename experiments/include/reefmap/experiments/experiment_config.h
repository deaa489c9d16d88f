#pragma once
// Experiment configs: which datasets, which methods, which seeds, which metrics, which table.
//
//   experiment: quickstart                 # name → runs/<experiment>/
//   include: [common.yaml]                 # optional; keys here override the included ones
//   definitions: {octo: &octo {mapper: octomap}}   # optional, ignored: a home for anchors
//   datasets:
//     - name: room
//       generate: scenes/room_small.yaml   # a generator spec (relative to this file), or
//       # sequence: /data/rgbd_dataset_freiburg1_xyz   with optional format: tum|icl|reefmap
//       #   and camera: tum_fr1 (preset name or preset file overriding the format's intrinsics)
//       overrides: {trajectory.frames: 40} # optional, dotted keys into the generator spec
//       sweep: {depth_noise.preset: [none, kinect_v1]}   # optional matrix axes
//       max_frames: 0                      # optional cap (0 = all)
//       pose_source: groundtruth           # or odometry: the drifting odometry.txt (a generator
//       # spec with pose_drift, or a reefmap sequence that has the file); every method of the
//       # dataset gets these poses, metrics.json scores them as /ate_input
//       allow_bad_frames: true             # optional: map around unreadable frames (default: fail)
//   methods:
//     - name: octomap
//       mapper: octomap                    # registry name
//       options: {resolution_m: 0.05}      # the mapper's options block
//       sweep: {options.resolution_m: [0.02, 0.05]}
//       segmentation: {source: colour_threshold, object_class: blue_object, background_class: floor}
//       datasets: [room]                   # optional: only these dataset entries (every variant of
//       # their sweep) or expanded names (room+preset=none); default every dataset
//     - name: their_mapper                 # a system reefmap does not contain: its files are scored
//       external: {map: "maps/{dataset}/{seed}.ply",   # required; {dataset} {seed} {method}
//                  trajectory: "maps/{dataset}/{seed}.tum", class_map: their_classes.yaml,
//                  label_field: semantic, ignore_unmapped_ids: false, time_offset_s: 0,
//                  max_median_distance_m: 0.5}          # map_input.h
//   seeds: [1, 2, 3]                       # or repeats: 3 (seeds 1..3)
//   limits: {max_runs: 20000}              # optional: raise a resource limit (limits.h)
//   metrics: [geometry, semantics, runtime]
//   table:                             # optional; default: every standard column, per dataset
//     rows: dataset/method             # or `method`: one row per method over every dataset
//     metrics: [accuracy, F@2cm, mIoU, # standard columns by header name (TableColumnNames()),
//               {name: blue precision, pointer: /map_semantics/area_weighted/per_class/blue_object/precision,
//                unit: "%", scale: 100, better: higher, decimals: 1}]   # or any metrics.json number
//
// YAML anchors, aliases and merge keys (<<: *block) share blocks. Every unknown key is an
// error naming the key, the file and the line. Expansion produces one RunSpec per
// (dataset variant, method variant, seed) that the method's `datasets:` keeps; the matrix is
// bounded by max_runs before it is built. A `datasets:` filter needs the default table rows
// (dataset/method): a per-method row averages over every dataset. Names are folder names: ".", ".." and hidden names are errors.

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "reefmap/datasets/sequence_reader.h"
#include "reefmap/core/resource_limits.h"
#include "reefmap/eval/table/metric_columns.h"

namespace reefmap {

struct DatasetSpec {
  std::string name;                  // folder-safe, unique after expansion
  std::string entry;                 // the name of its `datasets:` entry, before the sweep suffix
  std::filesystem::path generate;    // generator spec file (absolute), or empty
  std::filesystem::path sequence;    // existing sequence folder (absolute), or empty
  std::string format = "auto";       // for `sequence`
  std::string camera;                // for `sequence`: camera preset name or file; empty = format's
  YAML::Node overrides;              // map of dotted keys → values applied to the generator spec
  std::size_t max_frames = 0;        // 0 = all frames
  PoseSource pose_source = PoseSource::kGroundTruth;  // which trajectory gives Frame::T_W_C
  bool allow_bad_frames = false;     // map the readable frames when some are bad (map_sequence.h)
  std::string source_where;          // "file:line" of the entry in the config, for messages
};

// A method whose maps (and trajectories) another system made: nothing is mapped, the files of
// each run are scored (map_input.h). Paths are absolute templates in which {dataset}, {seed}
// and {method} stand for the run's dataset name, seed and method name.
struct ExternalSpec {
  std::string map;          // required
  std::string trajectory;   // optional
  std::string class_map;    // optional; no placeholders
  std::string label_field;  // optional
  bool ignore_unmapped_ids = false;
  double time_offset_s = 0.0;
  double max_median_distance_m = 0.5;
  // Fingerprint of the run's input files (set by the runner before it inspects the run), so a
  // changed file makes the complete run stale like a changed config.
  std::string inputs_hash;

  bool enabled() const { return !map.empty(); }
  // A template with the run's values substituted.
  static std::string Substitute(const std::string& path_template, const std::string& dataset,
                                std::uint64_t seed, const std::string& method);
};

struct MethodSpec {
  std::string name;       // folder-safe, unique after expansion
  std::string mapper;     // registry name ("external" for external methods)
  YAML::Node options;     // the mapper's options block (may be null)
  YAML::Node semantics;   // the semantic fusion block (may be null)
  YAML::Node segmentation;  // where the labels come from (segmentation_source.h; may be null)
  ExternalSpec external;    // enabled(): files of another system, no mapper
  // The datasets it runs on (`datasets:` of the method entry): names of dataset entries as
  // written (every variant of their sweep) or expanded names ("room+preset=none"); empty = every
  // dataset. Decides which runs exist, not what a run computes, so it is not in the run hash.
  std::vector<std::string> datasets;
  std::string datasets_where;  // "file:line: methods[i].datasets" for messages
  std::string source_where;  // "file:line" of the entry in the config, for messages

  bool RunsOn(const DatasetSpec& dataset) const;
};

// Whether a `datasets:` name means `dataset`: its entry's name or its expanded name.
bool NamesDataset(const std::string& name, const DatasetSpec& dataset);

struct RunSpec {
  std::string experiment;
  DatasetSpec dataset;
  MethodSpec method;
  std::uint64_t seed = 1;
  std::vector<std::string> metrics;
  YAML::Node evaluation;  // the resolved scoring (evaluation_options.h), every field; may be null

  // Everything that determines the run's results, as YAML (written as config.resolved.yaml).
  YAML::Node Resolved() const;
  // Stable 16-hex-digit hash of Resolved(): a completed run with the same hash is skipped.
  std::string Hash() const;
  // runs/<experiment>/<dataset>/<method>/<seed>
  std::filesystem::path RelativeFolder() const;
  // External methods: this run's map, trajectory (empty: none) and class map (empty: none).
  std::filesystem::path ExternalMap() const;
  std::filesystem::path ExternalTrajectory() const;
};

struct TableSpec {
  std::string rows = "dataset/method";   // "dataset/method" or "method" (over every dataset)
  std::vector<MetricColumnSpec> columns; // empty = DefaultTableColumns()
};

// The standard columns of `reefmap run` / `table`: StandardMapColumns() and
// StandardTrajectoryColumns() (the ATE of the poses given and of the optimised keyframes).
std::vector<MetricColumnSpec> DefaultTableColumns();
// The columns `table.metrics` accepts by header name: DefaultTableColumns() and columns that
// are only shown on request (precision@2cm).
std::vector<MetricColumnSpec> NamedTableColumns();
// Header names of NamedTableColumns().
std::vector<std::string> TableColumnNames();

struct ExperimentConfig {
  std::filesystem::path file;  // the config file, absolute
  std::string experiment;
  std::vector<DatasetSpec> datasets;  // expanded
  std::vector<MethodSpec> methods;    // expanded
  std::vector<std::uint64_t> seeds;
  std::vector<std::string> metrics;
  YAML::Node evaluation;  // how maps are scored (evaluation_options.h); null = defaults
  TableSpec table;
  ResourceLimits limits;  // the process-wide limits with the config's limits: block applied

  // The full matrix, in a stable order: seed, then dataset, then method (a sweep stopped part
  // way has whole seeds done).
  std::vector<RunSpec> Runs() const;
};

// Known metric groups, in one place.
const std::vector<std::string>& KnownMetricGroups();

// Parses and expands a config; throws InputError naming file, key and line on any problem.
// `known_mappers` lists the registry names accepted for methods[].mapper.
ExperimentConfig LoadExperimentConfig(const std::filesystem::path& file,
                                      const std::vector<std::string>& known_mappers);

// Applies `value` at a dotted path ("noise.depth.preset") inside `root`, creating maps on the way.
void SetDotted(YAML::Node root, const std::string& dotted_key, const YAML::Node& value);

// Makes a name safe for a folder: keeps [A-Za-z0-9._=-], maps anything else to '_'.
std::string FolderSafe(const std::string& name);

// Deterministic text of a YAML node with map keys sorted (for hashing).
std::string CanonicalYaml(const YAML::Node& node);

// 16 hex digits (FNV-1a 64) of CanonicalYaml(node): detects any change, not an adversary.
std::string StableHash(const YAML::Node& node);

}  // namespace reefmap
