// Grouping of pixels by seed (for the fit), and the Huber mean depth.

#include <algorithm>
#include <cstring>

#include "reefmap/core/parallelism.h"
#include "reefmap/core/superpixel/slic_steps.h"
#include "slic_member_sums.h"

namespace reefmap {

using namespace slic_internal;  // this module's internal headers

namespace {

// Resizes to n entries plus kSlicPlanePadding zeros.
template <typename T>
void ResizePadded(std::size_t n, std::vector<T>* v) {
  v->resize(n + kSlicPlanePadding);
  std::fill(v->begin() + static_cast<std::ptrdiff_t>(n), v->end(), T{});
}

// Seed k's search window (SlicGrid), which holds every pixel the assignment can give to k.
struct MemberWindow {
  int x_first, x_last, y_first, y_last;

  MemberWindow(int k, const SlicGrid& grid) {
    const int cx = k % grid.cells_x, cy = k / grid.cells_x;
    x_first = grid.window_x_first[cx];
    x_last = grid.window_x_last[cx];
    y_first = grid.window_y_first[cy];
    y_last = grid.window_y_last[cy];
  }
};

// Labels labels[j … j + W − 1]; past `end` (the image's last pixel + 1) they read as −1.
template <int W>
REEFMAP_SLIC_INLINE typename SlicVec<W>::I LoadMemberLabels(const std::int32_t* labels,
                                                            std::size_t j, std::size_t end) {
  using I = typename SlicVec<W>::I;
  if (j + W <= end) return Load<I>(labels + j);
  I v = Splat<I>(-1);
  for (std::size_t l = 0; j + l < end; ++l) v[l] = labels[j + l];
  return v;
}

// Calls visit(row, j, member, has_depth) for every vector of W pixels of seed k's window, row by
// row, left to right; `member` masks the pixels labelled k, `has_depth` those of them with depth.
template <int W, typename Visit>
REEFMAP_SLIC_INLINE void ForEachWindowVector(int k, const MemberWindow& window,
                                             const SlicPlanes& planes, const std::int32_t* labels,
                                             Visit&& visit) {
  using I = typename SlicVec<W>::I;
  using F = typename SlicVec<W>::F;
  const std::size_t end = static_cast<std::size_t>(planes.width) * planes.height;
  const I key = Splat<I>(k);
  for (int y = window.y_first; y <= window.y_last; ++y) {
    const std::size_t row = static_cast<std::size_t>(y) * planes.width;
    for (int x = window.x_first; x <= window.x_last; x += W) {
      const I member =
          LaneMask<W>(window.x_last + 1 - x) & (LoadMemberLabels<W>(labels, row + x, end) == key);
      const I has_depth = member & (Load<F>(planes.depth_m.data() + row + x) > 0.0f);
      visit(y, row, x, member, has_depth);
    }
  }
}

// Members and members with depth of seed k.
template <int W>
REEFMAP_SLIC_INLINE void CountSeedMembers(int k, const SlicPlanes& planes, const SlicGrid& grid,
                                          const std::int32_t* labels, std::int32_t* count,
                                          std::int32_t* valid) {
  using I = typename SlicVec<W>::I;
  I members = {}, with_depth = {};
  ForEachWindowVector<W>(k, MemberWindow(k, grid), planes, labels,
                         [&](int, std::size_t, int, const I& member, const I& has_depth) {
                           members -= member;
                           with_depth -= has_depth;
                         });
  std::int32_t n = 0, v = 0;
  for (int l = 0; l < W; ++l) {
    n += members[l];
    v += with_depth[l];
  }
  *count = n;
  *valid = v;
}

// Where PlaceSeedMembers gathers a seed's members before they are copied to their range: two
// parts (with and without depth) of a window's pixels plus a vector each, so that the
// compaction's unconditional stores never reach another seed's range, which another thread may
// be writing.
struct MemberStaging {
  std::vector<std::uint32_t> valid_xy, missing_xy;
  std::vector<float> valid_z;

