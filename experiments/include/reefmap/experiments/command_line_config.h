#pragma once
// The YAML a command line adds to or reads besides an experiment config, read here so that the
// commands only call these: `reefmap map`'s method block (--config file, then --set overrides),
// `reefmap generate`'s --set overrides of a scene spec, and `reefmap evaluate`'s scoring
// (--config: an evaluation block or a run's config.resolved.yaml). Files go through the strict
// loader (yaml_load.h); every error names the file and line, or the --set argument.

#include <cstdint>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "reefmap/experiments/score_map.h"

namespace reefmap {

// The method block {options: …, semantics: …, segmentation: …} of `reefmap map`: the mapping in
// `config_file` (none when empty), then every "key=value" of `sets` applied at its dotted key
// (e.g. options.superpixels.grid_size_px=6; the value is parsed as YAML). Keys outside the three
// blocks are errors.
YAML::Node ReadMethodBlock(const std::string& config_file, const std::vector<std::string>& sets);

// `reefmap generate --set depth_noise.preset=none …`: a map of dotted keys to their values
// (parsed as YAML), for LoadGeneratorSpec.
YAML::Node ReadSpecOverrides(const std::vector<std::string>& sets);

// The metric groups ScoreMap scores (the others, runtime and memory, belong to the mapping):
// `reefmap evaluate`'s choices and default for --metrics.
const std::vector<std::string>& ScoredMetricGroups();

// What `reefmap evaluate` scores with.
struct ScoringArgs {
  std::string config;                // --config: evaluation block or config.resolved.yaml; "" = none
  std::vector<std::string> metrics;  // --metrics; empty: the config's, else every scored group
  std::uint64_t seed = 1;            // --seed
  bool seed_given = false;           // --seed was typed (it wins over a resolved config's seed)
  std::string alignment;             // --alignment; "" = the config's
};

// The scoring of `args`: the evaluation block of --config (optionally under `evaluation:`), or a
// run's config.resolved.yaml, whose evaluation, metrics and seed reproduce that run's scoring;
// then the command-line overrides. The evaluation block is checked here (ReadEvaluationOptions)
// and returned resolved.
ScoringRequest ReadScoringRequest(const ScoringArgs& args);

}  // namespace reefmap
