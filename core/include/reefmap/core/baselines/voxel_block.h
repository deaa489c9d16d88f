#pragma once
// Storage of the voxel TSDF baseline: blocks of 8³ voxels, structure of arrays per block.

#include <array>
#include <cstdint>

#include <Eigen/Core>

namespace reefmap {

inline constexpr int kVoxelBlockSide = 8;
inline constexpr int kVoxelsPerBlock = kVoxelBlockSide * kVoxelBlockSide * kVoxelBlockSide;

// Index of voxel (x, y, z) ∈ [0, 8)³ inside its block.
inline int LocalVoxelIndex(int x, int y, int z) {
  return x + kVoxelBlockSide * (y + kVoxelBlockSide * z);
}

struct VoxelBlock {
  Eigen::Vector3i index = Eigen::Vector3i::Zero();  // block coordinates: origin = index · 8 · voxel
  std::array<float, kVoxelsPerBlock> tsdf_m;        // truncated signed distance, + in front
  std::array<float, kVoxelsPerBlock> weight;        // 0 = never observed
  std::array<std::uint8_t, 3 * kVoxelsPerBlock> rgb;  // weighted mean colour
  std::array<std::int32_t, kVoxelsPerBlock> semantic_slot;  // −1 = no label yet

  VoxelBlock() {
    tsdf_m.fill(0.0f);
    weight.fill(0.0f);
    rgb.fill(0);
    semantic_slot.fill(-1);
  }
};

// One voxel's state, as returned by VoxelMapper::VoxelAt.
struct VoxelSample {
  float tsdf_m = 0.0f;
  float weight = 0.0f;
  std::uint8_t r = 0, g = 0, b = 0;
  std::int32_t semantic_slot = -1;
};

}  // namespace reefmap
