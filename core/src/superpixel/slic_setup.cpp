// Input conversion, the seed grid and the initial seeds of SLIC.

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include <opencv2/core/check.hpp>

#include "reefmap/core/status.h"
#include "reefmap/core/superpixel/slic_steps.h"

namespace reefmap {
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
  return options.num_threads > 0 ? options.num_threads : std::max(1, omp_get_max_threads());
}

void PrepareSlicPlanes(const cv::Mat& rgb, const cv::Mat& depth_m, const PinholeCamera& camera,
                       const SlicOptions& options, SlicPlanes* out) {
  const Status camera_status = camera.Validate();
  if (!camera_status.ok()) {
    throw InputError("SlicSuperpixels: camera." + camera_status.message());
  }
  if (camera.width > 65535 || camera.height > 65535) {
    // SlicMembers stores pixel coordinates as 16-bit.
    throw InputError("SlicSuperpixels: images up to 65535 pixels per side are supported (camera is " +
                     std::to_string(camera.width) + "x" + std::to_string(camera.height) + ")");
  }
  CheckImage(rgb, "rgb", CV_8UC3, camera);
  CheckImage(depth_m, "depth_m", CV_32FC1, camera);

  SlicPlanes& planes = *out;
  planes.width = camera.width;
  planes.height = camera.height;
  planes.scales = MakeSlicFeatureScales(options);
  const std::size_t n = static_cast<std::size_t>(planes.width) * planes.height;
  planes.intensity_feature.resize(n);
  planes.inv_depth_feature.resize(n);
  planes.depth_m.resize(n);
  planes.u_feature.resize(planes.width);
  for (int x = 0; x < planes.width; ++x) {
    planes.u_feature[x] = static_cast<float>(x) * planes.scales.spatial;
  }
  planes.rgb = rgb;
  const float z_min = options.min_depth_m;
  const float z_max = options.max_depth_m;
  const float grey_r = 0.299f * planes.scales.intensity;
  const float grey_g = 0.587f * planes.scales.intensity;
  const float grey_b = 0.114f * planes.scales.intensity;
  const float inv_scale = planes.scales.inverse_depth;
  const int width = planes.width;
#pragma omp parallel for schedule(static) num_threads(SlicThreadCount(options))
  for (int y = 0; y < planes.height; ++y) {
    const std::uint8_t* c = rgb.ptr<std::uint8_t>(y);
    const float* d = depth_m.ptr<float>(y);
    const std::size_t row = static_cast<std::size_t>(y) * width;
    float* grey = planes.intensity_feature.data() + row;
    float* inv_out = planes.inv_depth_feature.data() + row;
    float* z_out = planes.depth_m.data() + row;
    for (int x = 0; x < width; ++x) {
      grey[x] = grey_r * c[3 * x] + grey_g * c[3 * x + 1] + grey_b * c[3 * x + 2];
      const float z = d[x];
      // The comparisons are false for NaN, so NaN falls to "missing" as do ±inf.
      const bool valid = z >= z_min && z <= z_max;
      z_out[x] = valid ? z : 0.0f;
      inv_out[x] = valid ? inv_scale / z : 0.0f;
    }
  }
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
  return grid;
}

std::vector<SlicSeed> InitSlicSeeds(const SlicPlanes& planes, const SlicGrid& grid,
                                    const SlicOptions& options) {
  const int s = grid.grid_size_px;
  const int width = planes.width;
  const int height = planes.height;
  auto at = [&](const std::vector<float>& plane, int x, int y) {
    return plane[static_cast<std::size_t>(std::clamp(y, 0, height - 1)) * width +
                 std::clamp(x, 0, width - 1)];
  };
  auto gradient = [&](int x, int y) {
    const float gx = at(planes.intensity_feature, x + 1, y) - at(planes.intensity_feature, x - 1, y);
    const float gy = at(planes.intensity_feature, x, y + 1) - at(planes.intensity_feature, x, y - 1);
    return gx * gx + gy * gy;
  };
  std::vector<SlicSeed> seeds(grid.num_cells());
#pragma omp parallel num_threads(SlicThreadCount(options))
  {
    std::vector<float> depths;
#pragma omp for schedule(static)
    for (int k = 0; k < grid.num_cells(); ++k) {
      const int x_first = (k % grid.cells_x) * s;
      const int y_first = (k / grid.cells_x) * s;
      const int x_last = std::min(x_first + s, width) - 1;
      const int y_last = std::min(y_first + s, height) - 1;
      int best_x = (x_first + x_last + 1) / 2;
      int best_y = (y_first + y_last + 1) / 2;
      // SLIC moves the seed to the lowest intensity gradient in the 3×3 neighbourhood of the cell
      // centre, so that it does not start on an edge (thesis §4.3); the centre wins ties.
      float best_gradient = gradient(best_x, best_y);
      const int cx = best_x, cy = best_y;
      for (int y = std::max(cy - 1, y_first); y <= std::min(cy + 1, y_last); ++y) {
        for (int x = std::max(cx - 1, x_first); x <= std::min(cx + 1, x_last); ++x) {
          const float g = gradient(x, y);
          if (g < best_gradient) {
            best_gradient = g;
            best_x = x;
            best_y = y;
          }
        }
      }
      SlicSeed& seed = seeds[k];
      seed.u_px = static_cast<float>(best_x);
      seed.v_px = static_cast<float>(best_y);
      seed.intensity = at(planes.intensity_feature, best_x, best_y) / planes.scales.intensity;
      // Depth: robust mean of the valid depths around the seed pixel, else of the whole cell,
      // started from their median.
      auto collect = [&](int x0, int x1, int y0, int y1) {
        depths.clear();
        for (int y = std::max(y0, 0); y <= std::min(y1, height - 1); ++y) {
          for (int x = std::max(x0, 0); x <= std::min(x1, width - 1); ++x) {
            const float z = planes.depth_m[static_cast<std::size_t>(y) * width + x];
            if (z > 0.0f) depths.push_back(z);
          }
        }
      };
      collect(best_x - 1, best_x + 1, best_y - 1, best_y + 1);
      if (depths.empty()) collect(x_first, x_last, y_first, y_last);
      seed.has_depth = !depths.empty();
      if (!seed.has_depth) continue;
      std::nth_element(depths.begin(), depths.begin() + depths.size() / 2, depths.end());
      seed.depth_m = HuberMeanDepth(depths.data(), static_cast<int>(depths.size()),
                                    depths[depths.size() / 2], options);
      seed.inv_depth_per_m = 1.0f / seed.depth_m;
    }
  }
  return seeds;
}

}  // namespace reefmap
