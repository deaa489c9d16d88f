#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <random>
#include <utility>

#include <gtest/gtest.h>

#include "eval_test_util.h"
#include "reefmap/datasets/scenes/primitives.h"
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

// Reference distance from p to a triangle, written apart from the code under test: the plane
// distance when p projects inside (same-side tests against each edge), else the nearest edge.
double ReferencePointSegment(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const Eigen::Vector3d ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (a + t * ab - p).norm();
}
double ReferencePointTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                              const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d n = (b - a).cross(c - a);
  if (n.norm() > 1e-15) {
    const Eigen::Vector3d u = n.normalized();
    const Eigen::Vector3d q = p - (p - a).dot(u) * u;
    const bool inside = (b - a).cross(q - a).dot(u) >= 0 && (c - b).cross(q - b).dot(u) >= 0 &&
                        (a - c).cross(q - c).dot(u) >= 0;
    if (inside) return std::abs((p - a).dot(u));
  }
  return std::min({ReferencePointSegment(p, a, b), ReferencePointSegment(p, b, c),
                   ReferencePointSegment(p, c, a)});
}
double ReferenceDistance(const TriangleMesh& mesh, const Eigen::Vector3d& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3i& t : mesh.triangles) {
    best = std::min(best, ReferencePointTriangle(p, mesh.vertices[t[0]].cast<double>(),
                                                 mesh.vertices[t[1]].cast<double>(),
                                                 mesh.vertices[t[2]].cast<double>()));
  }
  return best;
}

// Brute force over a dense polar grid of the disc (equal-area cells): the fraction of the disc
// within each τ and the mean distance.
struct DiscReference {
  std::vector<double> fraction;
  double mean_m = 0.0;
};
DiscReference ReferenceDisc(const TriangleMesh& mesh, const Eigen::Vector3d& c,
                            const Eigen::Vector3d& n, double r, const std::vector<double>& taus) {
  Eigen::Vector3d u = n.unitOrthogonal(), v = n.cross(u);
  const int rings = 24, sectors = 48;
  DiscReference ref;
  ref.fraction.assign(taus.size(), 0.0);
  for (int i = 0; i < rings; ++i) {
    const double rho = r * std::sqrt((i + 0.5) / rings);
    for (int j = 0; j < sectors; ++j) {
      const double phi = 2.0 * M_PI * (j + 0.5) / sectors;
      const double d = ReferenceDistance(mesh, c + rho * (std::cos(phi) * u + std::sin(phi) * v));
      ref.mean_m += d;
      for (std::size_t k = 0; k < taus.size(); ++k) ref.fraction[k] += d <= taus[k];
    }
  }
  const double count = rings * sectors;
  ref.mean_m /= count;
  for (double& f : ref.fraction) f /= count;
  return ref;
}

