#include "reefmap/core/superpixel/slic.h"

#include <mutex>

#include "reefmap/core/superpixel/slic_options.h"
#include "reefmap/core/superpixel/internal/slic_steps.h"

namespace reefmap {

// Buffers reused from frame to frame: allocating fresh pages for every frame costs more than the
// work done on them. The mutex keeps concurrent Compute calls on one instance correct.
struct SlicSuperpixels::Impl {
  SlicOptions options;
  std::mutex mutex;
  SlicPlanes planes;
  SlicGrid grid;  // of the last image size
  std::vector<SlicSeed> seeds;
  SlicMembers members;
};

SlicSuperpixels::SlicSuperpixels(const SlicOptions& options) {
  options.Validate().WithContext("SlicOptions.").ThrowIfError();
  impl_ = new Impl;
  impl_->options = options;
}

SlicSuperpixels::~SlicSuperpixels() { delete impl_; }

void SlicSuperpixels::Compute(const cv::Mat& rgb, const cv::Mat& depth_m,
                              const PinholeCamera& camera, SuperpixelImage* result) const {
  const SlicOptions& options = impl_->options;
  const std::lock_guard<std::mutex> lock(impl_->mutex);
  SlicPlanes& planes = impl_->planes;
  PrepareSlicPlanes(rgb, depth_m, camera, options, &planes);
  SlicGrid& grid = impl_->grid;
  if (grid.width != planes.width || grid.height != planes.height) {
    grid = MakeSlicGrid(planes.width, planes.height, options.grid_size_px);
  }

  result->width = planes.width;
  result->height = planes.height;
  std::vector<SlicSeed>& seeds = impl_->seeds;
  InitSlicSeeds(planes, grid, options, &seeds);
  for (int it = 0; it + 1 < options.num_iterations; ++it) {
    AssignSlicPixels(planes, grid, seeds, options, &result->assignment);
    UpdateSlicSeeds(planes, grid, result->assignment, options, &seeds);
  }
  AssignSlicPixels(planes, grid, seeds, options, &result->assignment);
  SlicMembers& members = impl_->members;
  GroupSlicMembers(planes, grid, result->assignment, options, &members);
  FitSuperpixels(members, seeds, camera, options, &result->superpixels);
}

SuperpixelImage SlicSuperpixels::Compute(const cv::Mat& rgb, const cv::Mat& depth_m,
                                         const PinholeCamera& camera) const {
  SuperpixelImage result;
  Compute(rgb, depth_m, camera, &result);
  return result;
}

}  // namespace reefmap
