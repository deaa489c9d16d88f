// Surfel mapping speed: per-stage medians at 640×480 (geometry only on one thread, and the full
// pipeline with 20-class semantics on 1 and 2 threads), and per-frame time over a long loop while
// the map grows. Frames are rendered analytically (a camera flying over a
// sinusoidal heightfield with a checker texture), outside the timed region.
//
//   ./build/bench/bench_surfel --benchmark_counters_tabular=true
//   ./build/bench/bench_surfel --benchmark_filter=Pipeline   (the full pipeline only)

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include <time.h>

#include <benchmark/benchmark.h>

#include "reefmap/core/mapping/surfel_mapper.h"
#include "reefmap/core/parallelism.h"

namespace reefmap {
namespace {

constexpr double kAmplitudeM = 0.15;  // heightfield z = A·sin(k·x)·sin(k·y)
constexpr double kWaveNumber = 2.0;   // 1/m
constexpr double kHeightM = 2.0;      // camera height above z = 0

double Height(double x, double y) {
  return kAmplitudeM * std::sin(kWaveNumber * x) * std::sin(kWaveNumber * y);
}

PinholeCamera Camera(int width, int height) {
  PinholeCamera c;
  c.width = width;
  c.height = height;
  c.fx = c.fy = 525.0 * width / 640.0;
  c.cx = 0.5 * (width - 1);
  c.cy = 0.5 * (height - 1);
  return c;
}

// Camera on a circle of radius_m at angle a, looking down, tilted 0.2 rad forward along the path.
SE3d CirclePose(double radius_m, double a) {
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(a + M_PI / 2, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(M_PI - 0.2, Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
  return MakeSE3(R, Eigen::Vector3d(radius_m * std::cos(a), radius_m * std::sin(a), kHeightM));
}

constexpr int kNumClasses = 20;

// 20 classes with ids 10 … 29; a checker cell of the heightfield has class (3·i + 7·j) mod 20.
ClassList TwentyClasses() {
  ClassList classes;
  for (int c = 0; c < kNumClasses; ++c) {
    classes.Add({static_cast<std::uint16_t>(10 + c), "class" + std::to_string(c), 0, 0, 0});
  }
  return classes;
}

// Ray-casts the heightfield by Newton iterations from the z = 0 plane intercept. With
// `with_labels`, frame.labels holds the class of the checker cell each pixel sees (unknown where
// no surface is seen).
Frame Render(const PinholeCamera& cam, const SE3d& T_W_C, std::size_t index,
             bool with_labels = false) {
  Frame f;
  f.index = index;
  f.stamp = index / 30.0;
  f.T_W_C = T_W_C;
  f.has_pose = true;
  f.depth_m = cv::Mat(cam.height, cam.width, CV_32FC1, cv::Scalar(0.0f));
  f.rgb = cv::Mat(cam.height, cam.width, CV_8UC3, cv::Scalar(0, 0, 0));
  if (with_labels) f.labels = cv::Mat(cam.height, cam.width, CV_16UC1, cv::Scalar(kUnknownClassId));
  const Eigen::Vector3d c = T_W_C.translation();
  for (int v = 0; v < cam.height; ++v) {
    for (int u = 0; u < cam.width; ++u) {
      const Eigen::Vector3d d = T_W_C.linear() * cam.RayZ1(u, v);
      if (d.z() >= -1e-3) continue;
      double t = -c.z() / d.z();
      for (int it = 0; it < 6; ++it) {
        const double x = c.x() + t * d.x(), y = c.y() + t * d.y();
        const double h = Height(x, y);
        const double hx =
            kAmplitudeM * kWaveNumber * std::cos(kWaveNumber * x) * std::sin(kWaveNumber * y);
        const double hy =
            kAmplitudeM * kWaveNumber * std::sin(kWaveNumber * x) * std::cos(kWaveNumber * y);
        const double g = c.z() + t * d.z() - h;
        const double dg = d.z() - hx * d.x() - hy * d.y();
        t -= g / dg;
      }
      if (!(t > 0.0)) continue;
      const double x = c.x() + t * d.x(), y = c.y() + t * d.y();
      f.depth_m.at<float>(v, u) = static_cast<float>(t);
      const int cell_x = static_cast<int>(std::floor(x * 4.0));
      const int cell_y = static_cast<int>(std::floor(y * 4.0));
      const bool checker = (cell_x + cell_y) % 2;
      if (with_labels) {
        const int c = ((3 * cell_x + 7 * cell_y) % kNumClasses + kNumClasses) % kNumClasses;
        f.labels.at<std::uint16_t>(v, u) = static_cast<std::uint16_t>(10 + c);
      }
      const auto base = static_cast<std::uint8_t>(checker ? 180 : 70);
      f.rgb.at<cv::Vec3b>(v, u) = cv::Vec3b(base, static_cast<std::uint8_t>(base / 2 + 40), 120);
    }
  }
  return f;
}

SurfelMapperOptions SingleThreadOptions() {
  SurfelMapperOptions o;
  o.superpixels.num_threads = 1;
  return o;
}

double Median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

// One frame per iteration, ping-ponging over 40 pre-rendered frames along an arc so the map stays
// at a steady size; counters are per-stage medians of wall time in milliseconds, plus the median
// CPU time of a whole Integrate() call (cpu_ms: the calling thread and the loop helpers working
// for it, core/parallelism.h) and of its wall time (frame_ms).
//
// BM_SurfelStages640x480: geometry only (no class list), one thread.
// BM_SurfelPipeline640x480/threads: the full pipeline — superpixels, association, fusion,
// initialisation, pruning and multi-class log-odds semantics over 20 classes from a label image —
// on 1 or 2 threads.
void RunSurfelFrames(benchmark::State& state, const ClassList& classes, int threads) {
  const PinholeCamera cam = Camera(640, 480);
  const bool with_labels = !classes.empty();
  std::vector<Frame> frames;
  for (int i = 0; i < 40; ++i) {
    frames.push_back(Render(cam, CirclePose(15.0, 0.02 / 15.0 * i), i, with_labels));
  }
  SurfelMapperOptions options = SingleThreadOptions();
  options.superpixels.num_threads = threads;
  options.semantics.model = FusionModel::kMulticlassLogOdds;
  SurfelMapper mapper(cam, classes, options);
  std::map<std::string, std::vector<double>> stages;
  std::vector<double> core_ms, cpu_ms, frame_ms;
  std::size_t k = 0;
  for (auto _ : state) {
    const std::size_t cycle = k % 78;
    const std::size_t i = cycle < 40 ? cycle : 78 - cycle;
    ++k;
    Frame frame = frames[i];
    frame.index = k;
    const double cpu_start = ThreadCpuMs();
    const IntegrateResult r = mapper.Integrate(frame);
    cpu_ms.push_back(ThreadCpuMs() - cpu_start);
    frame_ms.push_back(r.timings.TotalMs());
    double core = 0.0;
    for (const auto& [name, ms] : r.timings.stages_ms) {
      stages[name].push_back(ms);
      if (name == "superpixels" || name == "association" || name == "fusion" ||
          name == "initialisation") {
        core += ms;
      }
    }
    core_ms.push_back(core);
    state.SetIterationTime(r.timings.TotalMs() * 1e-3);
  }
  for (const auto& [name, values] : stages) state.counters[name + "_ms"] = Median(values);
  state.counters["sp+assoc+fuse+init_ms"] = Median(core_ms);
  state.counters["cpu_ms"] = Median(cpu_ms);
  state.counters["frame_ms"] = Median(frame_ms);
  state.counters["surfels"] = static_cast<double>(mapper.Stats().num_elements);
  state.counters["active"] = static_cast<double>(mapper.surfel_map().active_slots().size());
}

void BM_SurfelStages640x480(benchmark::State& state) { RunSurfelFrames(state, ClassList(), 1); }
BENCHMARK(BM_SurfelStages640x480)->UseManualTime()->Unit(benchmark::kMillisecond)->Iterations(200);

void BM_SurfelPipeline640x480(benchmark::State& state) {
  RunSurfelFrames(state, TwentyClasses(), static_cast<int>(state.range(0)));
}
BENCHMARK(BM_SurfelPipeline640x480)
    ->ArgName("threads")
    ->Arg(1)
    ->Arg(2)
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond)
    ->Iterations(200);

// A 5,000-frame loop (radius 16 m, 2 cm per frame) at 320×240 that covers new ground all the way
// round: the map grows steadily while the local map stays the same size. Counters per twentieth
// of the run (window i): mean thread CPU ms of Integrate() (wN_cpu_ms), mean wall ms of the
// stages after superpixel extraction (wN_map_ms) and the map size at the window's end.
void BM_SurfelLongLoop(benchmark::State& state) {
  const int num_frames = static_cast<int>(state.range(0));
  const PinholeCamera cam = Camera(320, 240);
  const double radius_m = 0.02 * num_frames / (2.0 * M_PI);
  for (auto _ : state) {
    SurfelMapper mapper(cam, ClassList(), SingleThreadOptions());
    const int windows = 20, per_window = num_frames / windows;
    double total_cpu_ms = 0.0;
    for (int w = 0; w < windows; ++w) {
      double cpu_ms = 0.0, map_ms = 0.0;
      for (int j = 0; j < per_window; ++j) {
        const int i = w * per_window + j;
        const Frame frame = Render(cam, CirclePose(radius_m, 2.0 * M_PI * i / num_frames), i);
        const double cpu_start = ThreadCpuMs();
        const IntegrateResult r = mapper.Integrate(frame);
        cpu_ms += ThreadCpuMs() - cpu_start;
        for (const auto& [name, ms] : r.timings.stages_ms) {
          if (name != "superpixels") map_ms += ms;
        }
      }
      const std::string prefix = "w" + std::to_string(w) + "_";
      state.counters[prefix + "cpu_ms"] = cpu_ms / per_window;
      state.counters[prefix + "map_ms"] = map_ms / per_window;
      state.counters[prefix + "surfels"] = static_cast<double>(mapper.Stats().num_elements);
      total_cpu_ms += cpu_ms;
    }
    state.counters["active_end"] = static_cast<double>(mapper.surfel_map().active_slots().size());
    state.counters["keyframes"] = static_cast<double>(mapper.summary().keyframes);
    state.counters["loops"] = static_cast<double>(mapper.summary().loop_closures);
    state.counters["bytes_per_surfel"] = static_cast<double>(mapper.Stats().bytes_per_element);
    state.counters["map_MB"] = mapper.Stats().map_bytes / 1e6;
    state.SetIterationTime(total_cpu_ms * 1e-3);
  }
}
BENCHMARK(BM_SurfelLongLoop)
    ->Arg(5000)
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

}  // namespace
}  // namespace reefmap

BENCHMARK_MAIN();
