#include <cmath>
#include <random>
#include <utility>

#include <gtest/gtest.h>

#include "eval_test_util.h"
#include "reefmap/eval/geometry/geometry_metrics.h"
#include "support/expect_error.h"

namespace reefmap {
namespace {

using testing::AddElementGrid;
using testing::AddSquare;

constexpr float kSpacing = 0.005f;  // map elements 5 mm apart: every sample within 3.6 mm

GroundTruthSurface UnitSquare() {
  TriangleMesh mesh;
  AddSquare(&mesh, 0.0f, 0.0f, 0.0f, 1.0f, 0);
  return GroundTruthSurface(mesh, {});
}

TEST(GeometryMetrics, MapOnTheMeshHasAccuracyZeroAndCompletenessOne) {
  const GroundTruthSurface gt = UnitSquare();
  MapCloud map;
  AddElementGrid(&map, 0.0f, 0.0f, 0.0f, 1.0f, kSpacing, 0);
  std::mt19937_64 rng(1);
  const GeometryResult r = EvaluateGeometry(map, gt, GeometryOptions{}, rng);
  EXPECT_EQ(r.num_elements, map.elements.size());
  // Zero up to the rounding of the closest-point arithmetic (~1e-16 m).
  EXPECT_LT(r.accuracy_m.max, 1e-12);
  EXPECT_LT(r.accuracy_m.rmse, 1e-12);
  EXPECT_NEAR(r.observed_area_m2, 1.0, 1e-6);
  EXPECT_NEAR(static_cast<double>(r.num_samples), 5e4, 1.0);
  ASSERT_EQ(r.thresholds.size(), 3u);
  for (const ThresholdScores& t : r.thresholds) {
    EXPECT_EQ(t.completeness, 1.0) << "tau " << t.threshold_m;
    EXPECT_EQ(t.precision, 1.0);
    EXPECT_EQ(t.fscore, 1.0);
  }
}

TEST(GeometryMetrics, ShiftAlongTheNormalIsTheAccuracyAndGatesCompleteness) {
  const GroundTruthSurface gt = UnitSquare();
  const float d = 0.03f;
  MapCloud map;
  AddElementGrid(&map, 0.0f, 0.0f, d, 1.0f, kSpacing, 0);
  std::mt19937_64 rng(2);
  const GeometryResult r = EvaluateGeometry(map, gt, GeometryOptions{}, rng);
  EXPECT_NEAR(r.accuracy_m.mean, d, 1e-6);
  EXPECT_NEAR(r.accuracy_m.median, d, 1e-6);
  EXPECT_NEAR(r.accuracy_m.rmse, d, 1e-6);
  EXPECT_NEAR(r.accuracy_m.p90, d, 1e-6);
  EXPECT_NEAR(r.accuracy_m.max, d, 1e-6);
  // τ = 1, 2 cm < d: nothing is close; τ = 5 cm > d (plus ≤ 3.6 mm in-plane): everything.
  EXPECT_EQ(r.thresholds[0].completeness, 0.0);
  EXPECT_EQ(r.thresholds[1].completeness, 0.0);
  EXPECT_EQ(r.thresholds[2].completeness, 1.0);
  EXPECT_EQ(r.thresholds[0].precision, 0.0);
  EXPECT_EQ(r.thresholds[2].precision, 1.0);
  EXPECT_EQ(r.thresholds[0].fscore, 0.0);
}

// Surfels 10 cm apart with 7.1 cm discs tile the square: their discs cover it all, their
// centres do not.
TEST(GeometryMetrics, SurfelDiscsCoverWhatTheirCentresDoNot) {
  const GroundTruthSurface gt = UnitSquare();
  MapCloud map;
  AddElementGrid(&map, 0.0f, 0.0f, 0.0f, 1.0f, 0.1f, 0);
  for (MapElement& e : map.elements) e.radius_m = 0.0711f;  // > half the diagonal, 7.07 cm
  std::mt19937_64 rng(4);
  const GeometryResult discs = EvaluateGeometry(map, gt, GeometryOptions{}, rng);
  for (const ThresholdScores& t : discs.thresholds) EXPECT_EQ(t.completeness, 1.0) << t.threshold_m;
  GeometryOptions centres;
  centres.completeness_elements = CompletenessElements::kCentres;
  const GeometryResult points = EvaluateGeometry(map, gt, centres, rng);
  // τ = 1 cm: π·0.01² per 0.01 m² cell ≈ 3.1 % (edges: the grid overhangs nothing).
  EXPECT_NEAR(points.thresholds[0].completeness, M_PI * 0.01 * 0.01 / 0.01, 0.01);
  // Discs lifted 3 cm off the surface: covered at 5 cm, not at 2 cm; precision unchanged.
  for (MapElement& e : map.elements) e.p_W.z() = 0.03f;
  const GeometryResult lifted = EvaluateGeometry(map, gt, GeometryOptions{}, rng);
  EXPECT_EQ(lifted.thresholds[1].completeness, 0.0);
  EXPECT_EQ(lifted.thresholds[2].completeness, 1.0);
  EXPECT_EQ(lifted.thresholds[1].precision, 0.0);
  // Elements without a normal (voxel cells) are balls of their radius: 7.1 cm balls cover the
  // plane too; 3 cm balls 10 cm apart only circles of 3 cm + τ.
  for (MapElement& e : map.elements) {
    e.p_W.z() = 0.0f;
    e.n_W.setZero();
  }
  const GeometryResult balls = EvaluateGeometry(map, gt, GeometryOptions{}, rng);
  EXPECT_EQ(balls.thresholds[0].completeness, 1.0);
  for (MapElement& e : map.elements) e.radius_m = 0.03f;
  const GeometryResult small = EvaluateGeometry(map, gt, GeometryOptions{}, rng);
  EXPECT_NEAR(small.thresholds[0].completeness, M_PI * 0.04 * 0.04 / 0.01, 0.01);
}

// Two squares of 1 m² and 0.25 m²; the map covers only the large one.
TEST(GeometryMetrics, CompletenessIsAreaWeightedOverObservedTriangles) {
  TriangleMesh mesh;
  AddSquare(&mesh, 0.0f, 0.0f, 0.0f, 1.0f, 0);
  AddSquare(&mesh, 5.0f, 5.0f, 0.0f, 0.5f, 0);
  MapCloud map;
  AddElementGrid(&map, 0.0f, 0.0f, 0.0f, 1.0f, kSpacing, 0);
  GeometryOptions options;
  options.thresholds_m = {0.02};

  std::mt19937_64 rng(3);
  const GeometryResult all = EvaluateGeometry(map, GroundTruthSurface(mesh, {}), options, rng);
  // 62500 samples: the binomial standard deviation of the fraction is 0.0016.
  EXPECT_NEAR(all.thresholds[0].completeness, 0.8, 0.005);
  EXPECT_NEAR(all.observed_area_m2, 1.25, 1e-6);

  // Only the large square observed: the small one no longer counts against completeness.
  const GroundTruthSurface seen_large(mesh, {1, 1, 0, 0});
  const GeometryResult observed = EvaluateGeometry(map, seen_large, options, rng);
  EXPECT_EQ(observed.thresholds[0].completeness, 1.0);
  EXPECT_NEAR(observed.observed_area_m2, 1.0, 1e-6);
  // Accuracy still measures against the whole mesh.
  EXPECT_LT(observed.accuracy_m.max, 1e-12);
}

TEST(GeometryMetrics, SameSeedGivesTheSameNumbers) {
  TriangleMesh mesh;
  AddSquare(&mesh, 0.0f, 0.0f, 0.0f, 1.0f, 0);
  MapCloud map;
  AddElementGrid(&map, 0.0f, 0.0f, 0.015f, 0.5f, 0.01f, 0);
  const GroundTruthSurface gt(mesh, {});
  GeometryOptions options;
  options.sampling.density_per_m2 = 2e4;
  std::mt19937_64 rng_a(42), rng_b(42), rng_c(43);
  const GeometryResult a = EvaluateGeometry(map, gt, options, rng_a);
  const GeometryResult b = EvaluateGeometry(map, gt, options, rng_b);
  const GeometryResult c = EvaluateGeometry(map, gt, options, rng_c);
  EXPECT_EQ(a.thresholds[1].completeness, b.thresholds[1].completeness);
  EXPECT_NE(a.thresholds[1].completeness, c.thresholds[1].completeness);
  // Covered: [0, 0.5 + r]² with r = sqrt(0.02² − 0.015²) the in-plane reach at τ = 2 cm;
  // 2·10⁴ samples give a standard deviation of 0.003.
  const double reach = 0.5 + std::sqrt(0.02 * 0.02 - 0.015 * 0.015);
  EXPECT_NEAR(a.thresholds[1].completeness, reach * reach, 0.01);
}

TEST(GeometryMetrics, NonFiniteElementsAreCountedApart) {
  const GroundTruthSurface gt = UnitSquare();
  MapCloud map;
  AddElementGrid(&map, 0.0f, 0.0f, 0.0f, 1.0f, 0.05f, 0);
  map.elements.push_back(testing::ElementAt(NAN, 0.0f, 0.0f, 0));
  std::mt19937_64 rng(4);
  const GeometryResult r = EvaluateGeometry(map, gt, GeometryOptions{}, rng);
  EXPECT_EQ(r.num_invalid_elements, 1u);
  EXPECT_EQ(r.num_elements, map.elements.size() - 1);
  EXPECT_LT(r.accuracy_m.max, 1e-12);
}

TEST(GeometryMetrics, EmptyMapHasZeroCompletenessAndNoAccuracy) {
  const GroundTruthSurface gt = UnitSquare();
  std::mt19937_64 rng(5);
  const GeometryResult r = EvaluateGeometry(MapCloud{}, gt, GeometryOptions{}, rng);
  EXPECT_EQ(r.accuracy_m.count, 0u);
  EXPECT_TRUE(std::isnan(r.accuracy_m.mean));
  EXPECT_EQ(r.thresholds[0].completeness, 0.0);
  EXPECT_TRUE(std::isnan(r.thresholds[0].precision));
}

TEST(GeometryMetrics, InvalidOptionsNameTheField) {
  const GroundTruthSurface gt = UnitSquare();
  std::mt19937_64 rng(6);
  GeometryOptions options;
  options.thresholds_m = {0.02, 0.01};
  testing::ExpectInputError([&] { EvaluateGeometry(MapCloud{}, gt, options, rng); },
                            {"thresholds_m", "increasing"});
  options.thresholds_m = {0.01};
  options.sampling.density_per_m2 = 0.0;
  testing::ExpectInputError([&] { EvaluateGeometry(MapCloud{}, gt, options, rng); },
                            {"sampling.density_per_m2"});
}

TEST(GroundTruthSurface, MovedSurfaceStillAnswersQueries) {
  GroundTruthSurface moved = UnitSquare();
  const GroundTruthSurface surface = std::move(moved);
  EXPECT_NEAR(surface.query().Closest({0.5, 0.5, 0.25}).distance_m, 0.25, 1e-7);
  EXPECT_EQ(surface.num_observed_triangles(), 2u);
}

TEST(GroundTruthSurface, MaskOfTheWrongSizeIsAnInputError) {
  TriangleMesh mesh;
  AddSquare(&mesh, 0.0f, 0.0f, 0.0f, 1.0f, 0);
  testing::ExpectInputError([&] { GroundTruthSurface(mesh, {1, 1, 1}); },
                            {"3 entries", "2 triangles"});
}

}  // namespace
}  // namespace reefmap
