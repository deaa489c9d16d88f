#include "reefmap/core/baselines/pixel_surfel_mapper.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "reefmap/core/mapping/stage_clock.h"

namespace reefmap {

Status PixelSurfelMapperOptions::Validate() const {
  if (pixel_stride < 1 || pixel_stride > 128) {
    return Status::Error("pixel_stride must be in 1..128, got " + std::to_string(pixel_stride));
  }
  if (!(min_valid_fraction >= 0.0f && min_valid_fraction <= 1.0f)) {
    return Status::Error("min_valid_fraction must be in [0, 1], got " +
                         std::to_string(min_valid_fraction));
  }
  if (!(max_depth_step_ratio > 0.0f) || !std::isfinite(max_depth_step_ratio)) {
    return Status::Error("max_depth_step_ratio must be > 0, got " +
                         std::to_string(max_depth_step_ratio));
  }
  if (!(min_view_cos >= 0.0f && min_view_cos < 1.0f)) {
    return Status::Error("min_view_cos must be in [0, 1), got " + std::to_string(min_view_cos));
  }
  if (!(max_radius_view_factor >= 1.0f) || !std::isfinite(max_radius_view_factor)) {
    return Status::Error("max_radius_view_factor must be >= 1, got " +
                         std::to_string(max_radius_view_factor));
  }
  return surfel.Validate();
}

namespace {

// The frame's depth, reading unusable values (missing, outside the depth range) as 0, and the
// per-column / per-row ray factors that back-project a pixel without divisions.
class UsableDepth {
 public:
  UsableDepth(const cv::Mat& depth, const PinholeCamera& camera, float min_z, float max_z)
      : depth_(depth), min_z_(min_z), max_z_(max_z), x_(std::size_t(depth.cols)),
        y_(std::size_t(depth.rows)) {
    for (int u = 0; u < depth.cols; ++u) x_[u] = float((u - camera.cx) / camera.fx);
    for (int v = 0; v < depth.rows; ++v) y_[v] = float((v - camera.cy) / camera.fy);
  }

  int width() const { return depth_.cols; }
  int height() const { return depth_.rows; }
  float Usable(float z) const { return IsValidDepth(z) && z >= min_z_ && z <= max_z_ ? z : 0.0f; }
  // Usable depth at (u, v) inside the image, or 0.
  float At(int u, int v) const { return Usable(depth_.ptr<float>(v)[u]); }
  const float* Row(int v) const { return depth_.ptr<float>(v); }  // raw: pass through Usable()
  Eigen::Vector3f Point(int u, int v, float z) const {
    return Eigen::Vector3f(x_[u] * z, y_[v] * z, z);
  }

