// SLIC superpixels (core/superpixel) on a 640×480 synthetic RGB-D view, whole and per stage.
//
// Compute runs: InitSeeds, (num_iterations − 1) × (AssignOneRound + UpdateSeedsOneRound),
// AssignOneRound, GroupMembers, FitSuperpixels (after Prepare).
//   bench_superpixel --benchmark_repetitions=10 --benchmark_report_aggregates_only=true
// reports medians per stage.

#include <benchmark/benchmark.h>

#include <cmath>
#include <random>

#include "reefmap/core/superpixel/slic.h"
#include "reefmap/core/superpixel/slic_options.h"
#include "reefmap/core/superpixel/internal/slic_steps.h"

namespace reefmap {
namespace {

// A tilted floor and a back wall with a sphere in front; textured patches and mild depth noise,
// with a strip of missing depth as real sensors have.
struct View {
  PinholeCamera camera;
  cv::Mat rgb, depth;
};

const View& TestView() {
  static const View view = [] {
    View v;
    v.rgb.create(v.camera.height, v.camera.width, CV_8UC3);
    v.depth.create(v.camera.height, v.camera.width, CV_32FC1);
    std::mt19937_64 rng(42);
    std::normal_distribution<float> noise(0.0f, 0.003f);
    std::uniform_int_distribution<int> grain(-6, 6);
    const Eigen::Vector3d sphere(0.3, 0.1, 2.2);
    for (int y = 0; y < v.camera.height; ++y) {
      for (int x = 0; x < v.camera.width; ++x) {
        const Eigen::Vector3d r = v.camera.RayZ1(x, y);
        double t = 4.0;                      // back wall z = 4 m
        const double floor_t = 1.2 / r.y();  // floor y = 1.2 m
        if (r.y() > 0.0 && floor_t < t) t = floor_t;
        const double b = r.dot(sphere), a = r.squaredNorm();
        const double disc = b * b - a * (sphere.squaredNorm() - 0.5 * 0.5);
        if (disc > 0.0) t = std::min(t, (b - std::sqrt(disc)) / a);
        const Eigen::Vector3d p = r * t;
        const int checker = (static_cast<int>(std::floor(p.x() * 4)) +
                             static_cast<int>(std::floor(p.y() * 4 + p.z() * 4))) &
                            1;
        const int grey = 70 + 90 * checker + grain(rng);
        v.rgb.at<cv::Vec3b>(y, x) = cv::Vec3b(grey, grey + 20, grey - 20);
        v.depth.at<float>(y, x) = x < 24 ? 0.0f : static_cast<float>(t) + noise(rng);
      }
    }
    return v;
  }();
  return view;
}

// Arguments: OpenMP threads (1, or 0 = all cores) and whether the AVX2 kernels may run (1) or
// the SSE2 baseline is forced (0).
SlicOptions OptionsFor(const benchmark::State& state) {
  SlicOptions options;
  options.num_threads = static_cast<int>(state.range(0));
  options.use_avx2 = state.range(1) != 0;
  return options;
}

// Compute into one reused SuperpixelImage, as a frame loop (SurfelMapper) runs it.
void BM_SlicCompute(benchmark::State& state) {
  const View& v = TestView();
  const SlicSuperpixels slic(OptionsFor(state));
  SuperpixelImage image;
  for (auto _ : state) {
    slic.Compute(v.rgb, v.depth, v.camera, &image);
    benchmark::DoNotOptimize(image.superpixels.data());
  }
  std::size_t valid = 0;
  for (const Superpixel& sp : image.superpixels) valid += sp.valid;
  state.counters["valid_superpixels"] = static_cast<double>(valid);
}

// The same with a new SuperpixelImage per call (fresh pages for the assignment).
void BM_SlicComputeNewResult(benchmark::State& state) {
  const View& v = TestView();
  const SlicSuperpixels slic(OptionsFor(state));
  for (auto _ : state) {
    SuperpixelImage image = slic.Compute(v.rgb, v.depth, v.camera);
    benchmark::DoNotOptimize(image.superpixels.data());
  }
}

void BM_SlicPrepare(benchmark::State& state) {
  const View& v = TestView();
  const SlicOptions options = OptionsFor(state);
  SlicPlanes planes;
  for (auto _ : state) {
    PrepareSlicPlanes(v.rgb, v.depth, v.camera, options, &planes);
    benchmark::DoNotOptimize(planes.intensity_feature.data());
  }
}

// The stages after PrepareSlicPlanes, each on the state it sees inside Compute (after one
// assignment round).
struct Stages {
  SlicOptions options;
  SlicPlanes planes;
  SlicGrid grid;
  std::vector<SlicSeed> seeds;
  std::vector<std::int32_t> assignment;
  SlicMembers members;
  explicit Stages(const SlicOptions& o) : options(o) {
    const View& v = TestView();
    PrepareSlicPlanes(v.rgb, v.depth, v.camera, options, &planes);
    grid = MakeSlicGrid(planes.width, planes.height, options.grid_size_px);
    seeds = InitSlicSeeds(planes, grid, options);
    AssignSlicPixels(planes, grid, seeds, options, &assignment);
    GroupSlicMembers(planes, grid, assignment, options, &members);
  }
};

void BM_SlicInitSeeds(benchmark::State& state) {
  Stages s(OptionsFor(state));
  for (auto _ : state) {
    InitSlicSeeds(s.planes, s.grid, s.options, &s.seeds);
    benchmark::DoNotOptimize(s.seeds.data());
  }
}

void BM_SlicAssignOneRound(benchmark::State& state) {
  Stages s(OptionsFor(state));
  for (auto _ : state) {
    AssignSlicPixels(s.planes, s.grid, s.seeds, s.options, &s.assignment);
    benchmark::DoNotOptimize(s.assignment.data());
  }
}

void BM_SlicUpdateSeedsOneRound(benchmark::State& state) {
  const Stages s(OptionsFor(state));
  std::vector<SlicSeed> seeds;
  for (auto _ : state) {
    seeds = s.seeds;  // 4800 small structs: negligible next to the update
    UpdateSlicSeeds(s.planes, s.grid, s.assignment, s.options, &seeds);
    benchmark::DoNotOptimize(seeds.data());
  }
}

void BM_SlicGroupMembers(benchmark::State& state) {
  Stages s(OptionsFor(state));
  for (auto _ : state) {
    GroupSlicMembers(s.planes, s.grid, s.assignment, s.options, &s.members);
    benchmark::DoNotOptimize(s.members.xy.data());
  }
}

void BM_SlicFitSuperpixels(benchmark::State& state) {
  const Stages s(OptionsFor(state));
  std::vector<Superpixel> superpixels;
  for (auto _ : state) {
    FitSuperpixels(s.members, s.seeds, TestView().camera, s.options, &superpixels);
    benchmark::DoNotOptimize(superpixels.data());
  }
}

#define REEFMAP_SLIC_BENCH(fn)        \
  BENCHMARK(fn)                       \
      ->ArgNames({"threads", "avx2"}) \
      ->Args({1, 1})                  \
      ->Args({0, 1})                  \
      ->UseRealTime()                 \
      ->Unit(benchmark::kMicrosecond)

REEFMAP_SLIC_BENCH(BM_SlicCompute)->Args({1, 0});
REEFMAP_SLIC_BENCH(BM_SlicComputeNewResult);
REEFMAP_SLIC_BENCH(BM_SlicPrepare);
REEFMAP_SLIC_BENCH(BM_SlicInitSeeds);
REEFMAP_SLIC_BENCH(BM_SlicAssignOneRound);
REEFMAP_SLIC_BENCH(BM_SlicUpdateSeedsOneRound);
REEFMAP_SLIC_BENCH(BM_SlicGroupMembers);
REEFMAP_SLIC_BENCH(BM_SlicFitSuperpixels);

}  // namespace
}  // namespace reefmap

BENCHMARK_MAIN();