// A sphere of 0.5 m and one surfel on its equator at +x: right, tilted 45° about y, or three
// times its right radius. Centres call all three perfect; the extent sees the two wrong ones.
TEST(GeometryMetrics, ExtentPrecisionCatchesTiltedAndOversizedSurfels) {
  const TriangleMesh sphere = MakeEllipsoid(Eigen::Vector3f::Constant(0.5f), 48, SurfaceAttributes{});
  const GroundTruthSurface gt(sphere, {});
  const Eigen::Vector3d centre(0.5, 0.0, 0.0);
  struct Case {
    const char* name;
    Eigen::Vector3d normal;
    double radius;
  };
  const double s = std::sqrt(0.5);
  const std::vector<Case> cases = {{"right", {1.0, 0.0, 0.0}, 0.05},
                                   {"tilted 45 deg", {s, 0.0, s}, 0.05},
                                   {"3x too large", {1.0, 0.0, 0.0}, 0.15}};
  GeometryOptions options;  // τ = 1, 2, 5 cm
  for (const Case& c : cases) {
    MapCloud map;
    MapElement e = testing::ElementAt(0.5f, 0.0f, 0.0f, 0);
    e.n_W = c.normal.cast<float>();
    e.radius_m = static_cast<float>(c.radius);
    map.elements.push_back(e);
    std::mt19937_64 rng(1);
    const GeometryResult r = EvaluateGeometry(map, gt, options, rng);
    options.extent_samples = 1024;
    const GeometryResult fine = EvaluateGeometry(map, gt, options, rng);
    options.extent_samples = GeometryOptions{}.extent_samples;
    const DiscReference ref = ReferenceDisc(sphere, centre, c.normal, c.radius, options.thresholds_m);
    EXPECT_NEAR(fine.accuracy_extent_m.mean, ref.mean_m, 0.02 * ref.mean_m + 1e-4) << c.name;
    EXPECT_NEAR(r.accuracy_extent_m.mean, ref.mean_m, 0.06 * ref.mean_m + 2e-4) << c.name;
    for (std::size_t k = 0; k < options.thresholds_m.size(); ++k) {
      const ThresholdScores& t = r.thresholds[k];
      EXPECT_EQ(t.precision_centres, 1.0) << c.name;  // the centre lies on the sphere
      EXPECT_EQ(t.precision, t.precision_extent);     // the default reports the extent
      EXPECT_NEAR(fine.thresholds[k].precision_extent, ref.fraction[k], 0.01) << c.name << " τ " << t.threshold_m;
      EXPECT_NEAR(t.precision_extent, ref.fraction[k], 0.04) << c.name << " τ " << t.threshold_m;
    }
    if (std::string(c.name) == "right") {
      for (const ThresholdScores& t : r.thresholds) EXPECT_EQ(t.precision_extent, 1.0);
      EXPECT_LT(r.accuracy_m.max, 0.006);  // rim 2.5 mm below the tangent plane, facets ~1 mm
    } else {
      EXPECT_LT(r.thresholds[0].precision_extent, 0.6) << c.name;
      EXPECT_LT(r.thresholds[1].precision_extent, 0.95) << c.name;
      EXPECT_GT(r.accuracy_m.mean, 5.0 * r.accuracy_centres_m.mean + 0.005) << c.name;
    }
  }
}

// An unoriented cell is a ball sampled by volume: centred on a plane, its fraction within τ is
// the slab |z| ≤ τ of the ball, (3/2)(τ/r) − (1/2)(τ/r)³, and its mean distance 3r/8.
TEST(GeometryMetrics, ExtentOfACellIsItsBall) {
  TriangleMesh mesh;
  testing::AddSquare(&mesh, -1.0f, -1.0f, 0.0f, 2.0f, 0);
  const GroundTruthSurface gt(mesh, {});
  MapCloud map;
  MapElement e = testing::ElementAt(0.0f, 0.0f, 0.0f, 0);
  e.radius_m = 0.025f;
  map.elements.push_back(e);
  GeometryOptions options;
  options.thresholds_m = {0.01, 0.02, 0.03};
  options.extent_samples = 4096;
  std::mt19937_64 rng(2);
  const GeometryResult r = EvaluateGeometry(map, gt, options, rng);
  for (const ThresholdScores& t : r.thresholds) {
    const double q = std::min(1.0, t.threshold_m / 0.025);
    EXPECT_NEAR(t.precision_extent, 1.5 * q - 0.5 * q * q * q, 0.01) << t.threshold_m;
  }
  EXPECT_NEAR(r.accuracy_extent_m.mean, 3.0 * 0.025 / 8.0, 2e-4);
  EXPECT_EQ(r.thresholds[0].precision_centres, 1.0);
  // A point (radius 0) is its centre under both variants.
  map.elements[0].radius_m = 0.0f;
  map.elements[0].p_W.z() = 0.015f;
  const GeometryResult point = EvaluateGeometry(map, gt, options, rng);
  EXPECT_EQ(point.thresholds[0].precision_extent, 0.0);
  EXPECT_EQ(point.thresholds[1].precision_extent, 1.0);
  EXPECT_NEAR(point.accuracy_extent_m.mean, 0.015, 1e-6);
}

