#include "fuzz/fuzz_targets.h"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

#include "io/frame_list_reader.h"
#include "reefmap/core/resource_limits.h"
#include "reefmap/core/status.h"
#include "reefmap/datasets/io/association.h"
#include "reefmap/datasets/io/image_io.h"
#include "reefmap/datasets/io/npy_io.h"
#include "reefmap/datasets/io/sequence_metadata.h"
#include "reefmap/datasets/io/tum_files.h"
#include "reefmap/datasets/mesh_io/ply_mesh.h"
#include "reefmap/experiments/experiment_config.h"
#include "reefmap/experiments/generate/generator_spec.h"
#include "reefmap/experiments/mapper_registry.h"
#include "reefmap/experiments/preflight.h"
#include "reefmap/experiments/segmentation_files.h"
#include "reefmap/experiments/simulate/mission_config.h"

namespace reefmap::fuzz {
namespace fs = std::filesystem;

namespace {

// A scratch folder per process (in memory where /dev/shm exists), removed at exit, with the
// files the configs may refer to.
const fs::path& Scratch() {
  static const fs::path dir = [] {
    const fs::path base = fs::is_directory("/dev/shm") ? fs::path("/dev/shm") : fs::temp_directory_path();
    fs::path d = base / ("reefmap_fuzz_" + std::to_string(::getpid()));
    fs::create_directories(d / "seq");
    std::ofstream(d / "scene.yaml") << "scene: flat_seabed\nseed: 1\n"
                                       "camera: {fx: 20, fy: 20, cx: 7.5, cy: 5.5, width: 16, height: 12}\n"
                                       "trajectory: {type: line, frames: 3, start_m: [0, 0, 2], end_m: [1, 0, 2]}\n";
    std::ofstream(d / "poses.txt") << "0.0 0 0 2 1 0 0 0\n0.1 0.1 0 2 1 0 0 0\n";
    std::atexit([] {
      std::error_code ec;
      fs::remove_all(Scratch(), ec);
    });
    return d;
  }();
  return dir;
}

fs::path Write(const std::uint8_t* data, std::size_t size, const std::string& name) {
  const fs::path file = Scratch() / name;
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return file;
}

// Runs `parse`, accepting success and InputError only.
template <typename F>
bool Parse(F&& parse) {
  try {
    parse();
    return true;
  } catch (const InputError&) {
    return false;
  }
}

bool TumIndex(const std::uint8_t* data, std::size_t size) {
  const fs::path file = Write(data, size, "rgb.txt");
  return Parse([&] { ReadTumIndex(file); });
}

bool TumTrajectory(const std::uint8_t* data, std::size_t size) {
  const fs::path file = Write(data, size, "groundtruth.txt");
  return Parse([&] {
    std::vector<StampedPose> poses = ReadTumTrajectory(file);
    if (poses.empty()) return;  // from the lambda: accepted
    const double first = poses.front().stamp, last = poses.back().stamp;
    const PoseInterpolator interpolator(std::move(poses));
    for (int k = 0; k <= 4; ++k) interpolator.At(first + (last - first) * k / 4.0);
  });
}

bool SequenceYaml(const std::uint8_t* data, std::size_t size) {
  const fs::path file = Write(data, size, "sequence.yaml");
  return Parse([&] { ReadSequenceMetadata(file); });
}

bool IclRaw(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return false;
  // The first byte chooses the file: a pose (.txt) or a depth image (.depth, 8x6 pixels).
  const fs::path file = Write(data + 1, size - 1, "scene_00_0000.txt");
  return Parse([&] {
    if (data[0] & 1) {
      PinholeCamera camera;
      camera.fx = camera.fy = 10.0;
      camera.cx = 3.5;
      camera.cy = 2.5;
      camera.width = 8;
      camera.height = 6;
      ReadIclRawDepth(file, camera, 0.01);
    } else {
      ReadIclRawPose(file);
    }
  });
}

bool Png(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return false;
  // The first byte chooses the reader: rgb, depth, labels or mask.
  const fs::path file = Write(data + 1, size - 1, "frame.png");
  return Parse([&] {
    switch (data[0] % 4) {
      case 0: ReadRgbImage(file); break;
      case 1: ReadDepthPng(file, 5000.0); break;
      case 2: ReadLabelPng(file); break;
      default: ReadMaskImage(file); break;
    }
  });
}

bool Npy(const std::uint8_t* data, std::size_t size) {
  const fs::path file = Write(data, size, "probabilities.npy");
  return Parse([&] { ReadNpy(file); });
}

bool PlyMesh(const std::uint8_t* data, std::size_t size) {
  const fs::path file = Write(data, size, "scene.ply");
  return Parse([&] {
    CheckPlyMeshFile(file);
    ReadPlyMesh(file);
  });
}

bool ExperimentYaml(const std::uint8_t* data, std::size_t size) {
  // "#%include\n" splits the input into the config and inc.yaml, which it may include.
  const std::string text(reinterpret_cast<const char*>(data), size);
  const std::string separator = "#%include\n";
  const auto at = text.find(separator);
  const std::string main = text.substr(0, at);
  const std::string included = at == std::string::npos ? std::string() : text.substr(at + separator.size());
  Write(reinterpret_cast<const std::uint8_t*>(included.data()), included.size(), "inc.yaml");
  const fs::path file =
      Write(reinterpret_cast<const std::uint8_t*>(main.data()), main.size(), "experiment.yaml");
  return Parse([&] {
    const ExperimentConfig config = LoadExperimentConfig(file, MapperNames());
    const std::vector<RunSpec> runs = config.Runs();
    for (const RunSpec& r : runs) r.Hash();
    PreflightExperiment(config);
  });
}

bool SceneYaml(const std::uint8_t* data, std::size_t size) {
  const fs::path file = Write(data, size, "spec.yaml");
  return Parse([&] {
    const GeneratorSpec spec = LoadGeneratorSpec(file, YAML::Node(), std::nullopt);
    MakeTrajectory(spec.trajectory);
  });
}

bool MissionYaml(const std::uint8_t* data, std::size_t size) {
  const fs::path file = Write(data, size, "mission.yaml");
  return Parse([&] { LoadMissionConfig(file, std::nullopt); });
}

bool ClassMap(const std::uint8_t* data, std::size_t size) {
  const fs::path file = Write(data, size, "classes.yaml");
  static const ClassList classes({{0, "sand", 200, 200, 100}, {1, "rock", 90, 90, 90},
                                  {2, "coral", 250, 120, 80}});
  return Parse([&] { SegmentationClassMap::Load(file, classes); });
}

}  // namespace

void ConfigureForFuzzing() {
  ResourceLimits limits;
  limits.max_image_pixels = 1 << 20;  // inflating a 4096² image per input is too slow to fuzz
  limits.max_generated_frames = 5000;
  limits.max_runs = 200;
  limits.max_yaml_nodes = 100000;
  SetResourceLimits(limits);
  Scratch();
}

const std::vector<FuzzTarget>& FuzzTargets() {
  static const std::vector<FuzzTarget> kTargets = {
      {"tum_index", TumIndex},         {"tum_trajectory", TumTrajectory},
      {"sequence_yaml", SequenceYaml}, {"icl_raw", IclRaw},
      {"png", Png},                    {"npy", Npy},
      {"ply_mesh", PlyMesh},           {"experiment_yaml", ExperimentYaml},
      {"scene_yaml", SceneYaml},       {"mission_yaml", MissionYaml},
      {"class_map", ClassMap},
  };
  return kTargets;
}

}  // namespace reefmap::fuzz
