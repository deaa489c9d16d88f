// The surfel mapper's pruning block in experiment configs: the rule by name, the Wang et al.
// preset as a starting point that later keys override, and errors naming the key. Each option
// is checked by what the mapper does with it, through the public Mapper interface only.

#include <gtest/gtest.h>

#include "reefmap/experiments/mapper_registry.h"
#include "support/expect_error.h"
#include "support/fixtures.h"

namespace reefmap {
namespace {

using testing::ExpectInputError;

// A narrow view (f = 500 px), so that a surfel 0.5 m in front of the measured surface is well
// outside the depth gate, i.e. contradicted.
PinholeCamera Camera() {
  PinholeCamera camera;
  camera.width = 64;
  camera.height = 48;
  camera.fx = camera.fy = 500.0;
  camera.cx = 31.5;
  camera.cy = 23.5;
  return camera;
}

CreatedMapper Make(const std::string& options) {
  return CreateMapper("surfel", YAML::Load(options), YAML::Load("{}"), {"exp.yaml", "methods[0]."},
                      MapperContext{Camera(), testing::TwoClasses(), 1});
}

// The plane z = depth_m seen from (x_m, 0, 0).
Frame PlaneView(std::size_t index, double x_m, float depth_m) {
  return testing::StripedPlaneFrame(Camera(), depth_m, 16, index,
                                    MakeSE3(Eigen::Matrix3d::Identity(), Eigen::Vector3d(x_m, 0.0, 0.0)));
}

void Integrate(Mapper& mapper, const Frame& frame) {
  const IntegrateResult result = mapper.Integrate(frame);
  ASSERT_TRUE(result.status.ok()) << result.status.message();
}

// Integrates `views` views of the plane z = 1 m from x = 0, 2, 4, … m (they do not overlap: each
// is a new keyframe with surfels of its own), each view `repeats` times (so every surfel is
// observed `repeats` times), then Finish(). Returns the surfels left in units of one view's: the
// views whose surfels survived pruning.
double SurvivingViews(const std::string& options, int views, int repeats) {
  const CreatedMapper created = Make(options);
  Mapper& mapper = *created.mapper;
  std::size_t index = 0, per_view = 0;
  for (int v = 0; v < views; ++v) {
    for (int r = 0; r < repeats; ++r) Integrate(mapper, PlaneView(index++, 2.0 * v, 1.0f));
    if (v == 0) per_view = mapper.Stats().num_elements;
  }
  mapper.Finish();
  EXPECT_GT(per_view, 0u);
  EXPECT_EQ(mapper.Stats().keyframes, static_cast<std::size_t>(views));
  return per_view == 0 ? 0.0 : static_cast<double>(mapper.Stats().num_elements) / per_view;
}

// Surfels of a run in which those of the first view (seen once) were contradicted
// `contradictions` times by views of a plane 0.5 m behind them, before 8 keyframes passed
// (views elsewhere, seen once, never contradicted).
struct ContradictedRun {
  std::size_t first_view = 0;  // created by the first view
  std::size_t behind = 0;      // created by the views of the plane behind (seen more than twice)
  std::size_t later = 0;       // created by the 8 views elsewhere
  std::size_t left = 0;        // after Finish()
};

ContradictedRun RunWithContradictions(const std::string& options, int contradictions) {
  const CreatedMapper created = Make(options);
  Mapper& mapper = *created.mapper;
  ContradictedRun run;
  std::size_t index = 0;
  Integrate(mapper, PlaneView(index++, 0.0, 1.0f));
  run.first_view = mapper.Stats().num_elements;
  for (int c = 0; c < contradictions; ++c) Integrate(mapper, PlaneView(index++, 0.0, 1.5f));
  run.behind = mapper.Stats().num_elements - run.first_view;
  for (int v = 1; v <= 8; ++v) {
    const std::size_t before = mapper.Stats().num_elements;
    Integrate(mapper, PlaneView(index++, 2.0 * v, 1.0f));
    run.later += mapper.Stats().num_elements - before;
  }
  mapper.Finish();
  run.left = mapper.Stats().num_elements;
  return run;
}

TEST(SurfelPruningOptions, RuleAndCountsBindByName) {
  const std::string options = "{pruning: {rule: rarely_seen, min_observations: 2, min_contradictions: 4}}";
  // rarely_seen: surfels seen once go once window_keyframes (5) keyframes have passed, the last
  // five views stay (the default rule, contradicted, keeps all 8: nothing contradicted them).
  EXPECT_EQ(SurvivingViews(options, 8, 1), 5.0);
  // min_observations 2: surfels seen twice stay (the default 3 would prune them too).
  EXPECT_EQ(SurvivingViews(options, 8, 2), 8.0);
  const CreatedMapper created = Make(options);
  const YAML::Node resolved = created.resolved["options"]["pruning"];
  EXPECT_EQ(resolved["rule"].as<std::string>(), "rarely_seen");
  EXPECT_EQ(resolved["window_keyframes"].as<int>(), 5);
  // The resolved block reads back to the same options.
  const std::string again = YAML::Dump(created.resolved["options"]);
  EXPECT_EQ(SurvivingViews(again, 8, 1), 5.0);
  EXPECT_EQ(SurvivingViews(again, 8, 2), 8.0);
}

// min_contradictions counts under the contradicted rule: surfels contradicted three times stay
// with min_contradictions 4 (the default 2 would prune them) and go with 3.
TEST(SurfelPruningOptions, MinContradictionsBindsByName) {
  const ContradictedRun kept =
      RunWithContradictions("{pruning: {min_contradictions: 4}, fusion: {free_space: ignore}}", 3);
  ASSERT_GT(kept.first_view, 0u);
  ASSERT_GT(kept.behind, 0u);
  EXPECT_EQ(kept.left, kept.first_view + kept.behind + kept.later);
  const ContradictedRun pruned =
      RunWithContradictions("{pruning: {min_contradictions: 3}, fusion: {free_space: ignore}}", 3);
  EXPECT_EQ(pruned.left, pruned.behind + pruned.later);
}

TEST(SurfelPruningOptions, WangPresetStartsFromThreeInFiveAndKeysOverrideIt) {
  const std::string wang = "{pruning: {preset: wang2019}}";
  // rarely_seen with N = 3 within M = 5 keyframes: surfels seen twice go after five keyframes,
  // surfels seen three times stay (the default rule keeps both).
  EXPECT_EQ(SurvivingViews(wang, 8, 2), 5.0);
  EXPECT_EQ(SurvivingViews(wang, 8, 3), 8.0);
  // window_keyframes 8 overrides the preset's 5 and keeps its rule.
  EXPECT_EQ(SurvivingViews("{pruning: {preset: wang2019, window_keyframes: 8}}", 10, 1), 8.0);
}

TEST(SurfelPruningOptions, BadValuesNameTheKey) {
  ExpectInputError([] { Make("{pruning: {rule: seldom}}"); },
                   {"methods[0].options.pruning.rule", "unknown pruning rule 'seldom' (valid: rarely_seen, contradicted)"});
  ExpectInputError([] { Make("{pruning: {preset: thesis}}"); },
                   {"methods[0].options.pruning.preset", "wang2019"});
  ExpectInputError([] { Make("{pruning: {min_contradictions: 0}}"); }, {"min_contradictions"});
}

}  // namespace
}  // namespace reefmap
