// Input conversion and the seed grid of SLIC.

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include <opencv2/core/check.hpp>

#include "reefmap/core/parallelism.h"
#include "reefmap/core/status.h"
#include "reefmap/core/superpixel/internal/slic_steps.h"
#include "slic_lanes.h"

namespace reefmap {

using namespace slic_internal;  // this module's internal headers

namespace {

void CheckImage(const cv::Mat& image, const char* name, int expected_type,
                const PinholeCamera& camera) {
  if (image.empty()) {
    throw InputError(std::string("SlicSuperpixels: ") + name + " image is empty");
  }
  if (image.type() != expected_type) {
    throw InputError(std::string("SlicSuperpixels: ") + name + " image must be " +
                     cv::typeToString(expected_type) + " (got " + cv::typeToString(image.type()) +
                     ")");
  }
  if (image.cols != camera.width || image.rows != camera.height) {
    std::ostringstream msg;
    msg << "SlicSuperpixels: " << name << " image is " << image.cols << "x" << image.rows
        << " (width x height) but the camera is " << camera.width << "x" << camera.height;
    throw InputError(msg.str());
  }
}

int FloorDiv2(int a) { return static_cast<int>(std::floor(a / 2.0)); }

}  // namespace

SlicFeatureScales MakeSlicFeatureScales(const SlicOptions& options) {
  SlicFeatureScales scales;
  scales.spatial = 1.0f / (options.spatial_scale_grid * static_cast<float>(options.grid_size_px));
  scales.intensity = 1.0f / options.intensity_scale;
  scales.inverse_depth = 1.0f / options.inverse_depth_scale_per_m;
  return scales;
}

int SlicThreadCount(const SlicOptions& options) {
  return options.num_threads > 0 ? options.num_threads : MaxThreadsForThisThread();
}

namespace {

// The planes of one row: grey value times scales.intensity and the packed colour (a plain loop,
// which the compiler vectorises), then z-depth and its inverse feature (lane code: a plain loop
// with the division would not vectorise).
template <int W>
REEFMAP_SLIC_INLINE void ConvertRow(const std::uint8_t* __restrict rgb,
                                    const float* __restrict depth, int width,
                                    const float (&grey_weights)[3], float z_min, float z_max,
                                    float inv_scale, float* __restrict grey,
                                    std::uint64_t* __restrict colour, float* __restrict inv_out,
                                    float* __restrict z_out) {
  for (int x = 0; x < width; ++x) {
    const std::uint8_t* c = rgb + 3 * x;
    grey[x] = grey_weights[0] * c[0] + grey_weights[1] * c[1] + grey_weights[2] * c[2];
    colour[x] = c[0] | std::uint64_t{c[1]} << 16 | std::uint64_t{c[2]} << 32;
  }
  using F = typename SlicVec<W>::F;
  const int whole = width - width % W;  // the input row may end at its allocation
  for (int x = 0; x < whole; x += W) {
    const F z = Load<F>(depth + x);
    // The comparisons are false for NaN, so NaN falls to "missing" as do ±inf.
    const typename SlicVec<W>::I valid = (z >= z_min) & (z <= z_max);
    Store(valid ? z : F{}, z_out + x);
    Store(valid ? inv_scale / z : F{}, inv_out + x);
  }
  for (int x = whole; x < width; ++x) {
    const float z = depth[x];
    const bool valid = z >= z_min && z <= z_max;
    z_out[x] = valid ? z : 0.0f;
    inv_out[x] = valid ? inv_scale / z : 0.0f;
  }
}

void ConvertRowBaseline(const std::uint8_t* rgb, const float* depth, int width,
                        const float (&grey_weights)[3], float z_min, float z_max, float inv_scale,
                        float* grey, std::uint64_t* colour, float* inv_out, float* z_out) {
  ConvertRow<4>(rgb, depth, width, grey_weights, z_min, z_max, inv_scale, grey, colour, inv_out,
                z_out);
}

#if REEFMAP_SLIC_HAVE_AVX2
REEFMAP_SLIC_AVX2 void ConvertRowAvx2(const std::uint8_t* rgb, const float* depth, int width,
                                      const float (&grey_weights)[3], float z_min, float z_max,
                                      float inv_scale, float* grey, std::uint64_t* colour,
                                      float* inv_out, float* z_out) {
  ConvertRow<8>(rgb, depth, width, grey_weights, z_min, z_max, inv_scale, grey, colour, inv_out,
                z_out);
}
#endif

// Resizes to n entries plus kSlicPlanePadding zeros.
void ResizePadded(std::size_t n, std::vector<float>* plane) {
  plane->resize(n + kSlicPlanePadding);
  std::fill(plane->begin() + static_cast<std::ptrdiff_t>(n), plane->end(), 0.0f);
}

}  // namespace

void PrepareSlicPlanes(const cv::Mat& rgb, const cv::Mat& depth_m, const PinholeCamera& camera,
                       const SlicOptions& options, SlicPlanes* out) {
  const Status camera_status = camera.Validate();
  if (!camera_status.ok()) {
    throw InputError("SlicSuperpixels: camera." + camera_status.message());
  }
  if (camera.width > 65535 || camera.height > 65535) {
    // SlicMembers stores pixel coordinates as 16-bit.
    throw InputError(
        "SlicSuperpixels: images up to 65535 pixels per side are supported (camera is " +
        std::to_string(camera.width) + "x" + std::to_string(camera.height) + ")");
  }
  CheckImage(rgb, "rgb", CV_8UC3, camera);
  CheckImage(depth_m, "depth_m", CV_32FC1, camera);

  SlicPlanes& planes = *out;
  planes.width = camera.width;
  planes.height = camera.height;
  planes.scales = MakeSlicFeatureScales(options);
  const std::size_t n = static_cast<std::size_t>(planes.width) * planes.height;
  ResizePadded(n, &planes.intensity_feature);
  ResizePadded(n, &planes.inv_depth_feature);
  ResizePadded(n, &planes.depth_m);
  ResizePadded(planes.width, &planes.u_feature);
  for (int x = 0; x < planes.width; ++x) {
    planes.u_feature[x] = static_cast<float>(x) * planes.scales.spatial;
  }
  planes.colour.resize(n + kSlicPlanePadding);
  std::fill(planes.colour.begin() + static_cast<std::ptrdiff_t>(n), planes.colour.end(), 0);
  const float grey_weights[3] = {static_cast<float>(kGreyR) * planes.scales.intensity,
                                 static_cast<float>(kGreyG) * planes.scales.intensity,
                                 static_cast<float>(kGreyB) * planes.scales.intensity};
  const int width = planes.width;
  auto* convert_row = ConvertRowBaseline;
#if REEFMAP_SLIC_HAVE_AVX2
  if (SlicUseAvx2(options.use_avx2)) convert_row = ConvertRowAvx2;
#endif
ParallelFor(0, planes.height, kSlicRowGrain, SlicThreadCount(options), [&](int y) {
    const std::size_t row = static_cast<std::size_t>(y) * width;
    convert_row(rgb.ptr<std::uint8_t>(y), depth_m.ptr<float>(y), width, grey_weights,
                options.min_depth_m, options.max_depth_m, planes.scales.inverse_depth,
                planes.intensity_feature.data() + row, planes.colour.data() + row,
                planes.inv_depth_feature.data() + row, planes.depth_m.data() + row);
  });
}

SlicGrid MakeSlicGrid(int width, int height, int grid_size_px) {
  SlicGrid grid;
  grid.width = width;
  grid.height = height;
  grid.grid_size_px = grid_size_px;
  const int s = grid_size_px;
  grid.cells_x = (width + s - 1) / s;
  grid.cells_y = (height + s - 1) / s;
  // Window of a cell along one axis: pixels p with |p − centre| < S, centre = (first + last) / 2.
  auto make_windows = [s](int cells, int extent, std::vector<int>* first, std::vector<int>* last) {
    first->resize(cells);
    last->resize(cells);
    for (int i = 0; i < cells; ++i) {
      const int twice_centre = i * s + std::min((i + 1) * s, extent) - 1;
      (*first)[i] = std::max(0, FloorDiv2(twice_centre - 2 * s) + 1);
      (*last)[i] = std::min(extent - 1, FloorDiv2(twice_centre + 2 * s + 1) - 1);
    }
  };
  make_windows(grid.cells_x, width, &grid.window_x_first, &grid.window_x_last);
  make_windows(grid.cells_y, height, &grid.window_y_first, &grid.window_y_last);

  // Both window bounds grow with the cell index, so the columns covering x form one range
  // [lo, hi] that only moves right as x grows; a segment ends where the range changes.
  int lo = 0, hi = -1;
  for (int x = 0; x < width; ++x) {
    int new_lo = lo, new_hi = hi;
    while (grid.window_x_last[new_lo] < x) ++new_lo;
    while (new_hi + 1 < grid.cells_x && grid.window_x_first[new_hi + 1] <= x) ++new_hi;
    if (x == 0 || new_lo != lo || new_hi != hi) {
      if (!grid.column_segments.empty()) grid.column_segments.back().x_end = x;
      grid.column_segments.push_back({x, width, new_lo, new_hi - new_lo + 1});
    }
    lo = new_lo;
    hi = new_hi;
  }
  return grid;
}

}  // namespace reefmap
