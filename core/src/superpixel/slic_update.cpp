// Seed update: mean position and intensity and Huber mean depth of every seed's members.
//
// The members are found by scanning each seed's search window in the label image, a block of
// kSlicLanes pixels at a time with the label test as a lane mask, rather than by grouping the
// pixels first (GroupSlicMembers): grouping writes every pixel to scattered per-seed arrays,
// which costs as much as reading each pixel from the (usually 2 × 2, at most 3 × 3) windows
// that cover it, and then the sums still need a pass. Only seeds whose depths reach beyond the
// Huber threshold read their window again, once per IRLS step.

#include <algorithm>
#include <limits>

#include "reefmap/core/parallelism.h"
#include "reefmap/core/superpixel/internal/slic_steps.h"
#include "slic_member_sums.h"

namespace reefmap {

using namespace slic_internal;  // this module's internal headers

namespace {

// Sums over the members of one seed.
struct WindowSums {
  int count = 0;
  double x = 0.0, y = 0.0, intensity = 0.0;
  int num_valid = 0;
  DepthSums depth;
};

// Labels labels[j … j + W − 1]; past `end` (the image's last pixel + 1) they read as −1, so that
// blocks in the last row stay inside the assignment.
template <int W>
REEFMAP_SLIC_INLINE typename SlicVec<W>::I LoadLabels(const std::int32_t* labels, std::size_t j,
                                                      std::size_t end) {
  using I = typename SlicVec<W>::I;
  if (j + W <= end) return Load<I>(labels + j);
  I v = Splat<I>(-1);
  for (std::size_t l = 0; j + l < end; ++l) v[l] = labels[j + l];
  return v;
}

// Seed k's search window, walked a row at a time in blocks of kSlicLanes pixels; float sums are
// flushed to double every rows_per_flush rows, so that a logical lane adds at most
// kSlicFloatSumBlock / kSlicLanes values in float.
struct Window {
  int k;
  int x_first, x_last, y_first, y_last;
  int rows_per_flush;

  Window(int seed, const SlicGrid& grid) : k(seed) {
    const int cx = k % grid.cells_x, cy = k / grid.cells_x;
    x_first = grid.window_x_first[cx];
    x_last = grid.window_x_last[cx];
    y_first = grid.window_y_first[cy];
    y_last = grid.window_y_last[cy];
    blocks_per_row = (x_last - x_first) / kSlicLanes + 1;
    rows_per_flush = std::max(1, kSlicFloatSumBlock / kSlicLanes / blocks_per_row);
  }

  int blocks_per_row;
};

// A window is at most 2·256 pixels wide (SlicOptions::grid_size_px ≤ 256).
constexpr int kMaxWindowBlocks = 2 * 256 / kSlicLanes;

// What a window's column blocks have in every row, computed once per window: which lanes lie in
// the window, and their pixel column.
template <int W>
struct WindowColumns {
  using V = SlicVec<W>;
  typename V::I in_window[kMaxWindowBlocks][V::kParts];
  typename V::U column[kMaxWindowBlocks][V::kParts];

