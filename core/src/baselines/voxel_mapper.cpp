#include "reefmap/core/baselines/voxel_mapper.h"
#include "reefmap/core/mapping/stage_clock.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>

#include "baselines/voxel_block_key.h"
#include "reefmap/core/parallelism.h"

namespace reefmap {
namespace {


const VoxelMapperOptions& CheckedOptions(const VoxelMapperOptions& options,
                                         const PinholeCamera& camera) {
  options.Validate().ThrowIfError();
  camera.Validate().WithContext("camera: ").ThrowIfError();
  return options;
}

}  // namespace

VoxelMapper::VoxelMapper(const PinholeCamera& camera, const ClassList& classes,
                         const VoxelMapperOptions& options)
    : Mapper(camera),
      options_(CheckedOptions(options, camera)),
      semantics_(options.semantics, classes) {
  ray_length_per_z_.resize(std::size_t(camera.width) * camera.height);
  for (int v = 0; v < camera.height; ++v) {
    for (int u = 0; u < camera.width; ++u) {
      ray_length_per_z_[std::size_t(v) * camera.width + u] = float(camera.RayZ1(u, v).norm());
    }
  }
}

const VoxelBlock* VoxelMapper::FindBlock(const Eigen::Vector3i& block_index) const {
  const auto it = block_of_key_.find(PackGridIndex(block_index));
  return it == block_of_key_.end() ? nullptr : blocks_[std::size_t(it->second)].get();
}

VoxelMapper::Neighbourhood VoxelMapper::NeighbourhoodOf(const VoxelBlock& block) const {
  Neighbourhood nb;
  for (int dz = -1; dz <= 1; ++dz) {
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        const int i = (dx + 1) + 3 * ((dy + 1) + 3 * (dz + 1));
        nb[i] = i == 13 ? &block : FindBlock(block.index + Eigen::Vector3i(dx, dy, dz));
      }
    }
  }
  return nb;
}

std::optional<VoxelSample> VoxelMapper::VoxelAt(const Eigen::Vector3i& voxel_index) const {
  const Eigen::Vector3i b(FloorDiv(voxel_index.x(), kVoxelBlockSide),
                          FloorDiv(voxel_index.y(), kVoxelBlockSide),
                          FloorDiv(voxel_index.z(), kVoxelBlockSide));
  const VoxelBlock* block = FindBlock(b);
  if (block == nullptr) return std::nullopt;
  const Eigen::Vector3i l = voxel_index - kVoxelBlockSide * b;
  const int i = LocalVoxelIndex(l.x(), l.y(), l.z());
  VoxelSample s;
  s.tsdf_m = block->tsdf_m[i];
  s.weight = block->weight[i];
  s.r = block->rgb[3 * i];
  s.g = block->rgb[3 * i + 1];
  s.b = block->rgb[3 * i + 2];
  s.semantic_slot = block->semantic_slot[i];
  return s;
}

void VoxelMapper::AllocateBlocks(const Frame& frame, std::vector<std::int32_t>* touched) {
  const float block_size = options_.voxel_size_m * kVoxelBlockSide;
  const float inv_block = 1.0f / block_size;
  const float trunc = options_.truncation_distance_m;
  const Eigen::Matrix3f R_W_C = frame.T_W_C.rotation().cast<float>();
  const Eigen::Vector3f t_W_C = frame.T_W_C.translation().cast<float>();
  const float fx = float(camera().fx), fy = float(camera().fy);
  const float cx = float(camera().cx), cy = float(camera().cy);
  const int stride = options_.allocation_pixel_stride;
  ++frame_stamp_;
  Eigen::Vector3i prev_lo(1, 1, 1), prev_hi(0, 0, 0);  // an empty box: matches nothing
  for (int v = 0; v < frame.depth_m.rows; v += stride) {
    const float* depth_row = frame.depth_m.ptr<float>(v);
    for (int u = 0; u < frame.depth_m.cols; u += stride) {
      const float d = depth_row[u];
      if (!IsValidDepth(d) || d < options_.min_depth_m || d > options_.max_depth_m) continue;
      const Eigen::Vector3f p_C((u - cx) / fx * d, (v - cy) / fy * d, d);
      const Eigen::Vector3f p_W = R_W_C * p_C + t_W_C;
      const Eigen::Vector3i lo = ((p_W.array() - trunc) * inv_block).floor().cast<int>();
      const Eigen::Vector3i hi = ((p_W.array() + trunc) * inv_block).floor().cast<int>();
      // Neighbouring pixels mostly touch the same blocks; skip the hash lookups then.
      if (lo == prev_lo && hi == prev_hi) continue;
      prev_lo = lo;
      prev_hi = hi;
      for (int bz = lo.z(); bz <= hi.z(); ++bz) {
        for (int by = lo.y(); by <= hi.y(); ++by) {
          for (int bx = lo.x(); bx <= hi.x(); ++bx) {
            const Eigen::Vector3i index(bx, by, bz);
            const auto [it, inserted] =
                block_of_key_.try_emplace(PackGridIndex(index), std::int32_t(blocks_.size()));
            if (inserted) {
              blocks_.push_back(std::make_unique<VoxelBlock>());
              blocks_.back()->index = index;
              touched_stamp_.push_back(0);
            }
            const std::int32_t id = it->second;
            if (touched_stamp_[std::size_t(id)] != frame_stamp_) {
              touched_stamp_[std::size_t(id)] = frame_stamp_;
              touched->push_back(id);
            }
          }
        }
      }
    }
  }
}

