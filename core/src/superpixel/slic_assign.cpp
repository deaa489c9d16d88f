// SLIC assignment step: every pixel to the nearest candidate seed under D (slic_steps.h).
//
// Pixel-major in blocks: the columns of a row split into segments whose pixels share the same
// candidate cell columns (SlicGrid::column_segments), so a block of kSlicLanes pixels of one
// segment has one list of at most 3 × 3 candidate seeds (2 × 2 inside the image). The block's
// running minimum and label stay in registers while the candidates are tried in ascending seed
// index with a strict `<`, which is the "lowest index wins ties" rule of the definition.

#include <algorithm>
#include <cstring>
#include <limits>

#include "reefmap/core/parallelism.h"
#include "reefmap/core/superpixel/internal/slic_steps.h"
#include "slic_lanes.h"

namespace reefmap {

using namespace slic_internal;  // this module's internal headers

namespace {

// Seed position, intensity and inverse depth multiplied by the feature scales, and the index.
struct SeedFeatures {
  float u, v, intensity, inv_depth;
  std::int32_t index;
};

// Windows are |Δ| < S around centres S apart (the last, partial cell's centre at most S from its
// neighbour's), so at most 3 cell rows cover any pixel.
constexpr int kMaxCandidateRows = 3;

// The candidates of a block: seeds rows[r]·cells_x + cx for r < num_rows, cx in the segment's
// columns; ascending index.
struct Candidates {
  const SeedFeatures* seeds;
  int rows[kMaxCandidateRows];
  int num_rows;
  int cells_x;
  int cx_first, cx_count;
};

// D of every candidate for the pixels x … x + kSlicLanes − 1 of the row at `row_offset`, whose
// spatial feature is v (the planes are padded, so the block may run past the segment), and the
// label of the minimum for the first n of them.
template <int W>
REEFMAP_SLIC_INLINE void AssignBlock(const SlicPlanes& planes, std::size_t row_offset, float v,
                                     int x, const Candidates& c, int n, std::int32_t* out) {
  using V = SlicVec<W>;
  using F = typename V::F;
  using I = typename V::I;
  constexpr int K = V::kParts;
  std::int32_t labels[kSlicLanes];
  // The block's K vectors of W pixels take every candidate in turn, so that each candidate's
  // features are broadcast once per block (SSE2 has no broadcast from memory); minimum and label
  // stay in registers.
  F u[K], intensity[K], inv_depth[K], has_depth[K], best[K];
  I label[K];
  for (int part = 0; part < K; ++part) {
    const int px = x + part * W;
    const std::size_t p = row_offset + px;
    u[part] = Load<F>(planes.u_feature.data() + px);
    intensity[part] = Load<F>(planes.intensity_feature.data() + p);
    inv_depth[part] = Load<F>(planes.inv_depth_feature.data() + p);
    // 0·dz² = 0 and 1·dz² = dz² exactly: the "has depth ? dz² : 0" of the definition.
    has_depth[part] = Load<F>(planes.depth_m.data() + p) > 0.0f ? Splat<F>(1.0f) : F{};
    best[part] = Splat<F>(std::numeric_limits<float>::infinity());
    label[part] = I{};
  }
  for (int r = 0; r < c.num_rows; ++r) {
    const SeedFeatures* row_seeds = c.seeds + c.rows[r] * c.cells_x;
    for (int cx = c.cx_first; cx < c.cx_first + c.cx_count; ++cx) {
      const SeedFeatures& seed = row_seeds[cx];
      const float dv = v - seed.v;
      const float dv2 = dv * dv;
      const F seed_u = Splat<F>(seed.u), seed_intensity = Splat<F>(seed.intensity),
              seed_inv_depth = Splat<F>(seed.inv_depth);
      const I seed_index = I{} + seed.index;  // (a sum with zero: one broadcast)
      for (int part = 0; part < K; ++part) {
        const F du = u[part] - seed_u;
        const F di = intensity[part] - seed_intensity;
        const F dz = inv_depth[part] - seed_inv_depth;
        const F d = ((du * du + dv2) + di * di) + has_depth[part] * (dz * dz);
        const I better = d < best[part];
        label[part] = better ? seed_index : label[part];
        best[part] = Min(d, best[part]);  // = better ? d : best
      }
    }
  }
  for (int part = 0; part < K; ++part) {
    Store(label[part], n == kSlicLanes ? out + part * W : labels + part * W);
  }
  if (n < kSlicLanes) std::memcpy(out, labels, sizeof(std::int32_t) * n);
}

template <int W>
REEFMAP_SLIC_INLINE void AssignRow(int y, const SlicPlanes& planes, const SlicGrid& grid,
                                   const std::vector<SeedFeatures>& seeds, std::int32_t* out) {
  Candidates c;
  c.seeds = seeds.data();
  c.cells_x = grid.cells_x;
  c.num_rows = 0;
  const int s = grid.grid_size_px;
  for (int cy = std::max(0, y / s - 2); cy <= std::min(grid.cells_y - 1, y / s + 2); ++cy) {
    if (y >= grid.window_y_first[cy] && y <= grid.window_y_last[cy]) c.rows[c.num_rows++] = cy;
  }
  const std::size_t row_offset = static_cast<std::size_t>(y) * grid.width;
  const float v = static_cast<float>(y) * planes.scales.spatial;
  for (const SlicGrid::ColumnSegment& segment : grid.column_segments) {
    c.cx_first = segment.cx_first;
    c.cx_count = segment.cx_count;
    for (int x = segment.x_begin; x < segment.x_end; x += kSlicLanes) {
      AssignBlock<W>(planes, row_offset, v, x, c, std::min(kSlicLanes, segment.x_end - x), out + x);
    }
  }
}

void AssignRowBaseline(int y, const SlicPlanes& planes, const SlicGrid& grid,
                       const std::vector<SeedFeatures>& seeds, std::int32_t* out) {
  AssignRow<4>(y, planes, grid, seeds, out);
}

#if REEFMAP_SLIC_HAVE_AVX2
REEFMAP_SLIC_AVX2 void AssignRowAvx2(int y, const SlicPlanes& planes, const SlicGrid& grid,
                                     const std::vector<SeedFeatures>& seeds, std::int32_t* out) {
  AssignRow<8>(y, planes, grid, seeds, out);
}
#endif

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
                   s.has_depth ? s.inv_depth_per_m * scales.inverse_depth : 0.0f,
                   static_cast<std::int32_t>(k)};
  }
  auto* assign_row = AssignRowBaseline;
#if REEFMAP_SLIC_HAVE_AVX2
  if (SlicUseAvx2(options.use_avx2)) assign_row = AssignRowAvx2;
#endif
ParallelFor(0, grid.height, kSlicRowGrain, SlicThreadCount(options), [&](int y) {
    assign_row(y, planes, grid, features,
               assignment->data() + static_cast<std::size_t>(y) * grid.width);
  });
}

}  // namespace reefmap