  REEFMAP_SLIC_INLINE explicit WindowColumns(const Window& window) {
    typename V::U lane;
    for (int l = 0; l < W; ++l) lane[l] = static_cast<std::uint32_t>(l);
    for (int b = 0; b < window.blocks_per_row; ++b) {
      for (int part = 0; part < V::kParts; ++part) {
        const int j = window.x_first + b * kSlicLanes + part * W;
        in_window[b][part] = LaneMask<W>(window.x_last + 1 - j);
        column[b][part] = lane + static_cast<std::uint32_t>(j);
      }
    }
  }
};

// Labels of the window row at `row` + j: a plain load, unless the row's blocks reach past the
// image's last pixel (`checked`).
template <int W>
REEFMAP_SLIC_INLINE typename SlicVec<W>::I RowLabels(const std::int32_t* labels, std::size_t p,
                                                     std::size_t end, bool checked) {
  return checked ? LoadLabels<W>(labels, p, end) : Load<typename SlicVec<W>::I>(labels + p);
}

template <int W>
REEFMAP_SLIC_INLINE WindowSums SumWindow(const Window& window, const SlicPlanes& planes,
                                         const std::int32_t* labels) {
  using V = SlicVec<W>;
  using F = typename V::F;
  using I = typename V::I;
  using U = typename V::U;
  constexpr int K = V::kParts;
  const std::size_t end = static_cast<std::size_t>(planes.width) * planes.height;
  // Coordinates are exact in 32-bit lanes: a window holds at most 2^18 pixels below 2^16 each,
  // at most 2^15 per logical lane.
  U sx[K] = {}, sy[K] = {};
  I count[K] = {}, valid[K] = {};
  F lo[K], hi[K];
  for (int part = 0; part < K; ++part) {
    lo[part] = Splat<F>(std::numeric_limits<float>::infinity());
    hi[part] = -lo[part];
  }
  const WindowColumns<W> columns(window);
  const I key = Splat<I>(window.k);
  const std::size_t row_span = static_cast<std::size_t>(window.blocks_per_row) * kSlicLanes;
  WindowSums sums;
  for (int y0 = window.y_first; y0 <= window.y_last; y0 += window.rows_per_flush) {
    F si[K] = {}, sz[K] = {};
    for (int y = y0; y <= std::min(window.y_last, y0 + window.rows_per_flush - 1); ++y) {
      const std::size_t row = static_cast<std::size_t>(y) * planes.width;
      const bool checked = row + window.x_first + row_span > end;
      const U yv = Splat<U>(static_cast<std::uint32_t>(y));
      for (int b = 0; b < window.blocks_per_row; ++b) {
        for (int part = 0; part < K; ++part) {
          const std::size_t p = row + window.x_first + b * kSlicLanes + part * W;
          const I member =
              columns.in_window[b][part] & (RowLabels<W>(labels, p, end, checked) == key);
          const F z = Load<F>(planes.depth_m.data() + p);
          const I has_depth = member & (z > 0.0f);
          count[part] -= member;
          valid[part] -= has_depth;
          sx[part] += member ? columns.column[b][part] : U{};
          sy[part] += member ? yv : U{};
          si[part] += member ? Load<F>(planes.intensity_feature.data() + p) : F{};
          sz[part] += has_depth ? z : F{};
          // Depths with has_depth are finite and > 0, so a lane's maximum may start from the
          // 0 of the pixels without one: the result is read only when some lane has a depth,
          // whose maximum is then > 0 and the same as over the depths alone.
          lo[part] = has_depth ? Min(z, lo[part]) : lo[part];
          hi[part] = Max(has_depth ? z : F{}, hi[part]);
        }
      }
    }
    sums.intensity += SumLanes(si);
    sums.depth.sum += SumLanes(sz);
  }
  sums.count = static_cast<int>(SumLanes(count));
  sums.num_valid = static_cast<int>(SumLanes(valid));
  sums.x = SumLanes(sx);
  sums.y = SumLanes(sy);
  sums.depth.min = lo[0][0];
  sums.depth.max = hi[0][0];
  for (int part = 0; part < K; ++part) {
    for (int l = 0; l < W; ++l) {
      sums.depth.min = std::min(sums.depth.min, lo[part][l]);
      sums.depth.max = std::max(sums.depth.max, hi[part][l]);
    }
  }
  return sums;
}

// The valid depths of a seed's members, read from its window for every Huber step.
template <int W>
struct WindowDepths {
  const Window& window;
  const SlicPlanes& planes;
  const std::int32_t* labels;

