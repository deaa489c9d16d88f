#pragma once
// The stages of SlicSuperpixels::Compute, exposed so that tests can check each one against a
// reference implementation and benchmarks can time each one. Internal: not part of the library
// API, and not installed (`cmake --install` leaves every internal/ folder out). Compute runs:
//   PrepareSlicPlanes(...); grid = MakeSlicGrid(...); seeds = InitSlicSeeds(...);
//   (num_iterations − 1) × (AssignSlicPixels → UpdateSlicSeeds) → AssignSlicPixels →
//   GroupSlicMembers → FitSuperpixels.
// Every stage is deterministic and gives identical results for any thread count and for every
// instruction set the hot loops are compiled for (slic_lanes.h: no fused multiply-add, fixed
// summation order).

#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "reefmap/core/geometry/pinhole_camera.h"
#include "reefmap/core/superpixel/slic_options.h"
#include "reefmap/core/superpixel/superpixel.h"

namespace reefmap {

// Multipliers that turn (u, v), grey value and inverse depth into features whose squared
// differences sum to D: 1/(spatial_scale_grid·S), 1/intensity_scale, 1/inverse_depth_scale_per_m.
struct SlicFeatureScales {
  float spatial = 0.0f;
  float intensity = 0.0f;
  float inverse_depth = 0.0f;
};
SlicFeatureScales MakeSlicFeatureScales(const SlicOptions& options);

// Per-pixel input planes, row-major, width × height, with the features precomputed so that the
// assignment loop is a few float operations per candidate. Every plane has kSlicPlanePadding
// extra zero entries at its end, so that fixed-width loops may read a little past the last pixel.
inline constexpr int kSlicPlanePadding = 16;
// Grey value of a pixel: kGreyR·R + kGreyG·G + kGreyB·B (ITU-R BT.601 luma weights).
inline constexpr double kGreyR = 0.299, kGreyG = 0.587, kGreyB = 0.114;

struct SlicPlanes {
  int width = 0;
  int height = 0;
  SlicFeatureScales scales;
  std::vector<float> intensity_feature;  // (kGreyR·R + kGreyG·G + kGreyB·B) · scales.intensity
  std::vector<float> inv_depth_feature;  // (1 / depth_m) · scales.inverse_depth, 0 where missing
  std::vector<float> depth_m;            // z-depth, 0 where missing (see SlicOptions::min_depth_m)
  std::vector<float> u_feature;          // per column x: x · scales.spatial
  // R | G << 16 | B << 32 per pixel: one 64-bit addition adds all three channels, and 257
  // pixels (257 · 255 < 2^16) add without carrying into the next channel. Padded like the
  // planes.
  std::vector<std::uint64_t> colour;
};

// The seed grid: cell (cx, cy) covers pixels [cx·S, min((cx+1)·S, W)) × [cy·S, …). Seed
// k = cy·cells_x + cx may take pixels whose distance to the cell's centre is below S in both u
// and v (its 2S×2S search window); the windows are fixed to the grid so seeds cannot drift away.
struct SlicGrid {
  // Maximal run of pixel columns [x_begin, x_end) whose candidate cell columns are the same:
  // cx_first … cx_first + cx_count − 1.
  struct ColumnSegment {
    int x_begin = 0, x_end = 0;
    int cx_first = 0, cx_count = 0;
  };

  int width = 0;
  int height = 0;
  int grid_size_px = 0;
  int cells_x = 0;
  int cells_y = 0;
  std::vector<int> window_x_first, window_x_last;  // per cell column, inclusive pixel columns
  std::vector<int> window_y_first, window_y_last;  // per cell row, inclusive pixel rows
  std::vector<ColumnSegment> column_segments;      // left to right, covering [0, width)

