// Grouping of pixels by seed (for the fit), and the Huber mean depth.

#include <algorithm>

#include "reefmap/core/parallelism.h"
#include "reefmap/core/superpixel/internal/slic_steps.h"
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

// Calls visit(p, x, y) for every pixel p = y·width + x of rows [y_begin, y_end) in a fixed order:
// four bands of those rows side by side, one pixel of each in turn, then the rows left over.
// Consecutive pixels mostly belong to the same seed, so a single pass is a chain of dependent
// counter updates (each reads what the last one wrote); four bands keep four independent chains
// in flight.
template <typename Visit>
void ForEachPixelInBands(int width, int y_begin, int y_end, Visit&& visit) {
  constexpr int kBands = 4;
  const int band_rows = (y_end - y_begin) / kBands;
  const std::size_t band_pixels = static_cast<std::size_t>(band_rows) * width;
  for (int i = 0; i < band_rows; ++i) {
    const int y = y_begin + i;
    const std::size_t row = static_cast<std::size_t>(y) * width;
    for (int x = 0; x < width; ++x) {
      for (int b = 0; b < kBands; ++b) visit(row + b * band_pixels + x, x, y + b * band_rows);
    }
  }
  for (int y = y_begin + kBands * band_rows; y < y_end; ++y) {
    for (int x = 0; x < width; ++x) visit(static_cast<std::size_t>(y) * width + x, x, y);
  }
}

// The image is grouped in stripes of rows, a fixed number for a given height (never the thread
// count), so that the member order is the same on any number of threads.
constexpr int kStripeRows = 64;

}  // namespace

void GroupSlicMembers(const SlicPlanes& planes, const SlicGrid& grid,
                      const std::vector<std::int32_t>& assignment, const SlicOptions& options,
                      SlicMembers* out) {
  // Counting sort, stripe by stripe: one pass counts each stripe's members of every seed (and
  // sums their colours), then every stripe places its members into its own part of each seed's
  // range. A seed's members with depth fill its range from the front, those without from the
  // back, stripe after stripe, so the depth statistics read one contiguous run. Stripes run in
  // parallel; their writes never overlap.
  SlicMembers& members = *out;
  const int num_seeds = grid.num_cells();
  const int width = grid.width;
  const int stripes = std::max(1, (grid.height + kStripeRows - 1) / kStripeRows);
  const std::size_t seeds = static_cast<std::size_t>(num_seeds);
  std::vector<std::int32_t>& count = members.stripe_count;  // [stripe][seed]
  std::vector<std::int32_t>& valid = members.stripe_valid;  // [stripe][seed]
  std::vector<std::int64_t>& colour = members.stripe_colour;  // [stripe][seed][channel]
  count.assign(stripes * seeds, 0);
  valid.assign(stripes * seeds, 0);
  colour.assign(3 * stripes * seeds, 0);
  const std::int32_t* labels = assignment.data();
  const float* depth = planes.depth_m.data();
  const std::uint64_t* pixel_colour = planes.colour.data();
  const int threads = SlicThreadCount(options);
  auto stripe_rows = [&](int s, int* y_begin, int* y_end) {
    *y_begin = s * kStripeRows;
    *y_end = std::min(grid.height, *y_begin + kStripeRows);
  };

  ParallelFor(0, stripes, 1, threads, [&](int s) {
    std::int32_t* n = count.data() + s * seeds;
    std::int32_t* n_valid = valid.data() + s * seeds;
    std::int64_t* sum = colour.data() + 3 * s * seeds;
    // Up to 256 colours of a seed in one packed word (SlicPlanes::colour), moved into the channel
    // sums when full.
    std::vector<std::uint64_t> packed(seeds, 0);
    auto unpack = [&](std::int32_t k) {
      std::int64_t* c = sum + 3 * static_cast<std::size_t>(k);
      c[0] += packed[k] & 0xffff;
      c[1] += (packed[k] >> 16) & 0xffff;
      c[2] += packed[k] >> 32;
      packed[k] = 0;
    };
    int y_begin, y_end;
    stripe_rows(s, &y_begin, &y_end);
    ForEachPixelInBands(width, y_begin, y_end, [&](std::size_t p, int, int) {
      const std::int32_t k = labels[p];
      packed[k] += pixel_colour[p];
      n_valid[k] += depth[p] > 0.0f;
      if ((++n[k] & 255) == 0) unpack(k);
    });
    for (int k = 0; k < num_seeds; ++k) {
      if (packed[k] != 0) unpack(k);
    }
  });

  // Seed ranges, and every stripe's first slot for its members with and without depth (stored
  // over its counts).
  members.offsets.resize(seeds + 1);
  members.num_valid.resize(seeds);
  members.colour_sum.assign(3 * seeds, 0);
  members.offsets[0] = 0;
  for (std::size_t k = 0; k < seeds; ++k) {
    std::int32_t total = 0, total_valid = 0;
    for (int s = 0; s < stripes; ++s) {
      total += count[s * seeds + k];
      total_valid += valid[s * seeds + k];
      for (int c = 0; c < 3; ++c) members.colour_sum[3 * k + c] += colour[3 * (s * seeds + k) + c];
    }
    members.offsets[k + 1] = members.offsets[k] + total;
    members.num_valid[k] = total_valid;
    std::int32_t front = members.offsets[k], back = members.offsets[k + 1];
    for (int s = 0; s < stripes; ++s) {
      const std::int32_t stripe_valid = valid[s * seeds + k];
      const std::int32_t stripe_missing = count[s * seeds + k] - stripe_valid;
      valid[s * seeds + k] = front;  // the stripe's next slot with depth
      count[s * seeds + k] = back;   // one past the stripe's next slot without depth
      front += stripe_valid;
      back -= stripe_missing;
    }
  }
  ResizePadded(assignment.size(), &members.xy);
  ResizePadded(assignment.size(), &members.depth_m);

  // Two arrays only: the placement writes to one spot per seed and array, and these streams,
  // not the arithmetic, bound its speed.
  ParallelFor(0, stripes, 1, threads, [&](int s) {
    std::int32_t* front = valid.data() + s * seeds;
    std::int32_t* back = count.data() + s * seeds;
    int y_begin, y_end;
    stripe_rows(s, &y_begin, &y_end);
    ForEachPixelInBands(width, y_begin, y_end, [&](std::size_t p, int x, int y) {
      const std::int32_t k = labels[p];
      const float z = depth[p];
      const std::int32_t slot = z > 0.0f ? front[k]++ : --back[k];
      members.xy[slot] = static_cast<std::uint32_t>(x) | static_cast<std::uint32_t>(y) << 16;
      members.depth_m[slot] = z;
    });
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
