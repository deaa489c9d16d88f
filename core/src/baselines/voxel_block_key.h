#pragma once
// Packing of signed 3-D grid indices into one 64-bit hash key (21 bits per axis, so ±2²⁰
// blocks or voxels: ±1000 km of blocks even at 1 cm voxels).

#include <cstdint>

#include <Eigen/Core>

namespace reefmap {

inline std::uint64_t PackGridIndex(const Eigen::Vector3i& i) {
  constexpr std::uint64_t kMask = (1ULL << 21) - 1;
  constexpr std::int64_t kOffset = 1LL << 20;
  return ((std::uint64_t(i.x() + kOffset) & kMask)) |
         ((std::uint64_t(i.y() + kOffset) & kMask) << 21) |
         ((std::uint64_t(i.z() + kOffset) & kMask) << 42);
}

// floor(a / b) for b > 0.
inline int FloorDiv(int a, int b) { return a >= 0 ? a / b : -((-a + b - 1) / b); }

}  // namespace reefmap
