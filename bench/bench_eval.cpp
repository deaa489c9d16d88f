// Cost of the map evaluation on a reef-sized case: a 4 m × 4 m wavy terrain of 80,000
// triangles (2 cm grid) and a map of N surfels 1 cm above it with 5 mm of jitter.
//   BM_ClosestPoint        one exact Embree point query (accuracy, semantic matching)
//   BM_EvaluateGeometry/N  accuracy + completeness (0.8 M samples at the default density), points
//   BM_EvaluateGeometryExtent/N  the same map as 2 cm surfels: accuracy and precision on 32
//                          disc samples each
//   BM_MapSemantics/N      nearest-triangle class per element, both confusion matrices
// Run with --benchmark_repetitions=5 --benchmark_report_aggregates_only=true; read the medians.

#include <benchmark/benchmark.h>

#include <cmath>
#include <random>

#include "reefmap/eval/geometry/geometry_metrics.h"
#include "reefmap/eval/semantics/map_semantics.h"

namespace reefmap {
namespace {

constexpr int kGrid = 200;         // cells per side
constexpr float kCellM = 0.02f;    // 4 m × 4 m

float Height(float x, float y) { return 0.2f * std::sin(2.0f * x) * std::cos(1.5f * y); }

const GroundTruthSurface& Terrain() {
  static const GroundTruthSurface* surface = [] {
    TriangleMesh mesh;
    for (int j = 0; j <= kGrid; ++j) {
      for (int i = 0; i <= kGrid; ++i) {
        const float x = i * kCellM, y = j * kCellM;
        mesh.vertices.emplace_back(x, y, Height(x, y));
      }
    }
    const auto v = [](int i, int j) { return j * (kGrid + 1) + i; };
    for (int j = 0; j < kGrid; ++j) {
      for (int i = 0; i < kGrid; ++i) {
        const std::uint16_t cls = (i / 20 + j / 20) % 2;
        mesh.AddTriangle({v(i, j), v(i + 1, j), v(i + 1, j + 1)}, cls, kNoInstanceId, {0, 0, 0});
        mesh.AddTriangle({v(i, j), v(i + 1, j + 1), v(i, j + 1)}, cls, kNoInstanceId, {0, 0, 0});
      }
    }
    return new GroundTruthSurface(mesh, {});
  }();
  return *surface;
}

MapCloud NoisyMap(std::size_t n) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<float> xy(0.0f, kGrid * kCellM);
  std::normal_distribution<float> jitter(0.0f, 0.005f);
  MapCloud map;
  map.elements.resize(n);
  for (MapElement& e : map.elements) {
    const float x = xy(rng), y = xy(rng);
    e.p_W = Eigen::Vector3f(x, y, Height(x, y) + 0.01f + jitter(rng));
    e.area_m2 = 1e-4f;
    e.label = (x > 2.0f) ? 1 : 0;
  }
  return map;
}

void BM_ClosestPoint(benchmark::State& state) {
  const GroundTruthSurface& gt = Terrain();
  const MapCloud map = NoisyMap(4096);
  std::size_t i = 0;
  for (auto _ : state) {
    const Eigen::Vector3d p = map.elements[i++ & 4095].p_W.cast<double>();
    benchmark::DoNotOptimize(gt.query().Closest(p));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_ClosestPoint);

void BM_EvaluateGeometry(benchmark::State& state) {
  const GroundTruthSurface& gt = Terrain();
  const MapCloud map = NoisyMap(static_cast<std::size_t>(state.range(0)));
  for (auto _ : state) {
    std::mt19937_64 rng(1);
    benchmark::DoNotOptimize(EvaluateGeometry(map, gt, GeometryOptions{}, rng));
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_EvaluateGeometry)->Arg(100000)->Arg(400000)->Unit(benchmark::kMillisecond);

void BM_EvaluateGeometryExtent(benchmark::State& state) {
  const GroundTruthSurface& gt = Terrain();
  MapCloud map = NoisyMap(static_cast<std::size_t>(state.range(0)));
  for (MapElement& e : map.elements) {
    e.n_W = Eigen::Vector3f::UnitZ();
    e.radius_m = 0.02f;
  }
  for (auto _ : state) {
    std::mt19937_64 rng(1);
    benchmark::DoNotOptimize(EvaluateGeometry(map, gt, GeometryOptions{}, rng));
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_EvaluateGeometryExtent)->Arg(100000)->Unit(benchmark::kMillisecond);

void BM_MapSemantics(benchmark::State& state) {
  const GroundTruthSurface& gt = Terrain();
  const MapCloud map = NoisyMap(static_cast<std::size_t>(state.range(0)));
  const ClassList classes({{0, "sand"}, {1, "coral"}});
  for (auto _ : state) {
    benchmark::DoNotOptimize(EvaluateMapSemantics(map, gt, classes, MapSemanticsOptions{}));
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_MapSemantics)->Arg(100000)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace reefmap

BENCHMARK_MAIN();
