// Grouping of pixels by seed (for the fit), and the Huber mean depth.

#include <algorithm>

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

// Calls visit(p, x, y) for every pixel p = y·width + x in a fixed order: four bands of rows side
// by side, one pixel of each in turn, then the rows left over. Consecutive pixels mostly belong
// to the same seed, so a single pass is a chain of dependent counter updates (each reads what
// the last one wrote); four bands keep four independent chains in flight.
template <typename Visit>
void ForEachPixelInBands(int width, int height, Visit&& visit) {
  constexpr int kBands = 4;
  const int band_rows = height / kBands;
  const std::size_t band_pixels = static_cast<std::size_t>(band_rows) * width;
  for (int i = 0; i < band_rows; ++i) {
    const std::size_t row = static_cast<std::size_t>(i) * width;
    for (int x = 0; x < width; ++x) {
      for (int b = 0; b < kBands; ++b) visit(row + b * band_pixels + x, x, i + b * band_rows);
    }
  }
  for (int y = kBands * band_rows; y < height; ++y) {
    for (int x = 0; x < width; ++x) visit(static_cast<std::size_t>(y) * width + x, x, y);
  }
}

// members->offsets from the member counts, and members->colour_sum. The counting pass reads every
// pixel in order anyway, so it also sums the colours: up to 256 pixels of a seed in one packed
// word (SlicPlanes::colour), moved into the channel sums when full.
void CountMembersAndSumColours(const SlicPlanes& planes, const SlicGrid& grid,
                               const std::vector<std::int32_t>& assignment, SlicMembers* members) {
  const int num_seeds = grid.num_cells();
  members->offsets.assign(num_seeds + 1, 0);
  members->colour_sum.assign(3 * static_cast<std::size_t>(num_seeds), 0);
  std::int32_t* count = members->offsets.data() + 1;
  std::vector<std::uint64_t> packed(num_seeds, 0);
  auto unpack = [&](int k) {
    std::int64_t* sum = members->colour_sum.data() + 3 * static_cast<std::size_t>(k);
    sum[0] += packed[k] & 0xffff;
    sum[1] += (packed[k] >> 16) & 0xffff;
    sum[2] += packed[k] >> 32;
    packed[k] = 0;
  };
  const std::int32_t* labels = assignment.data();
  const std::uint64_t* colour = planes.colour.data();
  ForEachPixelInBands(grid.width, grid.height, [&](std::size_t p, int, int) {
    const std::int32_t k = labels[p];
    packed[k] += colour[p];
    if ((++count[k] & 255) == 0) unpack(k);
  });
  for (int k = 0; k < num_seeds; ++k) {
    unpack(k);
    members->offsets[k + 1] += members->offsets[k];
  }
}

}  // namespace

void GroupSlicMembers(const SlicPlanes& planes, const SlicGrid& grid,
                      const std::vector<std::int32_t>& assignment, SlicMembers* out) {
  // Counting sort: one pass to count, one to place. A seed's members with depth fill its range
  // from the front, those without from the back, so the depth statistics read one contiguous run.
  SlicMembers& members = *out;
  CountMembersAndSumColours(planes, grid, assignment, &members);
  // Two arrays only: the placement writes to one spot per seed and array, and these streams,
  // not the arithmetic, bound its speed.
  const int num_seeds = grid.num_cells();
  ResizePadded(assignment.size(), &members.xy);
  ResizePadded(assignment.size(), &members.depth_m);
  std::vector<std::int32_t>& front = members.num_valid;
  front.assign(members.offsets.begin(), members.offsets.end() - 1);
  std::vector<std::int32_t> back(members.offsets.begin() + 1, members.offsets.end());
  const std::int32_t* labels = assignment.data();
  const float* depth = planes.depth_m.data();
  ForEachPixelInBands(grid.width, grid.height, [&](std::size_t p, int x, int y) {
    const std::int32_t k = labels[p];
    const float z = depth[p];
    const std::int32_t slot = z > 0.0f ? front[k]++ : --back[k];
    members.xy[slot] = static_cast<std::uint32_t>(x) | static_cast<std::uint32_t>(y) << 16;
    members.depth_m[slot] = z;
  });
  for (int k = 0; k < num_seeds; ++k) front[k] -= members.offsets[k];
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
