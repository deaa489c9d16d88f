#pragma once
// Voxel TSDF baseline: hashed 8³ voxel blocks holding TSDF, weight, colour and a semantic slot
// per voxel; projective integration (every voxel of every block touched by the truncation band
// is projected into the depth image); surface extraction as zero-crossing points and as a
// marching-cubes mesh, both continuous across block borders.
//
// Stages reported per frame (StageTimings, ms): allocation, integration, semantics.
// Deterministic: blocks are allocated in pixel order and integrated independently.

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "reefmap/core/baselines/voxel_block.h"
#include "reefmap/core/baselines/voxel_mapper_options.h"
#include "reefmap/core/baselines/voxel_semantic_fusion.h"
#include "reefmap/core/mapping/mapper.h"

namespace reefmap {

class VoxelMapper final : public Mapper {
 public:
  // Throws InputError when the options, the camera or the class count are invalid.
  VoxelMapper(const PinholeCamera& camera, const ClassList& classes,
              const VoxelMapperOptions& options);

  std::string Name() const override { return "voxel"; }

  // Zero crossings of the TSDF along the voxel grid edges: position interpolated linearly,
  // normal from the TSDF gradient, label and colour of the voxel nearer the surface;
  // area = voxel² · |n along the edge axis| so the areas of a surface sum to its area.
  MapCloud ExportCloud() const override;
  // Marching cubes over every cube whose 8 corners are observed; vertices on shared edges are
  // shared (also across blocks); triangles wind counter-clockwise seen from the free side.
  MapMesh ExportMesh() const override;

  // State of the voxel with global grid index (voxel (i, j, k) has its centre at
  // ((i, j, k) + 0.5) · voxel_size_m); nullopt when its block is not allocated.
  std::optional<VoxelSample> VoxelAt(const Eigen::Vector3i& voxel_index) const;
  std::size_t num_blocks() const { return blocks_.size(); }
  const VoxelMapperOptions& options() const { return options_; }
  const VoxelSemanticFusion& semantics() const { return semantics_; }

 private:
  // 27 blocks around one block (null = not allocated), index (dx+1) + 3(dy+1) + 9(dz+1).
  using Neighbourhood = std::array<const VoxelBlock*, 27>;

  // Rejects a frame whose labels do not fit the class list (VoxelSemanticFusion::CheckFrame).
  IntegrateResult DoIntegrate(const Frame& frame) override;
  // num_elements = observed voxels (weight > 0), map_bytes = blocks + hash table + semantics.
  MapperStats MapSize() const override;

  const VoxelBlock* FindBlock(const Eigen::Vector3i& block_index) const;
  Neighbourhood NeighbourhoodOf(const VoxelBlock& block) const;
  void AllocateBlocks(const Frame& frame, std::vector<std::int32_t>* touched);
  void IntegrateBlock(const Frame& frame, VoxelBlock* block, bool with_semantics,
                      std::int32_t block_id, std::vector<VoxelObservation>* observations);

  VoxelMapperOptions options_;
  VoxelSemanticFusion semantics_;
  std::vector<float> ray_length_per_z_;  // per pixel: |ray| / z, turns depth differences into ray distances
  struct KeyHash {  // splitmix64 finaliser: packed neighbouring indices spread over all buckets
    std::size_t operator()(std::uint64_t k) const {
      k = (k ^ (k >> 30)) * 0xbf58476d1ce4e5b9ULL;
      k = (k ^ (k >> 27)) * 0x94d049bb133111ebULL;
      return std::size_t(k ^ (k >> 31));
    }
  };
  std::vector<std::unique_ptr<VoxelBlock>> blocks_;  // in allocation order
  std::unordered_map<std::uint64_t, std::int32_t, KeyHash> block_of_key_;  // packed index → blocks_
  std::vector<std::uint32_t> touched_stamp_;  // per block: last frame that touched it (+1)
  std::uint32_t frame_stamp_ = 0;
};

}  // namespace reefmap
