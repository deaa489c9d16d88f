#include "reefmap/experiments/preflight.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <set>
#include <sstream>

#include "reefmap/core/resource_limits.h"
#include "reefmap/core/status.h"
#include "reefmap/datasets/io/yaml_load.h"
#include "reefmap/datasets/sequence_reader.h"
#include "reefmap/experiments/generate/generator_spec.h"
#include "reefmap/experiments/limits.h"
#include "reefmap/experiments/mapper_registry.h"
#include "reefmap/experiments/segmentation_source.h"

namespace reefmap {
namespace fs = std::filesystem;

namespace {

const MethodSpec& MethodNamed(const ExperimentConfig& config, const std::string& name) {
  for (const MethodSpec& m : config.methods) {
    if (m.name == name) return m;
  }
  throw InputError(config.file.string() + ": no method named '" + name + "'");
}

std::string WhereOf(const fs::path& file, const YAML::Node& node, const std::string& fallback) {
  const bool has_line = node && node.Mark().line >= 0;
  return has_line || fallback.empty() ? YamlWhere(file, node) : fallback;
}

// "spec.yaml:12: rest" → "rest" (the location of an error whose line refers to another file).
std::string WithoutLocation(const std::string& message, const fs::path& file) {
  const std::string prefix = file.string() + ":";
  if (message.rfind(prefix, 0) != 0) return message;
  std::size_t i = prefix.size();
  while (i < message.size() && (std::isdigit(static_cast<unsigned char>(message[i])) || message[i] == ':')) ++i;
  while (i < message.size() && message[i] == ' ') ++i;
  return message.substr(i);
}

std::string Number(double v) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.3g", v);
  return text;
}

// The spec of a generated dataset with its overrides; an override the spec rejects is reported
// at the override's line in the experiment config.
GeneratorSpec LoadDatasetSpec(const ExperimentConfig& config, const DatasetSpec& d, std::uint64_t seed) {
  const std::string ctx = "datasets[" + d.name + "]";
  try {
    LoadGeneratorSpec(d.generate, YAML::Node(), seed);
  } catch (const InputError& e) {
    throw InputError(WhereOf(config.file, YAML::Node(), d.source_where) + ": " + ctx +
                     ".generate: " + e.what());
  }
  try {
    return LoadGeneratorSpec(d.generate, d.overrides, seed);
  } catch (const InputError& whole) {
    // Find the override at fault, one at a time.
    if (d.overrides && d.overrides.IsMap()) {
      for (const auto& kv : d.overrides) {
        YAML::Node one(YAML::NodeType::Map);
        one[kv.first] = kv.second;
        try {
          LoadGeneratorSpec(d.generate, one, seed);
        } catch (const InputError& e) {
          throw InputError(WhereOf(config.file, kv.first, d.source_where) + ": " + ctx +
                           ".overrides." + kv.first.as<std::string>() + ": the scene spec " +
                           d.generate.string() + " rejects it: " +
                           WithoutLocation(e.what(), d.generate));
        }
      }
    }
    throw InputError(WhereOf(config.file, YAML::Node(), d.source_where) + ": " + ctx +
                     ".overrides: the scene spec " + d.generate.string() + " rejects them: " +
                     WithoutLocation(whole.what(), d.generate));
  }
}

ObservedRegion RegionOfSpec(const GeneratorSpec& spec) {
  ObservedRegion region;
  region.camera = spec.camera;
  const Trajectory path = MakeTrajectory(spec.trajectory);
  region.frames = path.size();
  for (std::size_t i = 0; i < path.size(); ++i) {
    const Eigen::Vector3d t = path[i].T.translation();
    if (i == 0) region.path_min_m = region.path_max_m = t;
    region.path_min_m = region.path_min_m.cwiseMin(t);
    region.path_max_m = region.path_max_m.cwiseMax(t);
  }
  return region;
}

ObservedRegion RegionOfSequence(const DatasetSpec& d) {
  const auto reader = OpenSequence(d.sequence, DatasetReadOptions(d));
  ObservedRegion region;
  region.camera = reader->info().camera;
  region.frames = reader->info().num_frames;
  if (d.max_frames > 0) region.frames = std::min(region.frames, d.max_frames);
  return region;  // the path is not read here: a point
}

double Option(const YAML::Node& options, const char* key, double fallback) {
  const YAML::Node v = options ? options[key] : YAML::Node();
  if (!v || !v.IsScalar()) return fallback;
  try {
    return v.as<double>();
  } catch (const YAML::Exception&) {
    return fallback;
  }
}

}  // namespace

