#pragma once
// A superpixel as the surfel pipeline consumes it (thesis §4.3, Wang et al. 2019).

#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace reefmap {

struct Superpixel {
  Eigen::Vector2f centre_px = Eigen::Vector2f::Zero();  // mean (u, v) of member pixels
  float mean_intensity = 0.0f;        // mean grey value of member pixels, [0, 255]
  float mean_depth_m = 0.0f;          // robust (Huber) mean z-depth, metres
  Eigen::Vector3f p_C = Eigen::Vector3f::Zero();  // fitted surface point at the centre, camera frame
  Eigen::Vector3f n_C = Eigen::Vector3f::Zero();  // fitted unit normal, facing the camera
  float view_cos = 0.0f;              // cos of the angle between the normal and the viewing ray
  float radius_m = 0.0f;              // surfel radius from pixel extent and depth
  float inlier_ratio = 0.0f;          // plane-fit inliers / valid pixels
  std::uint32_t num_pixels = 0;       // member pixels
  std::uint32_t num_valid_depth = 0;  // member pixels with valid depth
  std::uint8_t r = 0, g = 0, b = 0;   // mean colour
  bool valid = false;                 // passed the pixel-count and fit-quality tests
};

// Output of one segmentation: the superpixels and the per-pixel assignment.
struct SuperpixelImage {
  int width = 0;
  int height = 0;
  std::vector<std::int32_t> assignment;  // row-major, index into `superpixels`, −1 = none
  std::vector<Superpixel> superpixels;
};

}  // namespace reefmap
