// Per-frame integration time of the baseline mappers (against the baselines' per-frame speed goals) at 640×480 on the
// same synthetic frames, at 2, 5 and 10 cm voxels, plus the map's bytes after the run.
//
// Scene: the height field z = 0.15 sin(2x) cos(1.5y) seen from 1.5 m above by a camera moving
// 5 cm per frame along x with a slow yaw; depth by exact ray-surface intersection (Newton),
// labels by the sign of the height (two classes). The TSDF mappers use truncation = 4 voxels
// and allocate blocks from every 4th pixel (Open3D's default). The voxel baseline must stay
// within 2× of Open3D's ScalableTSDFVolume at the same voxel size ("voxel_geometry" is the
// like-for-like case: no labels, as Open3D has none).
//
// The surfel ablation runs on the same frames: the pixel-surfel mapper (argument: pixel_stride)
// against the SLIC surfel mapper (argument: grid_size_px, one SLIC thread), with the same
// fusion, keyframe and semantic options and per-stage counters; BM_PixelBlocks times the block
// extraction alone.
//
// BM_SurfelVsOpen3D maps 40 frames with the SLIC surfel mapper and Open3D's ScalableTSDFVolume
// (2 cm) in turn and reports the ratio of their median frame times.
//
// One iteration integrates the next frame into a map that keeps growing, as in a sequence.
// Run: bench_baselines --benchmark_repetitions=3 --benchmark_report_aggregates_only=true

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "reefmap/core/baselines/octomap_mapper.h"
#include "reefmap/core/baselines/pixel_surfel_mapper.h"
#include "reefmap/core/baselines/voxel_mapper.h"
#include "reefmap/core/mapping/surfel_mapper.h"
#ifdef REEFMAP_HAVE_OPEN3D
#include "reefmap/core/baselines/open3d_tsdf_mapper.h"
#endif

