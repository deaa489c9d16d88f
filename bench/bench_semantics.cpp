// Per-frame cost of the semantic update (against its per-frame budget): a 640×480 frame segmented into
// 8×8-pixel superpixels (4800), label histograms built from a synthetic label image, and 4800
// slots of a 100,000-slot layer updated. Targets on one thread: binary ≤ 0.3 ms, 20-class
// multi-class ≤ 1 ms. Run with --benchmark_repetitions=9 and read the medians.
//
// The last argument places the frame's slots: 0 = consecutive (surfels created together sit
// together, the common case for a map that appends), 1 = scattered at random over the layer
// (worst case: one cache miss per slot).

#include <benchmark/benchmark.h>

#include <algorithm>
#include <numeric>
#include <random>
#include <vector>

#include "reefmap/core/semantics/measurement.h"
#include "reefmap/core/semantics/semantic_layer.h"

namespace reefmap {
namespace {

constexpr int kWidth = 640;
constexpr int kHeight = 480;
constexpr int kSuperpixelSize = 8;
constexpr std::size_t kMapSlots = 100000;

struct Scene {
  ClassList classes;
  SuperpixelImage superpixels;
  cv::Mat labels;
  std::vector<std::int32_t> slot_of_element;
};

// Superpixels: an 8×8 grid whose borders wobble by a pixel or two, like SLIC output. Labels:
// 40×40 blocks of one class with 10 % of the pixels relabelled at random (segmentation noise)
// and 2 % unknown, so histograms have more than one bin per superpixel.
Scene MakeScene(int num_classes, bool scattered_slots) {
  std::mt19937_64 rng(42);
  Scene scene;
  for (int c = 0; c < num_classes; ++c) {
    scene.classes.Add({std::uint16_t(10 + c), "class" + std::to_string(c), 0, 0, 0});
  }
  const int cols = kWidth / kSuperpixelSize, rows = kHeight / kSuperpixelSize;
  SuperpixelImage& sp = scene.superpixels;
  sp.width = kWidth;
  sp.height = kHeight;
  sp.superpixels.resize(std::size_t(cols) * rows);
  sp.assignment.resize(std::size_t(kWidth) * kHeight);
  std::uniform_int_distribution<int> wobble(-2, 2);
  std::vector<int> column_shift(kHeight), row_shift(kWidth);
  for (int& s : column_shift) s = wobble(rng);
  for (int& s : row_shift) s = wobble(rng);
  for (int v = 0; v < kHeight; ++v) {
    for (int u = 0; u < kWidth; ++u) {
      const int cu = std::clamp((u + column_shift[v]) / kSuperpixelSize, 0, cols - 1);
      const int cv = std::clamp((v + row_shift[u]) / kSuperpixelSize, 0, rows - 1);
      sp.assignment[std::size_t(v) * kWidth + u] = cv * cols + cu;
    }
  }
  std::uniform_int_distribution<int> any_class(0, num_classes - 1);
  std::uniform_real_distribution<double> coin(0.0, 1.0);
  std::vector<int> block_class((kWidth / 40) * (kHeight / 40));
  for (int& c : block_class) c = any_class(rng);
  scene.labels.create(kHeight, kWidth, CV_16UC1);
  for (int v = 0; v < kHeight; ++v) {
    for (int u = 0; u < kWidth; ++u) {
      int c = block_class[(v / 40) * (kWidth / 40) + u / 40];
      const double r = coin(rng);
      if (r < 0.10) c = any_class(rng);
      scene.labels.at<std::uint16_t>(v, u) =
          r > 0.98 ? kUnknownClassId : scene.classes[std::size_t(c)].id;
    }
  }
  std::vector<std::int32_t> slots(kMapSlots);
  std::iota(slots.begin(), slots.end(), 0);
  if (scattered_slots) std::shuffle(slots.begin(), slots.end(), rng);
  scene.slot_of_element.assign(slots.begin(), slots.begin() + sp.superpixels.size());
  return scene;
}

SemanticOptions Options(FusionModel model, int num_classes) {
  SemanticOptions options;
  options.model = model;
  options.num_classes = num_classes;
  return options;
}

void BM_BuildLabelHistograms(benchmark::State& state) {
  const Scene scene = MakeScene(int(state.range(0)), false);
  LabelHistogramBuilder builder;  // as the mapper keeps one
  SemanticMeasurements m;
  for (auto _ : state) {
    builder.Build(scene.superpixels, scene.labels, scene.classes, 0, &m).ThrowIfError();
    benchmark::DoNotOptimize(m.values.data());
  }
}
BENCHMARK(BM_BuildLabelHistograms)->Arg(2)->Arg(20)->Unit(benchmark::kMicrosecond);

// Update only: the measurements of one frame fused into 4800 slots.
void BM_UpdateSlots(benchmark::State& state) {
  const auto model = FusionModel(state.range(0));
  const int k = int(state.range(1));
  const Scene scene = MakeScene(k, state.range(2) != 0);
  SemanticMeasurements m;
  BuildLabelHistograms(scene.superpixels, scene.labels, scene.classes, 0, &m).ThrowIfError();
  SemanticLayer layer(Options(model, k));
  layer.Resize(kMapSlots);
  for (auto _ : state) {
    const SemanticUpdateSummary summary = layer.Update(m, scene.slot_of_element);
    benchmark::DoNotOptimize(summary.num_updated);
  }
  state.SetLabel(FusionModelName(model));
}
BENCHMARK(BM_UpdateSlots)
    ->ArgsProduct({{int(FusionModel::kBinaryLogOdds)}, {2}, {0, 1}})
    ->ArgsProduct({{int(FusionModel::kMulticlassLogOdds), int(FusionModel::kBayesian),
                    int(FusionModel::kMajority)},
                   {20},
                   {0, 1}})
    ->Unit(benchmark::kMicrosecond);

// The whole per-frame semantic cost the surfel pipeline pays: histograms + update.
void BM_SemanticFrame(benchmark::State& state) {
  const auto model = FusionModel(state.range(0));
  const int k = int(state.range(1));
  const Scene scene = MakeScene(k, state.range(2) != 0);
  SemanticLayer layer(Options(model, k));
  layer.Resize(kMapSlots);
  LabelHistogramBuilder builder;
  SemanticMeasurements m;
  for (auto _ : state) {
    builder.Build(scene.superpixels, scene.labels, scene.classes, 0, &m).ThrowIfError();
    const SemanticUpdateSummary summary = layer.Update(m, scene.slot_of_element);
    benchmark::DoNotOptimize(summary.num_updated);
  }
  state.SetLabel(FusionModelName(model));
}
BENCHMARK(BM_SemanticFrame)
    ->ArgsProduct({{int(FusionModel::kBinaryLogOdds)}, {2}, {0, 1}})
    ->ArgsProduct({{int(FusionModel::kMulticlassLogOdds), int(FusionModel::kBayesian),
                    int(FusionModel::kMajority)},
                   {20},
                   {0, 1}})
    ->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace reefmap

BENCHMARK_MAIN();
