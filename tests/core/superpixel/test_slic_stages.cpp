// The initial seeds, the Huber mean depth and the member grouping against simple references.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>
#include <utility>
#include <vector>

#include "reefmap/core/superpixel/internal/slic_steps.h"
#include "slic_reference.h"
#include "synthetic_views.h"

namespace reefmap {
namespace {

using testing::ReferenceHuberMean;
using testing::SmallCamera;

// Depth that takes every path of the initial seeds: fully valid on the left (nine valid depths
// around a seed, with noise and outliers), sparse in the middle (a few), and on the right valid
// only at each cell's corner pixel, so that the 3×3 neighbourhood of the seed has none and the
// whole cell is used; the bottom rows have no depth at all.
cv::Mat PatchyDepth(const PinholeCamera& camera, int s) {
  cv::Mat depth =
      testing::RenderPlaneDepth(camera, Eigen::Vector3d(0.2, -0.3, -1).normalized(), -1.6);
  testing::AddDepthNoise(&depth, 0.01, 0.1, 0.3, 77);
  for (int y = 0; y < camera.height; ++y) {
    for (int x = 0; x < camera.width; ++x) {
      const bool middle = x >= camera.width / 3 && x < 2 * camera.width / 3;
      const bool right = x >= 2 * camera.width / 3;
      if ((middle && (x + 2 * y) % 5 != 0) || (right && (x % s != 0 || y % s != 0)) ||
          y >= camera.height - s) {
        depth.at<float>(y, x) = 0.0f;
      }
    }
  }
  return depth;
}

float ClampedAt(const std::vector<float>& plane, int width, int height, int x, int y) {
  return plane[std::clamp(y, 0, height - 1) * width + std::clamp(x, 0, width - 1)];
}

// The initial seed of cell k as slic_steps.h describes it.
SlicSeed ReferenceInitSeed(int k, const SlicPlanes& planes, int s, const SlicOptions& options) {
  const int w = planes.width, h = planes.height;
  const int cells_x = (w + s - 1) / s;
  const int x_first = (k % cells_x) * s, y_first = (k / cells_x) * s;
  const int x_last = std::min(x_first + s, w) - 1, y_last = std::min(y_first + s, h) - 1;
  auto gradient = [&](int x, int y) {
    const auto& f = planes.intensity_feature;
    const float gx = ClampedAt(f, w, h, x + 1, y) - ClampedAt(f, w, h, x - 1, y);
    const float gy = ClampedAt(f, w, h, x, y + 1) - ClampedAt(f, w, h, x, y - 1);
    return gx * gx + gy * gy;
  };
  const int cx = (x_first + x_last + 1) / 2, cy = (y_first + y_last + 1) / 2;
  int bx = cx, by = cy;
  for (int y = std::max(cy - 1, y_first); y <= std::min(cy + 1, y_last); ++y) {
    for (int x = std::max(cx - 1, x_first); x <= std::min(cx + 1, x_last); ++x) {
      if (gradient(x, y) < gradient(bx, by)) {
        bx = x;
        by = y;
      }
    }
  }
  SlicSeed seed;
  seed.u_px = static_cast<float>(bx);
  seed.v_px = static_cast<float>(by);
  seed.intensity = planes.intensity_feature[by * w + bx] / planes.scales.intensity;
  auto valid_depths = [&](int x0, int x1, int y0, int y1) {
    std::vector<float> depths;
    for (int y = std::max(y0, 0); y <= std::min(y1, h - 1); ++y) {
      for (int x = std::max(x0, 0); x <= std::min(x1, w - 1); ++x) {
        if (planes.depth_m[y * w + x] > 0.0f) depths.push_back(planes.depth_m[y * w + x]);
      }
    }
    return depths;
  };
  std::vector<float> depths = valid_depths(bx - 1, bx + 1, by - 1, by + 1);
  if (depths.empty()) depths = valid_depths(x_first, x_last, y_first, y_last);
  seed.has_depth = !depths.empty();
  if (!seed.has_depth) return seed;
  std::vector<float> sorted = depths;
  std::sort(sorted.begin(), sorted.end());
  seed.depth_m = static_cast<float>(ReferenceHuberMean(depths, sorted[sorted.size() / 2], options));
  seed.inv_depth_per_m = 1.0f / seed.depth_m;
  return seed;
}

TEST(SlicInitSeeds, MatchTheReferenceOnEveryDepthPath) {
  for (const int s : {8, 5}) {
    SCOPED_TRACE("S=" + std::to_string(s));
    const PinholeCamera camera = SmallCamera(101, 77, 100.0);
    const cv::Mat rgb = testing::RandomTexture(camera.width, camera.height, 12);
    const cv::Mat depth = PatchyDepth(camera, s);
    SlicOptions options;
    options.grid_size_px = s;
    SlicPlanes planes;
    PrepareSlicPlanes(rgb, depth, camera, options, &planes);
    const SlicGrid grid = MakeSlicGrid(planes.width, planes.height, s);
    const std::vector<SlicSeed> seeds = InitSlicSeeds(planes, grid, options);
    ASSERT_EQ(static_cast<int>(seeds.size()), grid.num_cells());
    int with_depth = 0;
    for (int k = 0; k < grid.num_cells(); ++k) {
      SCOPED_TRACE("seed " + std::to_string(k));
      const SlicSeed expected = ReferenceInitSeed(k, planes, s, options);
      EXPECT_EQ(seeds[k].u_px, expected.u_px);
      EXPECT_EQ(seeds[k].v_px, expected.v_px);
      EXPECT_FLOAT_EQ(seeds[k].intensity, expected.intensity);
      ASSERT_EQ(seeds[k].has_depth, expected.has_depth);
      if (!expected.has_depth) continue;
      ++with_depth;
      EXPECT_NEAR(seeds[k].depth_m, expected.depth_m, 1e-6);
      EXPECT_FLOAT_EQ(seeds[k].inv_depth_per_m, 1.0f / seeds[k].depth_m);
    }
    EXPECT_GT(with_depth, grid.num_cells() / 2);
    EXPECT_LT(with_depth, grid.num_cells());
  }
}

TEST(SlicHuberDepth, MatchesTheReferenceWithAndWithoutOutliers) {
  // Sizes around the 8-wide blocks and past the 256-value float blocks; clusters within the
  // Huber threshold (the shortcut path), with outliers, and starts near and far from the mean.
  std::mt19937_64 rng(3);
  std::normal_distribution<float> tight(0.0f, 0.005f);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  const SlicOptions options;
  int outlier_cases = 0;
  for (const int n : {1, 2, 7, 8, 9, 16, 23, 64, 255, 256, 257, 300, 600}) {
    for (const float outlier_fraction : {0.0f, 0.2f}) {
      for (const double start_offset : {0.0, 0.04, 0.6}) {
        std::vector<float> depths(n);
        for (float& z : depths) {
          z = 2.0f + tight(rng) + (unit(rng) < outlier_fraction ? 0.5f : 0.0f);
        }
        const double start = 2.0 + start_offset;
        const double expected = ReferenceHuberMean(depths, start, options);
        SCOPED_TRACE("n=" + std::to_string(n) + " outliers=" + std::to_string(outlier_fraction) +
                     " start=" + std::to_string(start));
        EXPECT_NEAR(HuberMeanDepth(depths.data(), n, start, options), expected, 2e-6);
        outlier_cases += std::abs(expected - testing::PlainMean(depths)) > 1e-3;
      }
    }
  }
  EXPECT_GT(outlier_cases, 10) << "the outliers must move the plain mean";
}

TEST(SlicGroupMembers, EveryPixelOnceDepthFirstAndColourSums) {
  const PinholeCamera camera = SmallCamera(101, 77, 100.0);
  const cv::Mat rgb = testing::RandomTexture(camera.width, camera.height, 4);
  const cv::Mat depth = PatchyDepth(camera, 8);
  const SlicOptions options;
  SlicPlanes planes;
  PrepareSlicPlanes(rgb, depth, camera, options, &planes);
  const SlicGrid grid = MakeSlicGrid(planes.width, planes.height, options.grid_size_px);
  std::vector<std::int32_t> assignment;
  AssignSlicPixels(planes, grid, InitSlicSeeds(planes, grid, options), options, &assignment);
  SlicMembers members;
  GroupSlicMembers(planes, grid, assignment, options, &members);
  ASSERT_EQ(static_cast<int>(members.offsets.size()), grid.num_cells() + 1);
  EXPECT_EQ(members.offsets.front(), 0);
  EXPECT_EQ(members.offsets.back(), camera.width * camera.height);
  int mixed = 0;
  for (int k = 0; k < grid.num_cells(); ++k) {
    SCOPED_TRACE("seed " + std::to_string(k));
    std::set<std::pair<int, int>> expected;
    std::int64_t colour[3] = {0, 0, 0};
    int with_depth = 0;
    for (int p = 0; p < camera.width * camera.height; ++p) {
      if (assignment[p] != k) continue;
      expected.insert({p % camera.width, p / camera.width});
      const cv::Vec3b c = rgb.at<cv::Vec3b>(p / camera.width, p % camera.width);
      for (int ch = 0; ch < 3; ++ch) colour[ch] += c[ch];
      with_depth += planes.depth_m[p] > 0.0f;
    }
    const int first = members.offsets[k], count = members.offsets[k + 1] - first;
    ASSERT_EQ(count, static_cast<int>(expected.size()));
    ASSERT_EQ(members.num_valid[k], with_depth);
    mixed += with_depth > 0 && with_depth < count;
    std::set<std::pair<int, int>> actual;
    for (int i = first; i < first + count; ++i) {
      const int x = members.xy[i] & 0xffff, y = members.xy[i] >> 16;
      actual.insert({x, y});
      const float z = planes.depth_m[y * camera.width + x];
      EXPECT_EQ(members.depth_m[i], z);
      EXPECT_EQ(z > 0.0f, i < first + with_depth) << "members with depth come first";
    }
    EXPECT_EQ(actual, expected);
    for (int ch = 0; ch < 3; ++ch) EXPECT_EQ(members.colour_sum[3 * k + ch], colour[ch]);
  }
  EXPECT_GT(mixed, 5) << "some superpixels must mix pixels with and without depth";
}

// Stripes of rows are grouped in parallel; the members, their order included, must not depend on
// the thread count. The image is tall enough for several stripes.
TEST(SlicGroupMembers, AnyThreadCountGivesTheSameMembersInTheSameOrder) {
  const PinholeCamera camera = SmallCamera(150, 301, 120.0);
  const cv::Mat rgb = testing::RandomTexture(camera.width, camera.height, 9);
  const cv::Mat depth = PatchyDepth(camera, 8);
  SlicOptions options;
  options.num_threads = 1;
  SlicPlanes planes;
  PrepareSlicPlanes(rgb, depth, camera, options, &planes);
  const SlicGrid grid = MakeSlicGrid(planes.width, planes.height, options.grid_size_px);
  std::vector<std::int32_t> assignment;
  AssignSlicPixels(planes, grid, InitSlicSeeds(planes, grid, options), options, &assignment);
  SlicMembers single;
  GroupSlicMembers(planes, grid, assignment, options, &single);
  for (const int threads : {2, 3, 0}) {
    SCOPED_TRACE("threads " + std::to_string(threads));
    options.num_threads = threads;
    SlicMembers members;
    GroupSlicMembers(planes, grid, assignment, options, &members);
    EXPECT_EQ(members.offsets, single.offsets);
    EXPECT_EQ(members.num_valid, single.num_valid);
    EXPECT_EQ(members.xy, single.xy);
    EXPECT_EQ(members.depth_m, single.depth_m);
    EXPECT_EQ(members.colour_sum, single.colour_sum);
  }
}

}  // namespace
}  // namespace reefmap
