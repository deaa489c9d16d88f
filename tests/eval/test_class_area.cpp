#include <cmath>

#include <gtest/gtest.h>

#include "eval_test_util.h"
#include "reefmap/eval/semantics/class_area.h"

namespace reefmap {
namespace {

using testing::AddSquare;
using testing::ElementAt;

// Ground truth: coral 1 m² + 0.25 m² (the second one not observed), sand 2 m × 2 m = 4 m².
// Map: 1.1 m² coral, 3 m² sand, 0.5 m² unknown.
TEST(ClassArea, HandMadeCase) {
  TriangleMesh mesh;
  AddSquare(&mesh, 0.0f, 0.0f, 0.0f, 1.0f, 1);
  AddSquare(&mesh, 5.0f, 0.0f, 0.0f, 0.5f, 1);
  AddSquare(&mesh, 10.0f, 0.0f, 0.0f, 2.0f, 2);
  const GroundTruthSurface gt(mesh, {1, 1, 0, 0, 1, 1});
  const ClassList classes({{1, "coral"}, {2, "sand"}, {3, "algae"}});
  MapCloud map;
  map.elements.push_back(ElementAt(0.5f, 0.5f, 0.0f, 1, 0.6f));
  map.elements.push_back(ElementAt(0.6f, 0.5f, 0.0f, 1, 0.5f));
  map.elements.push_back(ElementAt(11.0f, 1.0f, 0.0f, 2, 3.0f));
  map.elements.push_back(ElementAt(11.0f, 1.5f, 0.0f, kUnknownClassId, 0.5f));

  const ClassAreaResult r = EvaluateClassArea(map, gt, classes);
  ASSERT_EQ(r.classes.size(), 3u);
  const ClassAreaEntry& coral = r.classes[0];
  const ClassAreaEntry& sand = r.classes[1];
  const ClassAreaEntry& algae = r.classes[2];
  EXPECT_EQ(coral.name, "coral");
  EXPECT_NEAR(coral.map_area_m2, 1.1, 1e-6);
  EXPECT_NEAR(coral.gt_area_m2, 1.0, 1e-6);
  EXPECT_NEAR(coral.error_m2, 0.1, 1e-6);
  EXPECT_NEAR(coral.relative_error, 0.1, 1e-6);
  EXPECT_NEAR(sand.gt_area_m2, 4.0, 1e-6);
  EXPECT_NEAR(sand.error_m2, -1.0, 1e-6);
  EXPECT_NEAR(sand.abs_error_m2, 1.0, 1e-6);
  EXPECT_NEAR(sand.relative_error, 0.25, 1e-6);
  EXPECT_TRUE(std::isnan(algae.relative_error));
  EXPECT_NEAR(r.map_unlabelled_area_m2, 0.5, 1e-6);
  EXPECT_NEAR(r.map_labelled_area_m2, 4.1, 1e-6);
  EXPECT_NEAR(r.gt_observed_area_m2, 5.0, 1e-6);
  EXPECT_NEAR(coral.map_fraction, 1.1 / 4.1, 1e-6);  // the map's coral cover
  EXPECT_NEAR(coral.gt_fraction, 0.2, 1e-6);
  EXPECT_NEAR(r.mean_relative_error, (0.1 + 0.25) / 2.0, 1e-6);
}

}  // namespace
}  // namespace reefmap
