// Surface extraction of the voxel TSDF baseline: zero-crossing points and marching cubes.

#include <cmath>
#include <unordered_map>
#include <utility>

#include "baselines/marching_cubes_tables.h"
#include "baselines/voxel_block_key.h"
#include "reefmap/core/baselines/voxel_mapper.h"

namespace reefmap {
namespace {

// A voxel addressed relative to a block: coordinates in [−8, 16)³ reach the 26 neighbours.
struct VoxelRef {
  const VoxelBlock* block = nullptr;
  int index = 0;
};

template <typename Nb>
bool Lookup(const Nb& nb, int x, int y, int z, float min_weight, VoxelRef* ref) {
  const int bx = (x + kVoxelBlockSide) / kVoxelBlockSide - 1;
  const int by = (y + kVoxelBlockSide) / kVoxelBlockSide - 1;
  const int bz = (z + kVoxelBlockSide) / kVoxelBlockSide - 1;
  const VoxelBlock* block = nb[(bx + 1) + 3 * ((by + 1) + 3 * (bz + 1))];
  if (block == nullptr) return false;
  const int i = LocalVoxelIndex(x - kVoxelBlockSide * bx, y - kVoxelBlockSide * by,
                                z - kVoxelBlockSide * bz);
  if (!(block->weight[i] > min_weight)) return false;
  ref->block = block;
  ref->index = i;
  return true;
}

float Tsdf(const VoxelRef& r) { return r.block->tsdf_m[r.index]; }

// TSDF gradient at a voxel by central differences, one-sided where a neighbour is unobserved.
template <typename Nb>
Eigen::Vector3f Gradient(const Nb& nb, int x, int y, int z, float value, float voxel,
                         float min_weight) {
  Eigen::Vector3f g = Eigen::Vector3f::Zero();
  for (int a = 0; a < 3; ++a) {
    Eigen::Vector3i e = Eigen::Vector3i::Zero();
    e[a] = 1;
    VoxelRef plus, minus;
    const bool has_plus = Lookup(nb, x + e.x(), y + e.y(), z + e.z(), min_weight, &plus);
    const bool has_minus = Lookup(nb, x - e.x(), y - e.y(), z - e.z(), min_weight, &minus);
    if (has_plus && has_minus) {
      g[a] = (Tsdf(plus) - Tsdf(minus)) / (2.0f * voxel);
    } else if (has_plus) {
      g[a] = (Tsdf(plus) - value) / voxel;
    } else if (has_minus) {
      g[a] = (value - Tsdf(minus)) / voxel;
    }
  }
  return g;
}

// Cube corner offsets and edges in the order of the marching-cubes tables.
constexpr int kCorner[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                               {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
constexpr int kEdge[12][2] = {{0, 1}, {1, 2}, {2, 3}, {3, 0}, {4, 5}, {5, 6},
                              {6, 7}, {7, 4}, {0, 4}, {1, 5}, {2, 6}, {3, 7}};

// Key of a grid edge: its lower end's global voxel index (20 bits per axis) and its axis.
std::uint64_t EdgeKey(const Eigen::Vector3i& lower, int axis) {
  constexpr std::uint64_t kMask = (1ULL << 20) - 1;
  constexpr std::int64_t kOffset = 1LL << 19;
  const std::uint64_t packed = (std::uint64_t(lower.x() + kOffset) & kMask) |
                               ((std::uint64_t(lower.y() + kOffset) & kMask) << 20) |
                               ((std::uint64_t(lower.z() + kOffset) & kMask) << 40);
  return (packed << 2) | std::uint64_t(axis);
}

}  // namespace

MapCloud VoxelMapper::ExportCloud() const {
  MapCloud cloud;
  const float voxel = options_.voxel_size_m;
  const float min_w = options_.min_surface_weight;
  for (const auto& block_ptr : blocks_) {
    const VoxelBlock& block = *block_ptr;
    const Neighbourhood nb = NeighbourhoodOf(block);
    const Eigen::Vector3i base = block.index * kVoxelBlockSide;
    for (int z = 0; z < kVoxelBlockSide; ++z) {
      for (int y = 0; y < kVoxelBlockSide; ++y) {
        for (int x = 0; x < kVoxelBlockSide; ++x) {
          const int i0 = LocalVoxelIndex(x, y, z);
          if (!(block.weight[i0] > min_w)) continue;
          const float t0 = block.tsdf_m[i0];
          const VoxelRef v0{&block, i0};
          for (int a = 0; a < 3; ++a) {
            const int x1 = x + (a == 0), y1 = y + (a == 1), z1 = z + (a == 2);
            VoxelRef v1;
            if (!Lookup(nb, x1, y1, z1, min_w, &v1)) continue;
            const float t1 = Tsdf(v1);
            if ((t0 >= 0.0f) == (t1 >= 0.0f)) continue;
            const float f = t0 / (t0 - t1);
            MapElement e;
            e.p_W = ((base + Eigen::Vector3i(x, y, z)).cast<float>() +
                     Eigen::Vector3f::Constant(0.5f)) * voxel;
            e.p_W[a] += f * voxel;
            const Eigen::Vector3f g = (1.0f - f) * Gradient(nb, x, y, z, t0, voxel, min_w) +
                                      f * Gradient(nb, x1, y1, z1, t1, voxel, min_w);
            const float g_norm = g.norm();
            if (g_norm > 0.0f) e.n_W = g / g_norm;
            e.radius_m = 0.5f * voxel;
            e.area_m2 = voxel * voxel * (g_norm > 0.0f ? std::abs(e.n_W[a]) : 1.0f);
            const VoxelRef& near = std::abs(t0) <= std::abs(t1) ? v0 : v1;
            semantics_.Describe(near.block->semantic_slot[near.index], &e.label, &e.confidence,
                                &e.entropy);
            e.weight = near.block->weight[near.index];
            e.r = near.block->rgb[3 * near.index];
            e.g = near.block->rgb[3 * near.index + 1];
            e.b = near.block->rgb[3 * near.index + 2];
            cloud.elements.push_back(e);
          }
        }
      }
    }
  }
  return cloud;
}

MapMesh VoxelMapper::ExportMesh() const {
  MapMesh mesh;
  const float voxel = options_.voxel_size_m;
  const float min_w = options_.min_surface_weight;
  std::unordered_map<std::uint64_t, std::int32_t> vertex_of_edge;
  for (const auto& block_ptr : blocks_) {
    const VoxelBlock& block = *block_ptr;
    const Neighbourhood nb = NeighbourhoodOf(block);
    const Eigen::Vector3i base = block.index * kVoxelBlockSide;
    for (int z = 0; z < kVoxelBlockSide; ++z) {
      for (int y = 0; y < kVoxelBlockSide; ++y) {
        for (int x = 0; x < kVoxelBlockSide; ++x) {
          VoxelRef corner[8];
          float value[8];
          int cube = 0;
          bool observed = true;
          for (int c = 0; c < 8 && observed; ++c) {
            observed = Lookup(nb, x + kCorner[c][0], y + kCorner[c][1], z + kCorner[c][2],
                              min_w, &corner[c]);
            if (observed) {
              value[c] = Tsdf(corner[c]);
              if (value[c] < 0.0f) cube |= 1 << c;
            }
          }
          if (!observed || marching_cubes::kEdgeTable[cube] == 0) continue;
          std::int32_t vertex[12];
          for (int e = 0; e < 12; ++e) {
            if (!(marching_cubes::kEdgeTable[cube] & (1u << e))) continue;
            const int a = kEdge[e][0], b = kEdge[e][1];
            // Orient every edge from its lower corner so both cubes sharing it agree.
            int lo = a, hi = b;
            int axis = 0;
            for (int k = 0; k < 3; ++k) {
              if (kCorner[a][k] != kCorner[b][k]) {
                axis = k;
                if (kCorner[a][k] > kCorner[b][k]) std::swap(lo, hi);
              }
            }
            const Eigen::Vector3i lower =
                base + Eigen::Vector3i(x + kCorner[lo][0], y + kCorner[lo][1], z + kCorner[lo][2]);
            const auto [it, inserted] =
                vertex_of_edge.try_emplace(EdgeKey(lower, axis), std::int32_t(mesh.vertices_W.size()));
            vertex[e] = it->second;
            if (!inserted) continue;
            const float f = value[lo] / (value[lo] - value[hi]);
            Eigen::Vector3f p = (lower.cast<float>() + Eigen::Vector3f::Constant(0.5f)) * voxel;
            p[axis] += f * voxel;
            mesh.vertices_W.push_back(p);
            const VoxelRef& near =
                std::abs(value[lo]) <= std::abs(value[hi]) ? corner[lo] : corner[hi];
            std::uint16_t label;
            float confidence, entropy;
            semantics_.Describe(near.block->semantic_slot[near.index], &label, &confidence,
                                &entropy);
            mesh.vertex_labels.push_back(label);
            const std::uint8_t* rgb = &near.block->rgb[3 * std::size_t(near.index)];
            mesh.vertex_colours.emplace_back(rgb[0], rgb[1], rgb[2]);
          }
          const int* tri = marching_cubes::kTriangleTable[cube];
          for (int t = 0; tri[t] >= 0; t += 3) {
            // Bourke's tables wind clockwise seen from the outside (value > 0) in this corner order.
            mesh.triangles.emplace_back(vertex[tri[t]], vertex[tri[t + 2]], vertex[tri[t + 1]]);
          }
        }
      }
    }
  }
  return mesh;
}

}  // namespace reefmap
