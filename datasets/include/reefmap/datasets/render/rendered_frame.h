#pragma once
// What one render call produces.

#include <cstdint>

#include <opencv2/core.hpp>

namespace reefmap {

struct RenderStats {
  std::int64_t rays = 0;            // rays traced (one per pixel)
  std::int64_t hits = 0;            // rays that hit a triangle
  std::int64_t backface_hits = 0;   // hits on the back of a triangle
  std::int64_t dynamic_hits = 0;    // hits on the dynamic object
  double time_ms = 0.0;             // wall time of the render call
};

struct RenderedFrame {
  cv::Mat rgb;         // CV_8UC3, RGB order; empty unless RenderOptions::render_rgb
  cv::Mat depth_m;     // CV_32FC1 z-depth in metres, 0 where the ray missed
  cv::Mat labels;      // CV_16UC1 triangle class ids, kUnknownClassId where the ray missed
  cv::Mat instances;   // CV_16UC1 instance ids, kNoInstanceId on misses; empty unless requested
  cv::Mat normals_C;   // CV_32FC3 unit normals in the camera frame facing the camera, 0 on misses
  RenderStats stats;
};

}  // namespace reefmap