  REEFMAP_SLIC_INLINE HuberDeficitSums Deficits(float m, float huber) const {
    using V = SlicVec<W>;
    using F = typename V::F;
    using I = typename V::I;
    constexpr int K = V::kParts;
    const std::size_t end = static_cast<std::size_t>(planes.width) * planes.height;
    const I key = Splat<I>(window.k);
    const WindowColumns<W> columns(window);
    const std::size_t row_span = static_cast<std::size_t>(window.blocks_per_row) * kSlicLanes;
    HuberDeficitSums sums;
    for (int y0 = window.y_first; y0 <= window.y_last; y0 += window.rows_per_flush) {
      F dw[K] = {}, dwz[K] = {};
      for (int y = y0; y <= std::min(window.y_last, y0 + window.rows_per_flush - 1); ++y) {
        const std::size_t row = static_cast<std::size_t>(y) * planes.width;
        const bool checked = row + window.x_first + row_span > end;
        for (int b = 0; b < window.blocks_per_row; ++b) {
          for (int part = 0; part < K; ++part) {
            const std::size_t p = row + window.x_first + b * kSlicLanes + part * W;
            const F z = Load<F>(planes.depth_m.data() + p);
            const I has_depth = columns.in_window[b][part] &
                                (RowLabels<W>(labels, p, end, checked) == key) & (z > 0.0f);
            const F deficit = HuberDeficit<W>(z, m, huber, has_depth);
            dw[part] += deficit;
            dwz[part] += deficit * z;
          }
        }
      }
      sums.w += SumLanes(dw);
      sums.wz += SumLanes(dwz);
    }
    return sums;
  }
};

template <int W>
REEFMAP_SLIC_INLINE void UpdateSeed(int k, const SlicPlanes& planes, const SlicGrid& grid,
                                    const std::int32_t* labels, const SlicOptions& options,
                                    SlicSeed* seed) {
  const Window window(k, grid);
  const WindowSums sums = SumWindow<W>(window, planes, labels);
  if (sums.count == 0) return;
  seed->u_px = static_cast<float>(sums.x / sums.count);
  seed->v_px = static_cast<float>(sums.y / sums.count);
  seed->intensity = static_cast<float>(sums.intensity / sums.count / planes.scales.intensity);
  const int n = sums.num_valid;
  if (n == 0) {
    seed->has_depth = false;
    seed->depth_m = 0.0f;
    seed->inv_depth_per_m = 0.0f;
    return;
  }
  const double start = seed->has_depth ? seed->depth_m : sums.depth.sum / n;
  seed->depth_m =
      static_cast<float>(HuberMean(WindowDepths<W>{window, planes, labels}, n, sums.depth, start,
                                   options.depth_huber_m, options.robust_iterations));
  seed->inv_depth_per_m = 1.0f / seed->depth_m;
  seed->has_depth = true;
}

void UpdateSeedBaseline(int k, const SlicPlanes& planes, const SlicGrid& grid,
                        const std::int32_t* labels, const SlicOptions& options, SlicSeed* seed) {
  UpdateSeed<4>(k, planes, grid, labels, options, seed);
}

#if REEFMAP_SLIC_HAVE_AVX2
REEFMAP_SLIC_AVX2 void UpdateSeedAvx2(int k, const SlicPlanes& planes, const SlicGrid& grid,
                                      const std::int32_t* labels, const SlicOptions& options,
                                      SlicSeed* seed) {
  UpdateSeed<8>(k, planes, grid, labels, options, seed);
}
#endif

}  // namespace

void UpdateSlicSeeds(const SlicPlanes& planes, const SlicGrid& grid,
                     const std::vector<std::int32_t>& assignment, const SlicOptions& options,
                     std::vector<SlicSeed>* seeds) {
  const int num_seeds = static_cast<int>(seeds->size());
  auto* update = UpdateSeedBaseline;
#if REEFMAP_SLIC_HAVE_AVX2
  if (SlicUseAvx2(options.use_avx2)) update = UpdateSeedAvx2;
#endif
ParallelFor(0, num_seeds, kSlicSeedGrain, SlicThreadCount(options), [&](int k) {
    update(k, planes, grid, assignment.data(), options, &(*seeds)[k]);
  });
}

}  // namespace reefmap