  explicit MemberStaging(std::size_t size) : valid_xy(size), missing_xy(size), valid_z(size) {}
};

// Writes seed k's members, row-major, those with depth to xy/depth [first, first + num_valid)
// and the others after them, and sums their colours.
template <int W>
REEFMAP_SLIC_INLINE void PlaceSeedMembers(int k, const SlicPlanes& planes, const SlicGrid& grid,
                                          const std::int32_t* labels, int first, int num_valid,
                                          int count, MemberStaging* staging,
                                          SlicMembers* members) {
  using I = typename SlicVec<W>::I;
  using U = typename SlicVec<W>::U;
  U lane;
  for (int l = 0; l < W; ++l) lane[l] = static_cast<std::uint32_t>(l);
  std::uint32_t* valid_xy = staging->valid_xy.data();
  std::uint32_t* missing_xy = staging->missing_xy.data();
  float* valid_z = staging->valid_z.data();
  int n_valid = 0, n_missing = 0;
  std::uint64_t packed = 0;  // up to 256 colours (SlicPlanes::colour) before a carry
  int packed_count = 0;
  std::int64_t colour[3] = {0, 0, 0};
  auto unpack = [&] {
    colour[0] += packed & 0xffff;
    colour[1] += (packed >> 16) & 0xffff;
    colour[2] += packed >> 32;
    packed = 0;
    packed_count = 0;
  };
  const std::uint64_t* pixel_colour = planes.colour.data();
  ForEachWindowVector<W>(
      k, MemberWindow(k, grid), planes, labels,
      [&](int y, std::size_t row, int x, const I& member, const I& has_depth) {
        std::int32_t is_member[W], is_valid[W];
        Store(member, is_member);
        Store(has_depth, is_valid);
        std::uint64_t any = 0;
        for (int l = 0; l < W; ++l) any |= static_cast<std::uint32_t>(is_member[l]);
        if (any == 0) return;
        std::uint32_t xy[W];
        Store((lane + static_cast<std::uint32_t>(x)) | static_cast<std::uint32_t>(y) << 16, xy);
        const float* z = planes.depth_m.data() + row + x;
        const std::uint64_t* c = pixel_colour + row + x;  // padded, like the planes
        if (packed_count + W > 256) unpack();
        // Branch-free compaction: every lane is stored, the index advances over members only
        // (mask lanes are −1 or 0).
        for (int l = 0; l < W; ++l) {
          valid_xy[n_valid] = xy[l];
          valid_z[n_valid] = z[l];
          n_valid -= is_valid[l];
          missing_xy[n_missing] = xy[l];
          n_missing -= is_member[l] & ~is_valid[l];
          packed += c[l] & static_cast<std::uint64_t>(static_cast<std::int64_t>(is_member[l]));
          packed_count -= is_member[l];
        }
      });
  unpack();
  std::memcpy(members->xy.data() + first, valid_xy, sizeof(std::uint32_t) * num_valid);
  std::memcpy(members->depth_m.data() + first, valid_z, sizeof(float) * num_valid);
  std::memcpy(members->xy.data() + first + num_valid, missing_xy,
              sizeof(std::uint32_t) * (count - num_valid));
  std::fill_n(members->depth_m.data() + first + num_valid, count - num_valid, 0.0f);
  std::int64_t* sum = members->colour_sum.data() + 3 * static_cast<std::size_t>(k);
  for (int c = 0; c < 3; ++c) sum[c] = colour[c];
}

void CountSeedMembersBaseline(int k, const SlicPlanes& planes, const SlicGrid& grid,
                              const std::int32_t* labels, std::int32_t* count,
                              std::int32_t* valid) {
  CountSeedMembers<4>(k, planes, grid, labels, count, valid);
}

void PlaceSeedMembersBaseline(int k, const SlicPlanes& planes, const SlicGrid& grid,
                              const std::int32_t* labels, int first, int num_valid, int count,
                              MemberStaging* staging, SlicMembers* members) {
  PlaceSeedMembers<4>(k, planes, grid, labels, first, num_valid, count, staging, members);
}

#if REEFMAP_SLIC_HAVE_AVX2
REEFMAP_SLIC_AVX2 void CountSeedMembersAvx2(int k, const SlicPlanes& planes, const SlicGrid& grid,
                                            const std::int32_t* labels, std::int32_t* count,
                                            std::int32_t* valid) {
  CountSeedMembers<8>(k, planes, grid, labels, count, valid);
}

REEFMAP_SLIC_AVX2 void PlaceSeedMembersAvx2(int k, const SlicPlanes& planes, const SlicGrid& grid,
                                            const std::int32_t* labels, int first, int num_valid,
                                            int count, MemberStaging* staging,
                                            SlicMembers* members) {
  PlaceSeedMembers<8>(k, planes, grid, labels, first, num_valid, count, staging, members);
}
#endif

}  // namespace

void GroupSlicMembers(const SlicPlanes& planes, const SlicGrid& grid,
                      const std::vector<std::int32_t>& assignment, const SlicOptions& options,
                      SlicMembers* out) {
  // Per seed, from its window (where all its pixels lie): count, then, once the ranges are
  // known, place. Each seed writes only its own range, so seeds run in parallel, and nothing is
  // scattered over the whole image.
  SlicMembers& members = *out;
  const int num_seeds = grid.num_cells();
  auto* count_members = CountSeedMembersBaseline;
  auto* place_members = PlaceSeedMembersBaseline;
#if REEFMAP_SLIC_HAVE_AVX2
  if (SlicUseAvx2(options.use_avx2)) {
    count_members = CountSeedMembersAvx2;
    place_members = PlaceSeedMembersAvx2;
  }
#endif
  const std::int32_t* labels = assignment.data();
  members.offsets.resize(num_seeds + 1);
  members.num_valid.resize(num_seeds);
  members.colour_sum.resize(3 * static_cast<std::size_t>(num_seeds));
  const int threads = SlicThreadCount(options);
  ParallelFor(0, num_seeds, kSlicSeedGrain, threads, [&](int k) {
    count_members(k, planes, grid, labels, &members.offsets[k + 1], &members.num_valid[k]);
  });
  members.offsets[0] = 0;
  for (int k = 0; k < num_seeds; ++k) members.offsets[k + 1] += members.offsets[k];
  ResizePadded(assignment.size(), &members.xy);
  ResizePadded(assignment.size(), &members.depth_m);
  // A window spans 2S × 2S pixels at most.
  const std::size_t staging_size = 4 * static_cast<std::size_t>(grid.grid_size_px) *
                                       grid.grid_size_px + kSlicLanes;
  ParallelForChunks(0, num_seeds, kSlicSeedGrain, threads, [&](int first, int last) {
    MemberStaging staging(staging_size);
    for (int k = first; k < last; ++k) {
      place_members(k, planes, grid, labels, members.offsets[k], members.num_valid[k],
                    members.offsets[k + 1] - members.offsets[k], &staging, &members);
    }
  });
}

float HuberMeanDepth(const float* depths, int n, double start_m, const SlicOptions& options) {
  if (n <= 0) return static_cast<float>(start_m);
  // The lane loops read whole blocks: work on a padded copy.
  std::vector<float> padded(depths, depths + n);
  padded.resize(n + kSlicLanes, 0.0f);
  return static_cast<float>(HuberMean(ContiguousDepths<4>{padded.data(), n}, n,
                                      SumDepths<4>(padded.data(), n), start_m,
                                      options.depth_huber_m, options.robust_iterations));
}

}  // namespace reefmap
