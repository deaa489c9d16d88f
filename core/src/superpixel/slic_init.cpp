// The initial seeds of SLIC (see InitSlicSeeds in slic_steps.h).

#include <algorithm>
#include <vector>

#include "reefmap/core/parallelism.h"
#include "reefmap/core/superpixel/internal/slic_steps.h"
#include "slic_member_sums.h"

namespace reefmap {

using namespace slic_internal;  // this module's internal headers

namespace {

// Squared central-difference gradient of the intensity feature, replicating the border.
float GradientSq(const SlicPlanes& planes, int x, int y) {
  const int w = planes.width, h = planes.height;
  const float* f = planes.intensity_feature.data();
  if (x > 0 && x + 1 < w && y > 0 && y + 1 < h) {
    const float* c = f + static_cast<std::size_t>(y) * w + x;
    const float gx = c[1] - c[-1], gy = c[w] - c[-w];
    return gx * gx + gy * gy;
  }
  auto at = [&](int px, int py) {
    return f[static_cast<std::size_t>(std::clamp(py, 0, h - 1)) * w + std::clamp(px, 0, w - 1)];
  };
  const float gx = at(x + 1, y) - at(x - 1, y);
  const float gy = at(x, y + 1) - at(x, y - 1);
  return gx * gx + gy * gy;
}

// Valid depths of the pixels in [x0, x1] × [y0, y1] (clipped to the image) into `depths`,
// followed by kSlicLanes zeros for the lane loops; returns how many there are.
int CollectDepths(const SlicPlanes& planes, int x0, int x1, int y0, int y1,
                  std::vector<float>* depths) {
  depths->clear();
  for (int y = std::max(y0, 0); y <= std::min(y1, planes.height - 1); ++y) {
    const float* row = planes.depth_m.data() + static_cast<std::size_t>(y) * planes.width;
    for (int x = std::max(x0, 0); x <= std::min(x1, planes.width - 1); ++x) {
      if (row[x] > 0.0f) depths->push_back(row[x]);
    }
  }
  const int n = static_cast<int>(depths->size());
  depths->resize(n + kSlicLanes, 0.0f);
  return n;
}

// The 5th smallest of nine values by a fixed network of 19 compare-exchanges (Paeth's median of
// nine), which costs a fraction of a general selection on this, the common, case.
float MedianOfNine(float* p) {
  auto sort2 = [](float& a, float& b) {
    const float lo = std::min(a, b);
    b = std::max(a, b);
    a = lo;
  };
  sort2(p[1], p[2]), sort2(p[4], p[5]), sort2(p[7], p[8]);
  sort2(p[0], p[1]), sort2(p[3], p[4]), sort2(p[6], p[7]);
  sort2(p[1], p[2]), sort2(p[4], p[5]), sort2(p[7], p[8]);
  sort2(p[0], p[3]), sort2(p[5], p[8]), sort2(p[4], p[7]);
  sort2(p[3], p[6]), sort2(p[1], p[4]), sort2(p[2], p[5]);
  sort2(p[4], p[7]), sort2(p[4], p[2]), sort2(p[6], p[4]);
  sort2(p[4], p[2]);
  return p[4];
}

// The (n/2)-th smallest of depths[0..n); reorders them.
float Median(float* depths, int n) {
  if (n == 9) return MedianOfNine(depths);
  std::nth_element(depths, depths + n / 2, depths + n);
  return depths[n / 2];
}

SlicSeed InitSeed(int k, const SlicPlanes& planes, const SlicGrid& grid, const SlicOptions& options,
                  std::vector<float>* depths) {
  const int s = grid.grid_size_px;
  const int x_first = (k % grid.cells_x) * s;
  const int y_first = (k / grid.cells_x) * s;
  const int x_last = std::min(x_first + s, planes.width) - 1;
  const int y_last = std::min(y_first + s, planes.height) - 1;
  int best_x = (x_first + x_last + 1) / 2;
  int best_y = (y_first + y_last + 1) / 2;
  // SLIC moves the seed to the lowest intensity gradient in the 3×3 neighbourhood of the cell
  // centre, so that it does not start on an edge (thesis §4.3); the centre wins ties.
  float best_gradient = GradientSq(planes, best_x, best_y);
  const int cx = best_x, cy = best_y;
  for (int y = std::max(cy - 1, y_first); y <= std::min(cy + 1, y_last); ++y) {
    for (int x = std::max(cx - 1, x_first); x <= std::min(cx + 1, x_last); ++x) {
      const float g = GradientSq(planes, x, y);
      if (g < best_gradient) {
        best_gradient = g;
        best_x = x;
        best_y = y;
      }
    }
  }
  SlicSeed seed;
  seed.u_px = static_cast<float>(best_x);
  seed.v_px = static_cast<float>(best_y);
  seed.intensity =
      planes.intensity_feature[static_cast<std::size_t>(best_y) * planes.width + best_x] /
      planes.scales.intensity;
  // Depth: robust mean of the valid depths around the seed pixel, else of the whole cell,
  // started from their median.
  int n = CollectDepths(planes, best_x - 1, best_x + 1, best_y - 1, best_y + 1, depths);
  if (n == 0) n = CollectDepths(planes, x_first, x_last, y_first, y_last, depths);
  seed.has_depth = n > 0;
  if (!seed.has_depth) return seed;
  const DepthSums sums = SumDepths<4>(depths->data(), n);
  const double start = Median(depths->data(), n);
  seed.depth_m =
      static_cast<float>(HuberMean(ContiguousDepths<4>{depths->data(), n}, n, sums, start,
                                   options.depth_huber_m, options.robust_iterations));
  seed.inv_depth_per_m = 1.0f / seed.depth_m;
  return seed;
}

}  // namespace

void InitSlicSeeds(const SlicPlanes& planes, const SlicGrid& grid, const SlicOptions& options,
                   std::vector<SlicSeed>* seeds) {
  seeds->resize(grid.num_cells());
ParallelForChunks(0, grid.num_cells(), kSlicSeedGrain, SlicThreadCount(options),
                    [&](int first, int last) {
                      std::vector<float> depths;
                      for (int k = first; k < last; ++k) {
                        (*seeds)[k] = InitSeed(k, planes, grid, options, &depths);
                      }
                    });
}

std::vector<SlicSeed> InitSlicSeeds(const SlicPlanes& planes, const SlicGrid& grid,
                                    const SlicOptions& options) {
  std::vector<SlicSeed> seeds;
  InitSlicSeeds(planes, grid, options, &seeds);
  return seeds;
}

}  // namespace reefmap