MapMemoryEstimate EstimateMapMemory(const std::string& mapper, const YAML::Node& o,
                                    const ObservedRegion& region) {
  MapMemoryEstimate e;
  const PinholeCamera& c = region.camera;
  const double pixels = static_cast<double>(c.width) * c.height;
  const double frames = static_cast<double>(std::max<std::size_t>(region.frames, 1));
  auto box_of = [&](double range_m) {
    return Eigen::Vector3d((region.path_max_m - region.path_min_m).array() + 2.0 * range_m);
  };
  auto describe = [&](double count, const char* what, double edge_m, const Eigen::Vector3d& box) {
    return Number(count) + " " + what + " of " + Number(edge_m) + " m in a " + Number(box.x()) +
           "x" + Number(box.y()) + "x" + Number(box.z()) + " m region";
  };
  if (mapper == "voxel" || mapper == "open3d_tsdf") {
    // Blocks of the truncation band around the surface: at most the band of the whole region's
    // boundary (a room's walls; a seabed counts four times), at most what every frame allocates.
    const double v = Option(o, "voxel_size_m", 0.05);
    const double band = 2.0 * Option(o, "truncation_distance_m", 0.15);
    const double range = Option(o, "max_depth_m", 5.0);
    const bool open3d = mapper == "open3d_tsdf";
    const double side = open3d ? Option(o, "volume_unit_resolution", 16) : 8.0;
    const double stride = open3d ? Option(o, "depth_sampling_stride", 4) : Option(o, "allocation_pixel_stride", 4);
    const double bytes_per_voxel = open3d ? 32.0 : 16.0;
    if (!(v > 0.0)) return e;
    const double block = side * v;
    const Eigen::Vector3d box = box_of(range);
    const double area = 2.0 * (box.x() * box.y() + box.y() * box.z() + box.z() * box.x());
    const double layers = band / block + 1.0;
    const double surface_blocks = area / (block * block) * layers;
    const double frame_blocks = frames * pixels / std::max(1.0, stride * stride) * layers;
    const double blocks = std::min(surface_blocks, frame_blocks);
    const double voxels = blocks * side * side * side;
    e.bytes = voxels * bytes_per_voxel;
    e.basis = describe(voxels, "voxels", v, box) + ", truncation band " + Number(band) + " m";
    return e;
  }
  if (mapper == "octomap") {
    // The octree keeps full-resolution leaves about the surface; each frame's ray casting
    // collects the free cells of all its rays (at most the frustum's cells) before the update.
    const double v = Option(o, "resolution_m", 0.05);
    const double range = Option(o, "max_range_m", 5.0);
    const double stride = std::max(1.0, Option(o, "pixel_stride", 1));
    if (!(v > 0.0)) return e;
    const Eigen::Vector3d box = box_of(range);
    const double area = 2.0 * (box.x() * box.y() + box.y() * box.z() + box.z() * box.x());
    const double leaves = 3.0 * area / (v * v);
    const double rays = pixels / (stride * stride);
    const double frustum_m3 = range * range * range * (c.width / std::abs(c.fx)) *
                              (c.height / std::abs(c.fy)) / 3.0;
    const double frame_cells = std::min(rays * range / v, frustum_m3 / (v * v * v));
    constexpr double kBytesPerCell = 48.0;  // an octree node or a hash-set key, with overhead
    e.bytes = (leaves + frame_cells) * kBytesPerCell;
    e.basis = describe(leaves, "leaves", v, box) + " plus " + Number(frame_cells) +
              " cells traversed per frame";
    return e;
  }
  return e;  // surfel mappers: one element per superpixel or pixel block, no resolution
}

void CheckMapMemory(const std::string& where, const std::string& mapper,
                    const YAML::Node& resolved_options, const ObservedRegion& region,
                    bool config_block) {
  const ResourceLimits& limits = CurrentResourceLimits();
  const MapMemoryEstimate estimate = EstimateMapMemory(mapper, resolved_options, region);
  if (estimate.bytes <= static_cast<double>(limits.max_map_bytes())) return;
  throw InputError(where + ": the map would need about " +
                   Number(estimate.bytes / (1024.0 * 1024.0 * 1024.0)) + " GB (" + estimate.basis +
                   "), above the map memory limit (" +
                   LimitHint("max_map_memory_gb", limits, config_block) + ")");
}

void PreflightExperiment(const ExperimentConfig& config) {
  const std::uint64_t seed = config.seeds.empty() ? 1 : config.seeds.front();
  std::vector<std::pair<const DatasetSpec*, ObservedRegion>> regions;
  for (const DatasetSpec& d : config.datasets) {
    regions.emplace_back(&d, d.generate.empty() ? RegionOfSequence(d)
                                                : RegionOfSpec(LoadDatasetSpec(config, d, seed)));
  }
  for (const MethodSpec& m : config.methods) {
    if (m.external.enabled()) continue;  // its files are scored: nothing is mapped
    const OptionsSource source{config.file, "methods[" + m.name + "]."};
    const YAML::Node options = ResolveMapperOptions(m.mapper, m.options, source, m.source_where);
    for (const auto& [d, region] : regions) {
      if (!m.RunsOn(*d)) continue;
      CheckMapMemory(WhereOf(config.file, YAML::Node(), m.source_where) + ": methods[" + m.name +
                         "] on dataset " + d->name,
                     m.mapper, options, region, true);
    }
  }
}

SequenceReadOptions DatasetReadOptions(const DatasetSpec& dataset) {
  SequenceReadOptions options;
  ParseEnum(dataset.format, &options.format).ThrowIfError();
  options.camera_preset = dataset.camera;
  options.pose_source = dataset.pose_source;
  return options;
}

void PreflightMappers(const ExperimentConfig& config, const std::vector<RunSpec>& runs,
                      const std::map<std::string, fs::path>& sequences) {
  std::set<std::pair<std::string, std::string>> done;  // a dataset's seeds share camera and classes
  for (const RunSpec& run : runs) {
    if (run.method.external.enabled()) continue;
    const std::string key = run.dataset.name + "#" + std::to_string(run.seed);
    if (!done.insert({run.dataset.name, run.method.name}).second) continue;
    const auto found = sequences.find(key);
    if (found == sequences.end()) continue;
    const auto reader = OpenSequence(found->second, DatasetReadOptions(run.dataset));
    const SequenceInfo& info = reader->info();
    const MethodSpec& m = MethodNamed(config, run.method.name);
    const OptionsSource source{config.file, "methods[" + m.name + "]."};
    try {
      CreateMapper(m.mapper, m.options, m.semantics, source, MapperContext{info.camera, info.classes, run.seed});
      YAML::Node resolved_segmentation;
      ReadSegmentationSource(m.segmentation, source, info.classes, &resolved_segmentation);
    } catch (const InputError& e) {
      throw InputError(std::string(e.what()) + " (on dataset " + run.dataset.name + ")");
    }
  }
}

}  // namespace reefmap
