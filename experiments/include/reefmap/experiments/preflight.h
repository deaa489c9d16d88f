#pragma once
// Checks of a whole experiment matrix before its first run starts, so that a bad option or an
// absurd value fails in seconds, naming the config file and line, instead of after hours of
// other runs (or of memory).
//
// Phase one (PreflightExperiment), before any dataset is generated:
//   - every generated dataset's scene spec loads with the dataset's overrides; an override the
//     spec rejects is reported at its line in the experiment config (the spec's own errors
//     name the spec); its frames and camera are within the limits;
//   - every existing sequence opens;
//   - every method's options bind: unknown keys, wrong types, invalid values at their line;
//   - every (dataset, method) pair's map memory, estimated from the observed region (the
//     camera path's bounding box grown by the mapper's range on every side), the resolution and
//     the truncation band, is within max_map_memory_gb.
// Phase two (PreflightMappers), once the datasets exist: every method builds for every
// dataset's camera and classes, with its semantics and segmentation blocks.

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <yaml-cpp/yaml.h>

#include "reefmap/core/geometry/pinhole_camera.h"
#include "reefmap/datasets/sequence_reader.h"
#include "reefmap/experiments/experiment_config.h"

namespace reefmap {

// Throws InputError on the first problem of phase one.
void PreflightExperiment(const ExperimentConfig& config);

// Throws InputError on the first problem of phase two. `sequences` maps
// "<dataset name>#<seed>" to the prepared sequence folder of each run's dataset.
void PreflightMappers(const ExperimentConfig& config, const std::vector<RunSpec>& runs,
                      const std::map<std::string, std::filesystem::path>& sequences);

// How a run opens its dataset's sequence: the dataset's format and camera preset.
SequenceReadOptions DatasetReadOptions(const DatasetSpec& dataset);

// Where a dataset's cameras look from, for the memory estimate.
struct ObservedRegion {
  PinholeCamera camera;
  std::size_t frames = 0;
  Eigen::Vector3d path_min_m = Eigen::Vector3d::Zero();  // camera positions' bounding box
  Eigen::Vector3d path_max_m = Eigen::Vector3d::Zero();  // (a point when the path is unknown)
};

struct MapMemoryEstimate {
  double bytes = 0.0;  // 0: the mapper has no resolution to estimate from (surfel mappers)
  std::string basis;   // how, for messages: "4.1e8 voxels of 0.0001 m in a 12x12x9 m region"
};

// Upper-bound estimate of the map memory of `mapper` with `resolved_options` (every field, as
// ResolveMapperOptions returns them) over `region`.
MapMemoryEstimate EstimateMapMemory(const std::string& mapper, const YAML::Node& resolved_options,
                                    const ObservedRegion& region);

// Throws InputError "<where>: the map would need about N GB (basis), above the map memory limit
// (…how to raise it)" when the estimate exceeds max_map_memory_gb; `config_block` says whether
// the hint mentions an experiment's limits: block.
void CheckMapMemory(const std::string& where, const std::string& mapper,
                    const YAML::Node& resolved_options, const ObservedRegion& region,
                    bool config_block);

}  // namespace reefmap