 private:
  const cv::Mat& depth_;
  float min_z_, max_z_;
  std::vector<float> x_, y_;
};

// The block's difference vector along one image axis at the centre pixel (uc, vc) with depth zc:
// central if both neighbours h pixels away are usable, else one-sided; false when neither is.
bool AxisDifference(const UsableDepth& d, int uc, int vc, float zc, int du, int dv, int h,
                    float max_step, Eigen::Vector3f* diff) {
  Eigen::Vector3f side[2];
  bool ok[2] = {false, false};
  for (int k = 0; k < 2; ++k) {
    const int sign = k == 0 ? 1 : -1;
    const int u = uc + sign * du * h, v = vc + sign * dv * h;
    if (u < 0 || v < 0 || u >= d.width() || v >= d.height()) continue;
    const float z = d.At(u, v);
    if (z == 0.0f || std::abs(z - zc) > max_step * float(h) * std::min(z, zc)) continue;
    side[k] = d.Point(u, v, z);
    ok[k] = true;
  }
  if (ok[0] && ok[1]) {
    *diff = side[0] - side[1];
  } else if (ok[0]) {
    *diff = side[0] - d.Point(uc, vc, zc);
  } else if (ok[1]) {
    *diff = d.Point(uc, vc, zc) - side[1];
  } else {
    return false;
  }
  return true;
}

}  // namespace

void ExtractPixelBlocks(const Frame& frame, const PinholeCamera& camera,
                        const PixelSurfelMapperOptions& options, SuperpixelImage* out) {
  const int width = camera.width, height = camera.height;
  const int s = options.pixel_stride;
  const int blocks_x = (width + s - 1) / s, blocks_y = (height + s - 1) / s;
  const int h = std::max(1, s / 2);
  const UsableDepth d(frame.depth_m, camera, options.surfel.fusion.min_depth_m,
                      options.surfel.fusion.max_depth_m);
  const bool has_rgb = !frame.rgb.empty();
  const float ratio = options.max_depth_step_ratio;
  // Footprint radius per metre of depth for a fronto-parallel block: half its diagonal.
  const float focal = 0.5f * float(std::abs(camera.fx) + std::abs(camera.fy));
  const float radius_per_m = std::sqrt(2.0f) * float(s) / (2.0f * focal);
  const float max_view_factor = options.max_radius_view_factor;

  out->width = width;
  out->height = height;
  out->superpixels.clear();
  std::vector<std::int32_t> index_of_block(std::size_t(blocks_x) * blocks_y, -1);

  // The usable depth of one band of block rows, cleaned once per pixel.
  std::vector<float> band(std::size_t(s) * width);
  for (int by = 0; by < blocks_y; ++by) {
    const int v0 = by * s, v1 = std::min(v0 + s, height);
    for (int v = v0; v < v1; ++v) {
      const float* raw = d.Row(v);
      float* clean = band.data() + std::size_t(v - v0) * width;
      for (int u = 0; u < width; ++u) clean[u] = d.Usable(raw[u]);
    }
    for (int bx = 0; bx < blocks_x; ++bx) {
      const int u0 = bx * s, u1 = std::min(u0 + s, width);
      const int num_pixels = (u1 - u0) * (v1 - v0);
      const int uc = std::min(u0 + s / 2, u1 - 1), vc = std::min(v0 + s / 2, v1 - 1);
      const float zc = d.At(uc, vc);
      if (zc == 0.0f) continue;

      int valid = 0;
      bool discontinuous = false;
      float sum_z = 0.0f;
      std::uint32_t sum_r = 0, sum_g = 0, sum_b = 0;
      Eigen::Vector3d sum_p = Eigen::Vector3d::Zero();
      for (int v = v0; v < v1 && !discontinuous; ++v) {
        const float* row = band.data() + std::size_t(v - v0) * width;
        const float* next = v + 1 < v1 ? row + width : nullptr;
        const std::uint8_t* rgb = has_rgb ? frame.rgb.ptr<std::uint8_t>(v) : nullptr;
        for (int u = u0; u < u1; ++u) {
          const float z = row[u];
          if (z == 0.0f) continue;
          const float right = u + 1 < u1 ? row[u + 1] : 0.0f;
          const float down = next ? next[u] : 0.0f;
          if ((right != 0.0f && std::abs(right - z) > ratio * std::min(right, z)) ||
              (down != 0.0f && std::abs(down - z) > ratio * std::min(down, z))) {
            discontinuous = true;
            break;
          }
          ++valid;
          sum_z += z;
          if (options.position == PixelSurfelPosition::kValidMean) {
            sum_p += d.Point(u, v, z).cast<double>();
          }
          if (rgb) {
            const std::uint8_t* c = rgb + 3 * u;
            sum_r += c[0];
            sum_g += c[1];
            sum_b += c[2];
          }
        }
      }
      if (discontinuous || valid == 0 || float(valid) < options.min_valid_fraction * num_pixels) {
        continue;
      }

      Eigen::Vector3f du, dv;
      if (!AxisDifference(d, uc, vc, zc, 1, 0, h, ratio, &du) ||
          !AxisDifference(d, uc, vc, zc, 0, 1, h, ratio, &dv)) {
        continue;
      }
      Eigen::Vector3f n = du.cross(dv);
      const float n_norm = n.norm();
      if (!(n_norm > 0.0f) || !std::isfinite(n_norm)) continue;
      n /= n_norm;
      const Eigen::Vector3f p = options.position == PixelSurfelPosition::kCentrePixel
                                    ? d.Point(uc, vc, zc)
                                    : Eigen::Vector3f((sum_p / valid).cast<float>());
      if (n.dot(p) > 0.0f) n = -n;  // face the camera
      const float view_cos = -n.dot(p) / p.norm();
      if (!(view_cos >= options.min_view_cos)) continue;

      const float radius = radius_per_m * p.z() * std::min(1.0f / view_cos, max_view_factor);
      if (!p.allFinite() || !(radius > 0.0f) || !std::isfinite(radius)) continue;

      index_of_block[std::size_t(by) * blocks_x + bx] = std::int32_t(out->superpixels.size());
      Superpixel& sp = out->superpixels.emplace_back();
      sp.centre_px = Eigen::Vector2f(0.5f * float(u0 + u1 - 1), 0.5f * float(v0 + v1 - 1));
      sp.mean_depth_m = sum_z / float(valid);
      sp.p_C = p;
      sp.n_C = n;
      sp.view_cos = view_cos;
      sp.radius_m = radius;
      sp.inlier_ratio = 1.0f;
      sp.num_pixels = std::uint32_t(num_pixels);
      sp.num_valid_depth = std::uint32_t(valid);
      if (has_rgb) {
        const std::uint32_t half = std::uint32_t(valid) / 2;  // round to nearest
        sp.r = std::uint8_t((sum_r + half) / std::uint32_t(valid));
        sp.g = std::uint8_t((sum_g + half) / std::uint32_t(valid));
        sp.b = std::uint8_t((sum_b + half) / std::uint32_t(valid));
      } else {
        sp.r = sp.g = sp.b = 128;
      }
      sp.mean_intensity = 0.299f * sp.r + 0.587f * sp.g + 0.114f * sp.b;
      sp.valid = true;
    }
  }

  // Every pixel → its block's index (−1 for rejected blocks); one row pattern per block row.
  out->assignment.resize(std::size_t(width) * height);
  std::vector<std::int32_t> row(static_cast<std::size_t>(width));
  for (int by = 0; by < blocks_y; ++by) {
    const std::int32_t* blocks = index_of_block.data() + std::size_t(by) * blocks_x;
    for (int u = 0; u < width; ++u) row[u] = blocks[u / s];
    for (int v = by * s; v < std::min((by + 1) * s, height); ++v) {
      std::copy(row.begin(), row.end(), out->assignment.begin() + std::ptrdiff_t(v) * width);
    }
  }
}

namespace {

const PixelSurfelMapperOptions& Checked(const PixelSurfelMapperOptions& options) {
  options.Validate().WithContext("pixel surfel mapper options: ").ThrowIfError();
  return options;
}

}  // namespace

PixelSurfelMapper::PixelSurfelMapper(const PinholeCamera& camera, const ClassList& classes,
                                     const PixelSurfelMapperOptions& options, std::uint64_t seed)
    : Mapper(camera),
      options_(Checked(options)),
      surfels_(camera, classes, options.surfel, seed) {}

IntegrateResult PixelSurfelMapper::DoIntegrate(const Frame& frame) {
  Stopwatch watch;
  ExtractPixelBlocks(frame, camera(), options_, &blocks_);
  const StageLap blocks = watch.Lap();
  IntegrateResult result = surfels_.IntegrateSuperpixels(frame, blocks_);
  auto& stages = result.timings.stages_ms;
  if (!stages.empty() && stages.front().first == "superpixels") {
    stages.front().second = blocks.wall_ms;
    result.timings.cpu_ms.front() = blocks.cpu_ms;
  }
  return result;
}

}  // namespace reefmap
