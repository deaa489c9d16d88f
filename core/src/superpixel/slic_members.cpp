// Grouping of pixels by seed, and the seed update (mean position and intensity, Huber depth).

#include <cmath>

#include "reefmap/core/superpixel/slic_steps.h"

namespace reefmap {

void GroupSlicMembers(const SlicGrid& grid, const std::vector<std::int32_t>& assignment,
                      SlicMembers* out) {
  // Counting sort: one pass to count, one to place; row-major order within each seed.
  SlicMembers& members = *out;
  const int num_seeds = grid.num_cells();
  members.offsets.assign(num_seeds + 1, 0);
  for (const std::int32_t k : assignment) ++members.offsets[k + 1];
  for (int k = 0; k < num_seeds; ++k) members.offsets[k + 1] += members.offsets[k];
  members.x.resize(assignment.size());
  members.y.resize(assignment.size());
  std::vector<std::int32_t> next(members.offsets.begin(), members.offsets.end() - 1);
  const std::int32_t* labels = assignment.data();
  for (int y = 0; y < grid.height; ++y) {
    for (int x = 0; x < grid.width; ++x) {
      const std::int32_t slot = next[*labels++]++;
      members.x[slot] = static_cast<std::uint16_t>(x);
      members.y[slot] = static_cast<std::uint16_t>(y);
    }
  }
}

float HuberMeanDepth(const float* depths, int n, double start_m, const SlicOptions& options) {
  // Σw·z and Σw as the plain sums minus the (1 − w) shares of the outliers: inliers (w = 1), the
  // common case, then cost one comparison and no dependent additions.
  const double huber = options.depth_huber_m;
  double sum_z = 0.0;
  for (int i = 0; i < n; ++i) sum_z += depths[i];
  double mean = start_m;
  for (int it = 0; it < options.robust_iterations; ++it) {
    double deficit_w = 0.0, deficit_wz = 0.0;
    for (int i = 0; i < n; ++i) {
      const double residual = std::abs(depths[i] - mean);
      if (residual > huber) {
        const double deficit = 1.0 - huber / residual;
        deficit_w += deficit;
        deficit_wz += deficit * depths[i];
      }
    }
    mean = (sum_z - deficit_wz) / (n - deficit_w);
  }
  return static_cast<float>(mean);
}

void UpdateSlicSeeds(const SlicPlanes& planes, const SlicMembers& members,
                     const SlicOptions& options, std::vector<SlicSeed>* seeds) {
  const int num_seeds = static_cast<int>(seeds->size());
  const int width = planes.width;
#pragma omp parallel num_threads(SlicThreadCount(options))
  {
    std::vector<float> depths;
#pragma omp for schedule(static)
    for (int k = 0; k < num_seeds; ++k) {
      const int first = members.offsets[k];
      const int count = members.offsets[k + 1] - first;
      if (count == 0) continue;
      double sum_u = 0.0, sum_v = 0.0, sum_intensity = 0.0, sum_z = 0.0;
      depths.clear();
      for (int i = first; i < first + count; ++i) {
        const int x = members.x[i], y = members.y[i];
        const std::size_t p = static_cast<std::size_t>(y) * width + x;
        sum_u += x;
        sum_v += y;
        sum_intensity += planes.intensity_feature[p];
        const float z = planes.depth_m[p];
        if (z > 0.0f) {
          depths.push_back(z);
          sum_z += z;
        }
      }
      SlicSeed& seed = (*seeds)[k];
      seed.u_px = static_cast<float>(sum_u / count);
      seed.v_px = static_cast<float>(sum_v / count);
      seed.intensity = static_cast<float>(sum_intensity / count / planes.scales.intensity);
      if (depths.empty()) {
        seed.has_depth = false;
        seed.depth_m = 0.0f;
        seed.inv_depth_per_m = 0.0f;
        continue;
      }
      const double start = seed.has_depth ? seed.depth_m : sum_z / depths.size();
      seed.depth_m =
          HuberMeanDepth(depths.data(), static_cast<int>(depths.size()), start, options);
      seed.inv_depth_per_m = 1.0f / seed.depth_m;
      seed.has_depth = true;
    }
  }
}

}  // namespace reefmap
