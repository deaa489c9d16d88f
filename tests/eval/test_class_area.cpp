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

// Sub-triangle observation: a coral square with one of its four level-2 sub-triangles per
// triangle observed and a sand square fully observed count 0.25 m² of coral and 1 m² of sand;
// a map covering both squares whole has exactly that coverage, not the squares' areas.
TEST(ClassArea, GroundTruthAreaIsTheObservedPartOfEachTriangle) {
  TriangleMesh mesh;
  AddSquare(&mesh, 0.0f, 0.0f, 0.0f, 1.0f, 1);
  AddSquare(&mesh, 3.0f, 0.0f, 0.0f, 1.0f, 2);
  const std::uint64_t all = 0b1111;
  const GroundTruthSurface gt(
      mesh, SurfaceVisibility::FromBits({2, 2, 2, 2}, {0, 1, 2, 3, 4}, {0b0001, 0b1000, all, all}, 0.5));
  const ClassList classes({{1, "coral"}, {2, "sand"}});
  MapCloud map;
  testing::AddElementGrid(&map, 0.0f, 0.0f, 0.0f, 1.0f, 0.02f, 1);
  testing::AddElementGrid(&map, 3.0f, 0.0f, 0.0f, 1.0f, 0.02f, 2);
  std::mt19937_64 rng(4);
  const ClassAreaResult r = EvaluateClassArea(map, gt, classes, ClassAreaOptions{}, rng);
  EXPECT_NEAR(r.classes[0].gt_area_m2, 0.25, 1e-6);
  EXPECT_NEAR(r.classes[1].gt_area_m2, 1.0, 1e-6);
  EXPECT_NEAR(r.gt_observed_area_m2, 1.25, 1e-6);
  EXPECT_NEAR(r.classes[0].map_area_m2, 0.25, 0.01);  // samples of the observed part only
  EXPECT_NEAR(r.classes[1].map_area_m2, 1.0, 0.01);
  EXPECT_NEAR(r.mean_relative_error, 0.0, 0.01);
}

// Overlapping surfels: Σπr² counts the overlap twice, coverage does not. A 1 m² coral square
// tiled by surfels 10 cm apart with 10 cm radii (each disc 0.0314 m², three times its cell),
// the left half labelled coral, the right half rock.
TEST(ClassArea, CoverageDoesNotDoubleCountOverlappingDiscs) {
  TriangleMesh mesh;
  AddSquare(&mesh, 0.0f, 0.0f, 0.0f, 1.0f, 1);
  const GroundTruthSurface gt(mesh, {1, 1});
  const ClassList classes({{1, "coral"}, {2, "rock"}});
  MapCloud map;
  testing::AddElementGrid(&map, 0.05f, 0.05f, 0.0f, 0.9f, 0.1f, 1);  // 10 × 10 centres
  for (MapElement& e : map.elements) {
    e.radius_m = 0.1f;
    e.area_m2 = static_cast<float>(M_PI * 0.01);
    if (e.p_W.x() > 0.5f) e.label = 2;
  }
  const ClassAreaResult sum = EvaluateClassArea(map, gt, classes);
  EXPECT_NEAR(sum.map_labelled_area_m2, 100 * M_PI * 0.01, 1e-4);  // 3.14 m² on a 1 m² square
  std::mt19937_64 rng(2);
  const ClassAreaResult cover = EvaluateClassArea(map, gt, classes, ClassAreaOptions{}, rng);
  EXPECT_NEAR(cover.map_labelled_area_m2, 1.0, 1e-9);  // every sample covered, once
  // Nearest disc decides: the boundary between the label halves lies at x = 0.5.
  EXPECT_NEAR(cover.classes[0].map_area_m2, 0.5, 0.01);
  EXPECT_NEAR(cover.classes[1].map_area_m2, 0.5, 0.01);
  EXPECT_NEAR(cover.classes[0].gt_area_m2, 1.0, 1e-6);
  EXPECT_NEAR(cover.classes[0].relative_error, 0.5, 0.01);
  // Only part of the square mapped: coverage is that part.
  MapCloud half;
  for (const MapElement& e : map.elements)
    if (e.p_W.x() < 0.5f) half.elements.push_back(e);
  for (MapElement& e : half.elements) e.radius_m = 0.05f;  // no longer reaching past x = 0.5
  const ClassAreaResult part = EvaluateClassArea(half, gt, classes, ClassAreaOptions{}, rng);
  // Covered: the discs reach x = 0.5, the 5 cm threshold 0.55.
  EXPECT_NEAR(part.classes[0].map_area_m2, 0.55, 0.02);
  ClassAreaOptions bad;
  bad.coverage_threshold_m = 0.0;
  EXPECT_THROW(EvaluateClassArea(map, gt, classes, bad, rng), InputError);
}

}  // namespace
}  // namespace reefmap