namespace reefmap {
namespace {

constexpr int kFrames = 8;

double Height(double x, double y) { return 0.15 * std::sin(2.0 * x) * std::cos(1.5 * y); }

PinholeCamera BenchCamera() { return PinholeCamera{}; }  // 640×480, f = 525 (TUM-like)

ClassList BenchClasses() {
  return ClassList({{0, "sand", 200, 180, 120}, {1, "coral", 220, 80, 60}});
}

Frame RenderFrame(const PinholeCamera& camera, int i) {
  Frame f;
  f.index = std::size_t(i);
  f.has_pose = true;
  const Eigen::Matrix3d down = (Eigen::Matrix3d() << 1, 0, 0, 0, -1, 0, 0, 0, -1).finished();
  f.T_W_C.linear() =
      Eigen::AngleAxisd(0.03 * i, Eigen::Vector3d::UnitZ()).toRotationMatrix() * down;
  f.T_W_C.translation() = Eigen::Vector3d(0.05 * i, 0.0, 1.5);
  f.depth_m = cv::Mat(camera.height, camera.width, CV_32FC1, cv::Scalar(0.0f));
  f.rgb = cv::Mat(camera.height, camera.width, CV_8UC3);
  f.labels = cv::Mat(camera.height, camera.width, CV_16UC1);
  const Eigen::Matrix3d R = f.T_W_C.rotation();
  const Eigen::Vector3d o = f.T_W_C.translation();
  for (int v = 0; v < camera.height; ++v) {
    for (int u = 0; u < camera.width; ++u) {
      const Eigen::Vector3d r = R * camera.RayZ1(u, v);  // z-depth t along r
      double t = (o.z() - 0.0) / -r.z();
      for (int k = 0; k < 12; ++k) {  // Newton on g(t) = o.z + t r.z − h(o.xy + t r.xy)
        const double x = o.x() + t * r.x(), y = o.y() + t * r.y();
        const double hx = 0.3 * std::cos(2.0 * x) * std::cos(1.5 * y);
        const double hy = -0.225 * std::sin(2.0 * x) * std::sin(1.5 * y);
        const double g = o.z() + t * r.z() - Height(x, y);
        t -= g / (r.z() - hx * r.x() - hy * r.y());
      }
      const Eigen::Vector3d p = o + t * r;
      const bool coral = Height(p.x(), p.y()) > 0.0;
      f.depth_m.at<float>(v, u) = float(t);
      f.labels.at<std::uint16_t>(v, u) = coral ? 1 : 0;
      f.rgb.at<cv::Vec3b>(v, u) = coral ? cv::Vec3b(220, 80, 60) : cv::Vec3b(200, 180, 120);
    }
  }
  return f;
}

const std::vector<Frame>& Frames() {
  static const std::vector<Frame> frames = [] {
    std::vector<Frame> f;
    for (int i = 0; i < kFrames; ++i) f.push_back(RenderFrame(BenchCamera(), i));
    return f;
  }();
  return frames;
}

using Factory = std::function<std::unique_ptr<Mapper>(float voxel_m)>;

// `stage_counters`: also report the mean ms per frame of the named stages.
void RunMapper(benchmark::State& state, std::unique_ptr<Mapper> mapper,
               const std::vector<std::string>& stage_counters = {}) {
  const std::vector<Frame>& frames = Frames();
  std::vector<double> stage_ms(stage_counters.size(), 0.0);
  std::size_t next = 0;
  for (auto _ : state) {
    const IntegrateResult r = mapper->Integrate(frames[next % frames.size()]);
    if (!r.status.ok()) state.SkipWithError(r.status.message().c_str());
    for (const auto& [name, ms] : r.timings.stages_ms) {
      for (std::size_t i = 0; i < stage_counters.size(); ++i) {
        if (name == stage_counters[i]) stage_ms[i] += ms;
      }
    }
    ++next;
  }
  for (std::size_t i = 0; i < stage_counters.size(); ++i) {
    state.counters[stage_counters[i] + "_ms"] = stage_ms[i] / double(std::max<std::size_t>(next, 1));
  }
  const MapperStats stats = mapper->Stats();
  state.counters["map_MB"] = double(stats.map_bytes) / (1024.0 * 1024.0);
  state.counters["elements"] = double(stats.num_elements);
}

void RunIntegration(benchmark::State& state, const Factory& make) {
  RunMapper(state, make(float(state.range(0)) / 100.0f));
}

void BM_OctoMap(benchmark::State& state) {
  RunIntegration(state, [](float voxel_m) {
    OctoMapMapperOptions o;
    o.resolution_m = voxel_m;
    return std::make_unique<OctoMapMapper>(BenchCamera(), BenchClasses(), o);
  });
}

VoxelMapperOptions VoxelOptions(float voxel_m) {
  VoxelMapperOptions o;
  o.voxel_size_m = voxel_m;
  o.truncation_distance_m = 4.0f * voxel_m;
  o.allocation_pixel_stride = 4;
  return o;
}

void BM_Voxel(benchmark::State& state) {
  RunIntegration(state, [](float voxel_m) {
    return std::make_unique<VoxelMapper>(BenchCamera(), BenchClasses(), VoxelOptions(voxel_m));
  });
}

void BM_VoxelGeometry(benchmark::State& state) {
  RunIntegration(state, [](float voxel_m) {
    return std::make_unique<VoxelMapper>(BenchCamera(), ClassList(), VoxelOptions(voxel_m));
  });
}

// Arguments: voxel size in cm. Iterations = frames, so every repetition maps the same sequence.
#define REEFMAP_BASELINE_BENCH(fn) \
  BENCHMARK(fn)->Arg(2)->Arg(5)->Arg(10)->Iterations(kFrames)->Unit(benchmark::kMillisecond)->UseRealTime()

REEFMAP_BASELINE_BENCH(BM_OctoMap);
REEFMAP_BASELINE_BENCH(BM_Voxel);
REEFMAP_BASELINE_BENCH(BM_VoxelGeometry);

// Argument: pixel_stride (pixel surfels) or grid_size_px (SLIC surfels), pixels. "superpixels"
// is SLIC for the surfel mapper and the block extraction for the pixel surfels.
const std::vector<std::string> kSurfelStages = {"superpixels", "association", "fusion",
                                                "initialisation"};

void BM_PixelSurfel(benchmark::State& state) {
  PixelSurfelMapperOptions o;
  o.pixel_stride = int(state.range(0));
  RunMapper(state, std::make_unique<PixelSurfelMapper>(BenchCamera(), BenchClasses(), o),
            kSurfelStages);
}

void BM_Surfel(benchmark::State& state) {
  SurfelMapperOptions o;
  o.superpixels.grid_size_px = int(state.range(0));
  o.superpixels.num_threads = 1;
  RunMapper(state, std::make_unique<SurfelMapper>(BenchCamera(), BenchClasses(), o), kSurfelStages);
}

// The block extraction alone (the pixel surfels' "superpixels" stage) on the first frame.
void BM_PixelBlocks(benchmark::State& state) {
  PixelSurfelMapperOptions o;
  o.pixel_stride = int(state.range(0));
  const Frame& frame = Frames().front();
  SuperpixelImage blocks;
  for (auto _ : state) {
    ExtractPixelBlocks(frame, BenchCamera(), o, &blocks);
    benchmark::DoNotOptimize(blocks.superpixels.data());
  }
  state.counters["blocks"] = double(blocks.superpixels.size());
}
BENCHMARK(BM_PixelBlocks)->Arg(1)->Arg(2)->Arg(4)->Arg(8)->Unit(benchmark::kMillisecond);

BENCHMARK(BM_PixelSurfel)->Arg(1)->Arg(2)->Arg(4)->Arg(8)->Iterations(kFrames)
    ->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Surfel)->Arg(4)->Arg(8)->Iterations(kFrames)->Unit(benchmark::kMillisecond)->UseRealTime();

#ifdef REEFMAP_HAVE_OPEN3D
void BM_Open3D(benchmark::State& state) {
  RunIntegration(state, [](float voxel_m) {
    Open3DTsdfMapperOptions o;
    o.voxel_size_m = voxel_m;
    o.truncation_distance_m = 4.0f * voxel_m;
    return std::make_unique<Open3DTsdfMapper>(BenchCamera(), ClassList(), o);
  });
}
REEFMAP_BASELINE_BENCH(BM_Open3D);

double MedianOf(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

// reefmap's surfel mapper (one thread, labels fused) and Open3D's ScalableTSDFVolume at 2 cm on
// the same 40 frames, alternating frame by frame in this one process so that both see the same
// machine state; counters are medians over the frames and their ratio (open3d / surfel, > 1:
// the surfel mapper is faster). Open3D's own OpenMP loops take every core they may: pin the
// process to one core (taskset -c 0) for a one-thread comparison.
void BM_SurfelVsOpen3D(benchmark::State& state) {
  constexpr int kComparisonFrames = 40;
  std::vector<Frame> frames;
  for (int i = 0; i < kComparisonFrames; ++i) frames.push_back(RenderFrame(BenchCamera(), i));
  std::vector<double> surfel_ms, surfel_cpu_ms, open3d_ms;
  for (auto _ : state) {
    SurfelMapperOptions surfel_options;
    surfel_options.superpixels.num_threads = 1;
    SurfelMapper surfel(BenchCamera(), BenchClasses(), surfel_options);
    Open3DTsdfMapperOptions open3d_options;
    open3d_options.voxel_size_m = 0.02f;
    open3d_options.truncation_distance_m = 0.08f;
    Open3DTsdfMapper open3d(BenchCamera(), ClassList(), open3d_options);
    for (const Frame& frame : frames) {
      const IntegrateResult s = surfel.Integrate(frame);
      const IntegrateResult o = open3d.Integrate(frame);
      if (!s.status.ok() || !o.status.ok()) {
        state.SkipWithError("a frame was rejected");
        return;
      }
      surfel_ms.push_back(s.timings.TotalMs());
      surfel_cpu_ms.push_back(s.timings.TotalCpuMs());
      open3d_ms.push_back(o.timings.TotalMs());
    }
  }
  const double surfel = MedianOf(surfel_ms), open3d = MedianOf(open3d_ms);
  state.counters["surfel_ms"] = surfel;
  state.counters["surfel_cpu_ms"] = MedianOf(surfel_cpu_ms);
  state.counters["open3d_ms"] = open3d;
  state.counters["open3d_over_surfel"] = open3d / surfel;
}
BENCHMARK(BM_SurfelVsOpen3D)->Iterations(1)->Unit(benchmark::kMillisecond)->UseRealTime();
#endif

}  // namespace
}  // namespace reefmap

BENCHMARK_MAIN();
