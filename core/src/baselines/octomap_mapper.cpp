#include "reefmap/core/baselines/octomap_mapper.h"
#include "reefmap/core/mapping/stage_clock.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "reefmap/core/baselines/internal/octomap_scan_insertion.h"
#include "reefmap/core/resource_limits.h"
#include <string>
#include <vector>

namespace reefmap {
namespace {


const OctoMapMapperOptions& CheckedOptions(const OctoMapMapperOptions& options,
                                           const PinholeCamera& camera) {
  options.Validate().ThrowIfError();
  camera.Validate().WithContext("camera: ").ThrowIfError();
  return options;
}

std::uint64_t PackKey(const octomap::OcTreeKey& key) {
  return std::uint64_t(key[0]) | (std::uint64_t(key[1]) << 16) | (std::uint64_t(key[2]) << 32);
}

}  // namespace

OctoMapMapper::OctoMapMapper(const PinholeCamera& camera, const ClassList& classes,
                             const OctoMapMapperOptions& options)
    : Mapper(camera),
      options_(CheckedOptions(options, camera)),
      semantics_(options.semantics, classes),
      tree_(std::make_unique<octomap::OcTree>(options.resolution_m)) {
  tree_->setProbHit(options_.prob_hit);
  tree_->setProbMiss(options_.prob_miss);
  tree_->setClampingThresMin(options_.clamping_min);
  tree_->setClampingThresMax(options_.clamping_max);
  tree_->setOccupancyThres(options_.occupancy_threshold);
}

Status OctoMapMapper::CheckRays(const Frame& frame, const octomap::Pointcloud& cloud) const {
  // Every cell a ray passes is a key in the update's sets: refuse a frame whose rays would take
  // more memory than the limit allows (the update would abort inside its parallel loop), and
  // one reaching beyond the octree's key range (OctoMap warns once per point and drops it).
  const double resolution = tree_->getResolution();
  const double key_range_m = resolution * 32768.0;  // 16-bit keys centred on the origin
  const octomap::point3d origin(float(frame.T_W_C.translation().x()),
                                float(frame.T_W_C.translation().y()),
                                float(frame.T_W_C.translation().z()));
  auto inside = [&](const octomap::point3d& p) {
    return std::abs(p.x()) < key_range_m && std::abs(p.y()) < key_range_m &&
           std::abs(p.z()) < key_range_m;
  };
  if (!inside(origin)) {
    return Status::Error("frame " + std::to_string(frame.index) + ": the camera at (" +
                         std::to_string(origin.x()) + ", " + std::to_string(origin.y()) + ", " +
                         std::to_string(origin.z()) + ") m is outside OctoMap's key range of ±" +
                         std::to_string(key_range_m) + " m at resolution_m " +
                         std::to_string(resolution) + " (coarsen the map or move the origin)");
  }
  double cells = 0.0;
  for (const octomap::point3d& p : cloud) {
    octomap::point3d ray = p - origin;
    const double length = ray.norm();
    const double kept = options_.max_range_m > 0.0 ? std::min(length, options_.max_range_m) : length;
    if (length > kept && length > 0.0) ray *= static_cast<float>(kept / length);
    if (!inside(origin + ray)) {
      return Status::Error("frame " + std::to_string(frame.index) + ": depth reaches (" +
                           std::to_string((origin + ray).x()) + ", " +
                           std::to_string((origin + ray).y()) + ", " +
                           std::to_string((origin + ray).z()) + ") m, outside OctoMap's key range of ±" +
                           std::to_string(key_range_m) + " m at resolution_m " +
                           std::to_string(resolution) + " (coarsen the map or move the origin)");
    }
    cells += std::ceil(kept / resolution) + 1.0;
  }
  constexpr double kBytesPerKey = 48.0;  // a hash-set node of an OcTreeKey, with overhead
  const double limit = static_cast<double>(CurrentResourceLimits().max_map_bytes());
  if (cells * kBytesPerKey > limit) {
    return Status::Error("frame " + std::to_string(frame.index) + ": its rays pass " +
                         std::to_string(static_cast<long long>(cells)) + " cells of " +
                         std::to_string(resolution) + " m, about " +
                         std::to_string(cells * kBytesPerKey / (1024.0 * 1024.0 * 1024.0)) +
                         " GB for one update, above the map memory limit max_map_memory_gb = " +
                         std::to_string(CurrentResourceLimits().max_map_memory_gb) +
                         " (coarsen resolution_m, shorten max_range_m or raise the limit)");
  }
  return Status::Ok();
}

std::int32_t OctoMapMapper::SlotOf(const octomap::OcTreeKey& key) const {
  const auto it = slot_of_key_.find(key);
  return it == slot_of_key_.end() ? -1 : it->second;
}

IntegrateResult OctoMapMapper::DoIntegrate(const Frame& frame) {
  IntegrateResult result;
  result.status = semantics_.CheckFrame(frame);
  if (!result.status.ok()) return result;

  Stopwatch watch;
  const Eigen::Matrix3d R_W_C = frame.T_W_C.rotation();
  const Eigen::Vector3d t_W_C = frame.T_W_C.translation();
  const bool with_semantics = semantics_.FrameHasSemantics(frame);
  const double max_range2 = options_.max_range_m * options_.max_range_m;
  octomap::Pointcloud cloud;
  std::vector<std::int32_t> endpoint_pixels;  // pixels whose point lies within max range
  std::vector<octomap::point3d> endpoints;
  const int stride = options_.pixel_stride;
  for (int v = 0; v < frame.depth_m.rows; v += stride) {
    const float* depth_row = frame.depth_m.ptr<float>(v);
    for (int u = 0; u < frame.depth_m.cols; u += stride) {
      const float d = depth_row[u];
      if (!IsValidDepth(d) || d < options_.min_depth_m) continue;
      const Eigen::Vector3d p_C = camera().BackProject(u, v, d);
      const Eigen::Vector3d p_W = R_W_C * p_C + t_W_C;
      const octomap::point3d p(float(p_W.x()), float(p_W.y()), float(p_W.z()));
      cloud.push_back(p);
      const std::int32_t pixel = v * frame.depth_m.cols + u;
      if (with_semantics && p_C.squaredNorm() <= max_range2 &&
          semantics_.PixelHasEvidence(frame, pixel)) {
        endpoints.push_back(p);
        endpoint_pixels.push_back(pixel);
      }
    }
  }
  result.timings.Add("point_cloud", watch.Lap());
  result.status = CheckRays(frame, cloud);
  if (!result.status.ok()) return result;

  if (cloud.size() > 0) {
    const octomap::point3d origin(float(t_W_C.x()), float(t_W_C.y()), float(t_W_C.z()));
    // insertPointCloud's update, on reefmap's pool instead of octomap's OpenMP region.
    octomap_internal::InsertScan(tree_.get(), cloud, origin, options_.max_range_m,
                                 options_.discretize);
  }
  result.timings.Add("ray_insertion", watch.Lap());

  if (!endpoints.empty()) {
    std::vector<VoxelObservation> observations;
    observations.reserve(endpoints.size());
    for (std::size_t i = 0; i < endpoints.size(); ++i) {
      octomap::OcTreeKey key;
      if (!tree_->coordToKeyChecked(endpoints[i], key)) continue;
      std::int32_t* slot = &slot_of_key_.try_emplace(key, -1).first->second;
      observations.push_back({PackKey(key), slot, endpoint_pixels[i]});
    }
    semantics_.Fuse(frame, &observations);
  }
  result.timings.Add("semantics", watch.Lap());
  return result;
}

namespace {

// Calls fn(key) for every full-resolution key inside an occupied leaf, in iterator order.
template <typename Fn>
void ForEachOccupiedVoxel(const octomap::OcTree& tree, Fn&& fn) {
  const unsigned max_depth = tree.getTreeDepth();
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    if (!tree.isNodeOccupied(*it)) continue;
    const unsigned shift = max_depth - it.getDepth();
    if (shift == 0) {
      fn(it.getKey(), it->getOccupancy());
      continue;
    }
    // A pruned leaf stands for 2^shift voxels per axis starting at its key's lower bits cleared.
    const octomap::OcTreeKey center = it.getKey();
    const unsigned n = 1u << shift;
    octomap::OcTreeKey lower;
    for (int a = 0; a < 3; ++a) lower[a] = octomap::key_type((center[a] >> shift) << shift);
    for (unsigned z = 0; z < n; ++z) {
      for (unsigned y = 0; y < n; ++y) {
        for (unsigned x = 0; x < n; ++x) {
          fn(octomap::OcTreeKey(octomap::key_type(lower[0] + x), octomap::key_type(lower[1] + y),
                                octomap::key_type(lower[2] + z)),
             it->getOccupancy());
        }
      }
    }
  }
}

}  // namespace

