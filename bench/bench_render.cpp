// Embree renderer throughput: 640×480 RGB + depth + labels of the default coral reef
// (~320k triangles). Issue target: ≥ 60 Mrays/s on 2 cores (≤ 5 ms per frame).
//
// Arguments: threads, view (0 = nadir survey 3 m above the reef, 1 = oblique view 30° below the
// horizon across the whole reef, the worst case: long grazing rays through many colonies).

#include <benchmark/benchmark.h>

#include "reefmap/datasets/render/renderer.h"
#include "reefmap/datasets/scenes/coral_reef.h"
#include "reefmap/datasets/trajectory/trajectory.h"

namespace {

const reefmap::Scene& Reef() {
  static const reefmap::Scene scene = reefmap::BuildCoralReef(reefmap::CoralReefOptions{}, 7);
  return scene;
}

reefmap::SE3d View(int view) {
  if (view == 0) {
    return reefmap::LookAt({1.0, 0.5, 4.5}, {1.0, 0.5, 0.0}, Eigen::Vector3d::UnitX());
  }
  return reefmap::LookAt({-6.0, -8.0, 5.5}, {2.0, 2.0, 1.0}, Eigen::Vector3d::UnitZ());
}

void BM_RenderCoralReef(benchmark::State& state) {
  reefmap::RenderOptions options;
  options.render_normals = false;
  options.render_instances = false;
  options.num_threads = static_cast<int>(state.range(0));
  reefmap::Renderer renderer(Reef().mesh, options);
  const reefmap::PinholeCamera camera;  // 640×480, f = 525
  const reefmap::SE3d T_W_C = View(static_cast<int>(state.range(1)));
  std::int64_t rays = 0, hits = 0;
  for (auto _ : state) {
    const reefmap::RenderedFrame frame = renderer.Render(camera, T_W_C);
    benchmark::DoNotOptimize(frame.depth_m.data);
    rays += frame.stats.rays;
    hits += frame.stats.hits;
  }
  state.counters["triangles"] = static_cast<double>(Reef().mesh.num_triangles());
  state.counters["hit_fraction"] = static_cast<double>(hits) / static_cast<double>(rays);
  state.counters["rays_per_s"] =
      benchmark::Counter(static_cast<double>(rays), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_RenderCoralReef)
    ->ArgNames({"threads", "view"})
    ->ArgsProduct({{1, 2}, {0, 1}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