  int num_cells() const { return cells_x * cells_y; }
};

// Cluster centre in (u, v, intensity, inverse depth).
struct SlicSeed {
  float u_px = 0.0f;
  float v_px = 0.0f;
  float intensity = 0.0f;        // grey value, [0, 255]
  float depth_m = 0.0f;          // robust (Huber) mean of member depths, 0 when none had depth
  float inv_depth_per_m = 0.0f;  // 1 / depth_m, 0 when none had depth
  bool has_depth = false;
};

// Member pixels of every seed, grouped by seed (counting sort), with their depth. Seed k owns
// [offsets[k], offsets[k+1]): first its num_valid[k] members with valid depth, then those without;
// the order within each part is fixed (the same for every run and thread count) but not
// row-major. Every array has kSlicPlanePadding extra entries at its end.
struct SlicMembers {
  std::vector<std::int32_t> offsets;     // num_seeds + 1 entries
  std::vector<std::int32_t> num_valid;   // per seed
  std::vector<std::uint32_t> xy;         // pixel coordinates x | y << 16
  std::vector<float> depth_m;            // SlicPlanes::depth_m of the pixel (0 = missing)
  std::vector<std::int64_t> colour_sum;  // per seed Σ R, Σ G, Σ B of all members (3 entries)
  // Scratch of GroupSlicMembers (per stripe of rows and seed), kept to reuse its buffers.
  std::vector<std::int32_t> stripe_count, stripe_valid;
  std::vector<std::int64_t> stripe_colour;
};

// Converts and validates the input into `planes`, reusing its buffers (fresh pages cost more
// than the conversion itself). Throws InputError naming the image and both sizes when rgb or
// depth_m does not match camera.width × camera.height or has the wrong type.
void PrepareSlicPlanes(const cv::Mat& rgb, const cv::Mat& depth_m, const PinholeCamera& camera,
                       const SlicOptions& options, SlicPlanes* planes);

SlicGrid MakeSlicGrid(int width, int height, int grid_size_px);

// One seed per grid cell, at the pixel of lowest intensity gradient in the 3×3 neighbourhood of
// the cell centre (SLIC, thesis §4.3), with that pixel's intensity and the Huber mean of the valid
// depths around it (or, when there are none, in the cell). Fills `seeds`, reusing its buffer.
void InitSlicSeeds(const SlicPlanes& planes, const SlicGrid& grid, const SlicOptions& options,
                   std::vector<SlicSeed>* seeds);
std::vector<SlicSeed> InitSlicSeeds(const SlicPlanes& planes, const SlicGrid& grid,
                                    const SlicOptions& options);

// Assigns every pixel to the candidate seed (those whose window covers it) with the smallest
//   D = ((du² + dv²) + dI²) + (pixel has depth ? dz² : 0)
// evaluated in float in this order on feature differences (SlicPlanes; seed features are its
// values times the same scales, a seed without depth has inverse-depth feature 0). Ties go to the
// lowest seed index.
void AssignSlicPixels(const SlicPlanes& planes, const SlicGrid& grid,
                      const std::vector<SlicSeed>& seeds, const SlicOptions& options,
                      std::vector<std::int32_t>* assignment);

// Fills `members` from `assignment`, reusing its buffers, on SlicThreadCount(options) threads.
void GroupSlicMembers(const SlicPlanes& planes, const SlicGrid& grid,
                      const std::vector<std::int32_t>& assignment, const SlicOptions& options,
                      SlicMembers* members);

// Moves every seed to the mean position and intensity of its member pixels (those `assignment`
// gives to it) and sets its depth to the Huber mean of the members' valid depths
// (HuberMeanDepth, warm-started from the seed's depth). Seeds without members keep their values.
void UpdateSlicSeeds(const SlicPlanes& planes, const SlicGrid& grid,
                     const std::vector<std::int32_t>& assignment, const SlicOptions& options,
                     std::vector<SlicSeed>* seeds);

// Huber mean of depths[0..n): robust_iterations IRLS steps with weight
// min(1, depth_huber_m / |z − m|), starting from `start_m` (callers pass the previous estimate,
// or the plain mean when none).
float HuberMeanDepth(const float* depths, int n, double start_m, const SlicOptions& options);

// Per-seed statistics and the robust plane fit; one Superpixel per grid cell, in seed order.
//  - mean_depth_m: HuberMeanDepth of the valid member depths, warm-started from the seed.
//  - Plane: inverse depth as an affine function of the pixel, 1/z = a·u + b·v + c (exact for a
//    plane, and free of the degenerate "plane along the rays" solutions of a 3-D point fit),
//    Huber IRLS on the inverse-depth residual with threshold τ(z)/z² (τ(z) = plane_inlier_base_m +
//    plane_inlier_quadratic_per_m·z²): a first round weighted by the distance to the mean depth,
//    robust_iterations re-weighted rounds, then a least-squares refit on the inliers.
//  - inlier_ratio: valid members within τ(z) of the plane (point-to-plane distance).
//  - n_C faces the camera; p_C is where the ray through centre_px meets the plane; view_cos is
//    the cosine between that ray and −n_C.
//  - radius_m: largest distance from p_C to a member pixel's ray meeting the plane: Wang et al.'s
//    pixel extent × depth / (f · view_cos), measured on the plane instead of approximated; rays
//    meeting the plane at a cosine below min_view_cos are skipped as ill-conditioned.
//  - valid: enough valid depth, inlier ratio, view cosine, finite geometry (see SlicOptions).
// Fills `superpixels`, reusing its buffer.
void FitSuperpixels(const SlicMembers& members, const std::vector<SlicSeed>& seeds,
                    const PinholeCamera& camera, const SlicOptions& options,
                    std::vector<Superpixel>* superpixels);
std::vector<Superpixel> FitSuperpixels(const SlicMembers& members,
                                       const std::vector<SlicSeed>& seeds,
                                       const PinholeCamera& camera, const SlicOptions& options);

// Threads a parallel loop of this module uses for `options` (core/parallelism.h).
int SlicThreadCount(const SlicOptions& options);

}  // namespace reefmap