MapCloud OctoMapMapper::ExportCloud() const {
  MapCloud cloud;
  const float res = float(options_.resolution_m);
  const ClassList& classes = semantics_.classes();
  ForEachOccupiedVoxel(*tree_, [&](const octomap::OcTreeKey& key, double occupancy) {
    MapElement e;
    const octomap::point3d c = tree_->keyToCoord(key);
    e.p_W = Eigen::Vector3f(c.x(), c.y(), c.z());
    e.radius_m = 0.5f * res;
    e.area_m2 = res * res;
    e.weight = float(occupancy);
    semantics_.Describe(SlotOf(key), &e.label, &e.confidence, &e.entropy);
    if (e.label != kUnknownClassId) {
      const ClassInfo& info = classes[*classes.IndexOfId(e.label)];
      e.r = info.r;
      e.g = info.g;
      e.b = info.b;
    } else {
      e.r = e.g = e.b = 200;
    }
    cloud.elements.push_back(e);
  });
  return cloud;
}

void OctoMapMapper::VisitNativeOutputs(NativeOutputVisitor& visitor) const {
  visitor.OccupancyOctree(*tree_, ExportCloud());
}

MapperStats OctoMapMapper::MapSize() const {
  MapperStats stats;
  ForEachOccupiedVoxel(*tree_, [&](const octomap::OcTreeKey&, double) { ++stats.num_elements; });
  // Hash node: key, slot, cached hash and next pointer; plus one pointer per bucket.
  const std::size_t label_table_bytes =
      slot_of_key_.size() *
          (sizeof(octomap::OcTreeKey) + sizeof(std::int32_t) + 2 * sizeof(void*)) +
      slot_of_key_.bucket_count() * sizeof(void*);
  stats.map_bytes = tree_->memoryUsage() + label_table_bytes + semantics_.MemoryBytes();
  stats.bytes_per_element =
      stats.num_elements > 0 ? stats.map_bytes / stats.num_elements : 0;
  return stats;
}

}  // namespace reefmap
