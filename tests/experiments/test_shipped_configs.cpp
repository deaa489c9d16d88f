// Every config shipped in experiments/configs/ parses: a typo in one is caught here, not by a
// user hours into a sweep.

#include <filesystem>

#include <gtest/gtest.h>

#include "reefmap/datasets/scenes/scene_classes.h"
#include "reefmap/experiments/generate/generator_spec.h"
#include "reefmap/experiments/mapper_registry.h"
#include "reefmap/experiments/runner.h"
#include "reefmap/experiments/segmentation_source.h"

namespace reefmap {
namespace {

namespace fs = std::filesystem;
const fs::path kConfigs = fs::path(REEFMAP_SOURCE_DIR) / "experiments" / "configs";

TEST(ShippedConfigs, EverySceneSpecLoads) {
  std::size_t n = 0;
  for (const auto& e : fs::directory_iterator(kConfigs / "scenes")) {
    if (e.path().extension() != ".yaml") continue;
    SCOPED_TRACE(e.path().string());
    EXPECT_NO_THROW(LoadGeneratorSpec(e.path()));
    ++n;
  }
  EXPECT_GE(n, 8u);
}

TEST(ShippedConfigs, EveryExperimentLoadsAndExpands) {
  for (const char* name : {"quickstart.yaml", "comparison.yaml", "thesis_fig45.yaml", "drift.yaml"}) {
    SCOPED_TRACE(name);
    const ExperimentConfig c = LoadExperimentConfig(kConfigs / name, MapperNames());
    EXPECT_FALSE(c.Runs().empty());
    // Dataset overrides must be keys the generator spec knows, method options keys the
    // mapper knows.
    for (const DatasetSpec& d : c.datasets) {
      if (!d.generate.empty()) {
        EXPECT_NO_THROW(LoadGeneratorSpec(d.generate, d.overrides, 1));
      }
    }
    // Every class the shipped scenes use, so that class names in configs resolve.
    namespace sc = scene_classes;
    const ClassList classes = sc::ListOf({sc::kSand, sc::kRock, sc::kCoralBranching,
                                          sc::kCoralMound, sc::kCoralTable, sc::kDiver, sc::kFloor,
                                          sc::kWall, sc::kFurniture, sc::kBlueObject,
                                          sc::kOtherObject});
    for (const MethodSpec& m : c.methods) {
      SCOPED_TRACE(m.name);
      EXPECT_NO_THROW(CreateMapper(m.mapper, m.options, m.semantics, {kConfigs / name, ""},
                                   MapperContext{PinholeCamera{}, classes, 1}));
      YAML::Node resolved;
      EXPECT_NO_THROW(ReadSegmentationSource(m.segmentation, {kConfigs / name, ""}, classes, &resolved));
    }
  }
  const ExperimentConfig comparison = LoadExperimentConfig(kConfigs / "comparison.yaml", MapperNames());
  EXPECT_EQ(comparison.datasets.size(), 9u);  // 3 scenes × 3 noise levels
  // 4 fusion models + thesis preset + the nearby local map + 2 pixel strides + 3 + 3 resolutions
  EXPECT_EQ(comparison.methods.size(), 14u);
  // OctoMap at 2 cm on the room's three noise levels only: 13 methods × 9 datasets + 3, × 3 seeds.
  const std::vector<RunSpec> comparison_runs = comparison.Runs();
  EXPECT_EQ(comparison_runs.size(), (13u * 9u + 3u) * 3u);
  for (const RunSpec& r : comparison_runs) {
    if (r.method.name != "octomap+resolution_m=0.02") continue;
    EXPECT_EQ(r.dataset.name.rfind("room+", 0), 0u) << r.dataset.name;
  }
  // The room and the reef carry CNN-like label noise, so that fusion has errors to correct; the
  // default table shows the fusion gain.
  int cnn_like = 0;
  for (const DatasetSpec& d : comparison.datasets) {
    const bool labelled_scene = d.name.rfind("room", 0) == 0 || d.name.rfind("reef", 0) == 0;
    const YAML::Node noise = d.overrides["segmentation_noise"];
    const bool uses_cnn_like = noise && noise["preset"] && noise["preset"].as<std::string>() == "cnn_like";
    EXPECT_EQ(labelled_scene, uses_cnn_like) << d.name;
    cnn_like += labelled_scene;
  }
  EXPECT_EQ(cnn_like, 6);
  bool default_has_gain = false;
  for (const MetricColumnSpec& c : DefaultTableColumns()) default_has_gain |= c.column.name == "fusion gain";
  EXPECT_TRUE(default_has_gain);
  // Fig. 4.5 shows blue precision, recall and IoU per frame and fused, side by side, and the gain.
  const ExperimentConfig fig45 = LoadExperimentConfig(kConfigs / "thesis_fig45.yaml", MapperNames());
  std::vector<std::string> columns;
  for (const MetricColumnSpec& c : fig45.table.columns) columns.push_back(c.column.name);
  EXPECT_EQ(columns, std::vector<std::string>({"accuracy", "F@2cm", "frame blue precision",
                                               "frame blue recall", "frame blue IoU",
                                               "map blue precision", "map blue recall",
                                               "map blue IoU", "fusion gain"}));
}

}  // namespace
}  // namespace reefmap
