// The surfel mapper's pruning block in experiment configs: the rule by name, the Wang et al.
// preset as a starting point that later keys override, and errors naming the key.

#include <gtest/gtest.h>

#include "reefmap/core/mapping/surfel_mapper.h"
#include "reefmap/experiments/mapper_registry.h"
#include "support/expect_error.h"
#include "support/fixtures.h"

namespace reefmap {
namespace {

using testing::ExpectInputError;

CreatedMapper Make(const std::string& options) {
  PinholeCamera camera;
  camera.width = 64;
  camera.height = 48;
  camera.fx = camera.fy = 50.0;
  camera.cx = 31.5;
  camera.cy = 23.5;
  return CreateMapper("surfel", YAML::Load(options), YAML::Load("{}"), {"exp.yaml", "methods[0]."},
                      MapperContext{camera, testing::TwoClasses(), 1});
}

const SurfelPruningOptions& Pruning(const CreatedMapper& created) {
  const auto* mapper = dynamic_cast<const SurfelMapper*>(created.mapper.get());
  EXPECT_NE(mapper, nullptr);
  return mapper->options().pruning;
}

TEST(SurfelPruningOptions, RuleAndCountsBindByName) {
  const CreatedMapper created =
      Make("{pruning: {rule: rarely_seen, min_observations: 2, min_contradictions: 4}}");
  EXPECT_EQ(Pruning(created).rule, PruningRule::kRarelySeen);
  EXPECT_EQ(Pruning(created).min_observations, 2u);
  EXPECT_EQ(Pruning(created).min_contradictions, 4u);
  const YAML::Node resolved = created.resolved["options"]["pruning"];
  EXPECT_EQ(resolved["rule"].as<std::string>(), "rarely_seen");
  EXPECT_EQ(resolved["window_keyframes"].as<int>(), 5);
  // The resolved block reads back to the same options.
  const CreatedMapper again = Make(YAML::Dump(created.resolved["options"]));
  EXPECT_EQ(Pruning(again).rule, PruningRule::kRarelySeen);
  EXPECT_EQ(Pruning(again).min_contradictions, 4u);
}

TEST(SurfelPruningOptions, WangPresetStartsFromThreeInFiveAndKeysOverrideIt) {
  const CreatedMapper wang = Make("{pruning: {preset: wang2019}}");
  EXPECT_EQ(Pruning(wang).rule, PruningRule::kRarelySeen);
  EXPECT_EQ(Pruning(wang).min_observations, 3u);
  EXPECT_EQ(Pruning(wang).window_keyframes, 5u);
  const CreatedMapper tuned = Make("{pruning: {preset: wang2019, window_keyframes: 8}}");
  EXPECT_EQ(Pruning(tuned).rule, PruningRule::kRarelySeen);
  EXPECT_EQ(Pruning(tuned).window_keyframes, 8u);
}

TEST(SurfelPruningOptions, BadValuesNameTheKey) {
  ExpectInputError([] { Make("{pruning: {rule: seldom}}"); },
                   {"methods[0].options.pruning.rule", "rarely_seen or contradicted"});
  ExpectInputError([] { Make("{pruning: {preset: thesis}}"); },
                   {"methods[0].options.pruning.preset", "wang2019"});
  ExpectInputError([] { Make("{pruning: {min_contradictions: 0}}"); }, {"min_contradictions"});
}

}  // namespace
}  // namespace reefmap