void VoxelMapper::IntegrateBlock(const Frame& frame, VoxelBlock* block, bool with_semantics,
                                 std::int32_t block_id,
                                 std::vector<VoxelObservation>* observations) {
  const float voxel = options_.voxel_size_m;
  const float trunc = options_.truncation_distance_m;
  const float band =
      options_.semantic_band_voxels > 0.0f ? options_.semantic_band_voxels * voxel : trunc;
  const float max_weight = options_.max_weight;
  const float min_depth = options_.min_depth_m, max_depth = options_.max_depth_m;
  const bool inverse_square = options_.weighting == TsdfWeighting::kInverseSquareDepth;
  const SE3d T_C_W = Inverse(frame.T_W_C);
  const Eigen::Matrix3f R = T_C_W.rotation().cast<float>();
  const Eigen::Vector3f t = T_C_W.translation().cast<float>();
  const float fx = float(camera().fx), fy = float(camera().fy);
  const float cx = float(camera().cx), cy = float(camera().cy);
  const int width = frame.depth_m.cols, height = frame.depth_m.rows;
  const bool has_rgb = !frame.rgb.empty();
  const Eigen::Vector3f origin_W = block->index.cast<float>() * (voxel * kVoxelBlockSide);
  const Eigen::Vector3f step_C = R.col(0) * voxel;
  const std::uint64_t key_base = std::uint64_t(block_id) * kVoxelsPerBlock;

  for (int z = 0; z < kVoxelBlockSide; ++z) {
    for (int y = 0; y < kVoxelBlockSide; ++y) {
      Eigen::Vector3f p_C =
          R * (origin_W + Eigen::Vector3f(0.5f, y + 0.5f, z + 0.5f) * voxel) + t;
      for (int x = 0; x < kVoxelBlockSide; ++x, p_C += step_C) {
        if (!(p_C.z() > 0.0f)) continue;
        const float inv_z = 1.0f / p_C.z();
        const float uf = fx * p_C.x() * inv_z + cx + 0.5f;
        const float vf = fy * p_C.y() * inv_z + cy + 0.5f;
        if (!(uf >= 0.0f && vf >= 0.0f && uf < float(width) && vf < float(height))) continue;
        const int u = int(uf), v = int(vf);
        const float d = frame.depth_m.ptr<float>(v)[u];
        if (!IsValidDepth(d) || d < min_depth || d > max_depth) continue;
        const std::int32_t pixel = v * width + u;
        const float sdf = (d - p_C.z()) * ray_length_per_z_[std::size_t(pixel)];
        if (sdf < -trunc) continue;
        const float tsdf = std::min(sdf, trunc);
        const float w = inverse_square ? 1.0f / (d * d) : 1.0f;
        const int i = LocalVoxelIndex(x, y, z);
        const float old_w = block->weight[i];
        const float new_w = old_w + w;
        block->tsdf_m[i] = (block->tsdf_m[i] * old_w + tsdf * w) / new_w;
        if (has_rgb) {
          const std::uint8_t* c = frame.rgb.ptr<std::uint8_t>(v) + 3 * u;
          std::uint8_t* m = &block->rgb[3 * std::size_t(i)];
          for (int k = 0; k < 3; ++k) {
            m[k] = std::uint8_t(std::lround((m[k] * old_w + c[k] * w) / new_w));
          }
        }
        block->weight[i] = std::min(new_w, max_weight);
        if (with_semantics && std::abs(sdf) <= band && semantics_.PixelHasEvidence(frame, pixel)) {
          observations->push_back({key_base + std::uint64_t(i), &block->semantic_slot[i], pixel});
        }
      }
    }
  }
}

IntegrateResult VoxelMapper::DoIntegrate(const Frame& frame) {
  IntegrateResult result;
  result.status = semantics_.CheckFrame(frame);
  if (!result.status.ok()) return result;

  Stopwatch watch;
  std::vector<std::int32_t> touched;
  AllocateBlocks(frame, &touched);
  result.timings.Add("allocation", watch.Lap());

  const bool with_semantics = semantics_.FrameHasSemantics(frame);
  std::vector<std::vector<VoxelObservation>> observations(with_semantics ? touched.size() : 0);
  const int num_touched = int(touched.size());
ParallelFor(0, num_touched, 4, 0, [&](int k) {
    const std::int32_t id = touched[std::size_t(k)];
    IntegrateBlock(frame, blocks_[std::size_t(id)].get(), with_semantics, id,
                   with_semantics ? &observations[std::size_t(k)] : nullptr);
  });
  result.timings.Add("integration", watch.Lap());

  if (with_semantics) {
    std::vector<VoxelObservation> all;
    for (const auto& o : observations) all.insert(all.end(), o.begin(), o.end());
    semantics_.Fuse(frame, &all);
  }
  result.timings.Add("semantics", watch.Lap());
  return result;
}

MapperStats VoxelMapper::MapSize() const {
  MapperStats stats;
  for (const auto& block : blocks_) {
    for (float w : block->weight) stats.num_elements += w > 0.0f ? 1 : 0;
  }
  // Hash node: key, value, cached hash and next pointer; plus one bucket pointer per bucket.
  const std::size_t hash_bytes =
      block_of_key_.size() * (sizeof(std::uint64_t) + sizeof(std::int32_t) + 2 * sizeof(void*)) +
      block_of_key_.bucket_count() * sizeof(void*);
  stats.map_bytes = blocks_.size() * (sizeof(VoxelBlock) + sizeof(void*) + sizeof(std::uint32_t)) +
                    hash_bytes + semantics_.MemoryBytes();
  stats.bytes_per_element = sizeof(VoxelBlock) / kVoxelsPerBlock;
  return stats;
}

}  // namespace reefmap
