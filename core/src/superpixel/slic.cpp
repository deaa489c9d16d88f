#include "reefmap/core/superpixel/slic.h"

#include <mutex>

#include "reefmap/core/superpixel/slic_options.h"
#include "reefmap/core/superpixel/slic_steps.h"

namespace reefmap {

// Buffers reused from frame to frame: allocating fresh pages for every frame costs more than the
// work done on them. The mutex keeps concurrent Compute calls on one instance correct.
struct SlicSuperpixels::Impl {
  SlicOptions options;
  std::mutex mutex;
  SlicPlanes planes;
  SlicMembers members;
};

SlicSuperpixels::SlicSuperpixels(const SlicOptions& options) {
  options.Validate().WithContext("SlicOptions.").ThrowIfError();
  impl_ = new Impl;
  impl_->options = options;
}

SlicSuperpixels::~SlicSuperpixels() { delete impl_; }

SuperpixelImage SlicSuperpixels::Compute(const cv::Mat& rgb, const cv::Mat& depth_m,
                                         const PinholeCamera& camera) const {
  const SlicOptions& options = impl_->options;
  const std::lock_guard<std::mutex> lock(impl_->mutex);
  SlicPlanes& planes = impl_->planes;
  PrepareSlicPlanes(rgb, depth_m, camera, options, &planes);
  const SlicGrid grid = MakeSlicGrid(planes.width, planes.height, options.grid_size_px);

  SuperpixelImage result;
  result.width = planes.width;
  result.height = planes.height;
  std::vector<SlicSeed> seeds = InitSlicSeeds(planes, grid, options);
  SlicMembers& members = impl_->members;
  for (int it = 0; it < options.num_iterations; ++it) {
    AssignSlicPixels(planes, grid, seeds, options, &result.assignment);
    GroupSlicMembers(grid, result.assignment, &members);
    if (it + 1 < options.num_iterations) UpdateSlicSeeds(planes, members, options, &seeds);
  }
  result.superpixels = FitSuperpixels(planes, members, seeds, camera, options);
  return result;
}

}  // namespace reefmap