TEST(GeometryMetrics, PrecisionElementsSelectsWhatTheDefaultKeysReport) {
  TriangleMesh mesh;
  testing::AddSquare(&mesh, -1.0f, -1.0f, 0.0f, 2.0f, 0);
  const GroundTruthSurface gt(mesh, {});
  MapCloud map;
  AddElementGrid(&map, -0.5f, -0.5f, 0.0f, 1.0f, 0.1f, 0);
  for (MapElement& e : map.elements) {
    e.n_W = Eigen::Vector3f(0.6f, 0.0f, 0.8f);  // 37° off
    e.radius_m = 0.05f;
  }
  GeometryOptions options;
  std::mt19937_64 rng(3);
  const GeometryResult extent = EvaluateGeometry(map, gt, options, rng);
  options.precision_elements = PrecisionElements::kCentres;
  const GeometryResult centres = EvaluateGeometry(map, gt, options, rng);
  EXPECT_EQ(extent.precision_elements, PrecisionElements::kExtent);
  EXPECT_EQ(centres.precision_elements, PrecisionElements::kCentres);
  for (std::size_t k = 0; k < extent.thresholds.size(); ++k) {
    EXPECT_EQ(extent.thresholds[k].precision, extent.thresholds[k].precision_extent);
    EXPECT_EQ(extent.thresholds[k].fscore, extent.thresholds[k].fscore_extent);
    EXPECT_EQ(centres.thresholds[k].precision, centres.thresholds[k].precision_centres);
    EXPECT_EQ(centres.thresholds[k].fscore, centres.thresholds[k].fscore_centres);
    EXPECT_EQ(centres.thresholds[k].precision_extent, extent.thresholds[k].precision_extent);
  }
  EXPECT_LT(extent.thresholds[0].precision, centres.thresholds[0].precision);
  EXPECT_EQ(extent.accuracy_m.mean, extent.accuracy_extent_m.mean);
  EXPECT_EQ(centres.accuracy_m.mean, centres.accuracy_centres_m.mean);
  options.extent_samples = 0;
  testing::ExpectInputError([&] { EvaluateGeometry(map, gt, options, rng); }, {"extent_samples"});
}

