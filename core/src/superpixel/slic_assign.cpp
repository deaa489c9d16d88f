// SLIC assignment step: every pixel to the nearest candidate seed under D (slic_steps.h).
//
// Seed-major within a row: for each candidate seed, one contiguous loop over the pixels of its
// window in that row updates the running minimum. The loop body has no data-dependent branches,
// so the compiler vectorises it, and visiting seeds in ascending index with a strict `<`
// reproduces the "lowest index wins ties" rule of the pixel-major definition.

#include <algorithm>
#include <limits>

#include "reefmap/core/superpixel/slic_steps.h"

namespace reefmap {
namespace {

// Seed position, intensity and inverse depth multiplied by the feature scales.
struct SeedFeatures {
  float u, v, intensity, inv_depth;
};

void AssignRow(int y, const SlicPlanes& planes, const SlicGrid& grid,
               const std::vector<SeedFeatures>& seeds, std::vector<float>* best_scratch,
               std::int32_t* __restrict out) {
  const int width = grid.width;
  const std::size_t row_offset = static_cast<std::size_t>(y) * width;
  const float* __restrict intensity = planes.intensity_feature.data() + row_offset;
  const float* __restrict inv_depth = planes.inv_depth_feature.data() + row_offset;
  const float* __restrict depth = planes.depth_m.data() + row_offset;
  const float* __restrict u = planes.u_feature.data();
  float* __restrict best = best_scratch->data();
  std::fill(best, best + width, std::numeric_limits<float>::infinity());

  const float v = static_cast<float>(y) * planes.scales.spatial;
  const int s = grid.grid_size_px;
  const int cy_first = std::max(0, y / s - 2);
  const int cy_last = std::min(grid.cells_y - 1, y / s + 2);
  for (int cy = cy_first; cy <= cy_last; ++cy) {
    if (y < grid.window_y_first[cy] || y > grid.window_y_last[cy]) continue;
    for (int cx = 0; cx < grid.cells_x; ++cx) {
      const std::int32_t k = cy * grid.cells_x + cx;
      const SeedFeatures seed = seeds[k];
      const float dv = v - seed.v;
      const float dv2 = dv * dv;
      const int x_last = grid.window_x_last[cx];
      // Masks and min instead of ?: keep the body branch-free so that it vectorises; the values
      // are exactly those of the ?: form (0·dz² = 0, 1·dz² = dz²).
      for (int x = grid.window_x_first[cx]; x <= x_last; ++x) {
        const float du = u[x] - seed.u;
        const float di = intensity[x] - seed.intensity;
        const float dz = inv_depth[x] - seed.inv_depth;
        const float d = ((du * du + dv2) + di * di) + static_cast<float>(depth[x] > 0.0f) * (dz * dz);
        const float previous = best[x];
        const std::int32_t better = -static_cast<std::int32_t>(d < previous);
        best[x] = std::min(previous, d);
        out[x] = (k & better) | (out[x] & ~better);
      }
    }
  }
}

}  // namespace

void AssignSlicPixels(const SlicPlanes& planes, const SlicGrid& grid,
                      const std::vector<SlicSeed>& seeds, const SlicOptions& options,
                      std::vector<std::int32_t>* assignment) {
  assignment->resize(static_cast<std::size_t>(grid.width) * grid.height);
  const SlicFeatureScales& scales = planes.scales;
  std::vector<SeedFeatures> features(seeds.size());
  for (std::size_t k = 0; k < seeds.size(); ++k) {
    const SlicSeed& s = seeds[k];
    features[k] = {s.u_px * scales.spatial, s.v_px * scales.spatial, s.intensity * scales.intensity,
                   s.has_depth ? s.inv_depth_per_m * scales.inverse_depth : 0.0f};
  }
#pragma omp parallel num_threads(SlicThreadCount(options))
  {
    std::vector<float> best(grid.width);
#pragma omp for schedule(static)
    for (int y = 0; y < grid.height; ++y) {
      AssignRow(y, planes, grid, features, &best,
                assignment->data() + static_cast<std::size_t>(y) * grid.width);
    }
  }
}

}  // namespace reefmap