// A unit square of two triangles at level 2 (four sub-triangles each) of which three of eight
// are observed: the observed area is 3/8 m² and every sample lies on an observed sub-triangle,
// each observed one drawing its share.
TEST(GeometryMetrics, SamplesCoverOnlyTheObservedSubTriangles) {
  TriangleMesh mesh;
  testing::AddSquare(&mesh, 0.0f, 0.0f, 0.0f, 1.0f, 0);
  // Triangle 0: sub-triangles 0 and 3; triangle 1: sub-triangle 2.
  const SurfaceVisibility visible =
      SurfaceVisibility::FromBits({2, 2}, {0, 1, 2}, {0b1001, 0b0100}, 0.5);
  const GroundTruthSurface gt(mesh, visible);
  EXPECT_NEAR(gt.observed_area_m2(), 3.0 / 8.0, 1e-6);
  EXPECT_EQ(gt.num_observed_triangles(), 2u);
  SurfaceSamplingOptions options;
  options.density_per_m2 = 8e4;
  std::mt19937_64 rng(5);
  const SurfaceSamples samples = SampleObservedSurface(gt, options, rng);
  ASSERT_EQ(samples.points.size(), 30000u);
  std::map<std::pair<std::uint32_t, std::uint64_t>, int> counts;
  for (std::size_t i = 0; i < samples.points.size(); ++i) {
    const std::uint32_t t = samples.triangles[i];
    const Eigen::Vector3i& tri = mesh.triangles[t];
    const Eigen::Vector2d st = TriangleBarycentric(samples.points[i], mesh.vertices[tri[0]].cast<double>(),
                                                   mesh.vertices[tri[1]].cast<double>(),
                                                   mesh.vertices[tri[2]].cast<double>());
    ++counts[{t, SubTriangleIndex(st.x(), st.y(), 2)}];
  }
  ASSERT_EQ(counts.size(), 3u);
  for (const auto& [key, n] : counts) {
    EXPECT_TRUE(visible.IsVisible(key.first, key.second));
    EXPECT_NEAR(n, 10000, 300) << key.first << "/" << key.second;  // σ ≈ 82
  }
  // Completeness of a map over the observed part only is 1 (its denominator is that part).
  MapCloud map;
  for (const Eigen::Vector3d& p : samples.points) {
    map.elements.push_back(testing::ElementAt(float(p.x()), float(p.y()), 0.0f, 0));
  }
  const GeometryResult r = EvaluateGeometry(map, gt, GeometryOptions{}, rng);
  EXPECT_NEAR(r.observed_area_m2, 3.0 / 8.0, 1e-6);
  EXPECT_GT(r.thresholds[0].completeness, 0.999);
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

// The closest observed point against brute force over every observed sub-triangle: a square of
// two triangles at level 8 with a random half of its sub-triangles observed, queried from
// points above and beside it.
TEST(GroundTruthSurface, ClosestObservedPointMatchesBruteForce) {
  TriangleMesh mesh;
  testing::AddSquare(&mesh, 0.0f, 0.0f, 0.0f, 1.0f, 0);
  const std::uint32_t n = 8;
  std::mt19937_64 rng(9);
  std::vector<std::uint64_t> words = {rng() & rng(), rng() | rng()};  // ~25 % and ~75 % observed
  const GroundTruthSurface gt(mesh, SurfaceVisibility::FromBits({n, n}, {0, 1, 2}, words, 0.2));
  // Reference: every observed sub-triangle's corners, by the test's own enumeration.
  std::vector<std::array<Eigen::Vector3d, 3>> observed;
  for (std::size_t t = 0; t < 2; ++t) {
    const Eigen::Vector3i& tri = mesh.triangles[t];
    const Eigen::Vector3d a = mesh.vertices[tri[0]].cast<double>();
    const Eigen::Vector3d u = (mesh.vertices[tri[1]].cast<double>() - a) / n;
    const Eigen::Vector3d v = (mesh.vertices[tri[2]].cast<double>() - a) / n;
    for (std::uint32_t i = 0; i < n; ++i) {
      for (std::uint32_t j = 0; i + j < n; ++j) {
        const Eigen::Vector3d o = a + double(i) * u + double(j) * v;
        if (gt.visibility().IsVisible(t, SubTriangleIndex((i + 1.0 / 3) / n, (j + 1.0 / 3) / n, n))) {
          observed.push_back({o, o + u, o + v});
        }
        if (i + j + 1 < n &&
            gt.visibility().IsVisible(t, SubTriangleIndex((i + 2.0 / 3) / n, (j + 2.0 / 3) / n, n))) {
          observed.push_back({o + u, o + u + v, o + v});
        }
      }
    }
  }
  ASSERT_GT(observed.size(), 40u);
  ASSERT_LT(observed.size(), 100u);
  std::uniform_real_distribution<double> xy(-0.2, 1.2), z(-0.1, 0.1);
  int found = 0;
  for (int k = 0; k < 2000; ++k) {
    const Eigen::Vector3d p(xy(rng), xy(rng), z(rng));
    double reference = std::numeric_limits<double>::infinity();
    for (const auto& tri : observed) reference = std::min(reference, ReferencePointTriangle(p, tri[0], tri[1], tri[2]));
    const ClosestSurfacePoint c = gt.ClosestObserved(p, 0.15);
    if (reference > 0.15) {
      EXPECT_FALSE(c.found) << p.transpose();
      continue;
    }
    ++found;
    ASSERT_TRUE(c.found) << p.transpose();
    EXPECT_NEAR(c.distance_m, reference, 1e-9) << p.transpose();
    double on_observed = std::numeric_limits<double>::infinity();  // the point lies on one
    for (const auto& tri : observed) on_observed = std::min(on_observed, ReferencePointTriangle(c.point, tri[0], tri[1], tri[2]));
    EXPECT_LT(on_observed, 1e-9);
  }
  EXPECT_GT(found, 1000);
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
