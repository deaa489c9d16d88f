#pragma once
// Which parts of a triangle mesh the cameras of a sequence saw, at sub-triangle resolution: the
// surface completeness and class area are measured on.
//
// Subdivision: triangle (a, b, c) is split into n² congruent sub-triangles by the barycentric
// grid of level n = ceil(longest edge / cell_m) (at most kMaxSubdivisionLevel), so every
// sub-triangle edge is at most cell_m. A point a + s·(b − a) + t·(c − a) has grid coordinates
// S = n·s, T = n·t; row i = ⌊S⌋, column j = ⌊T⌋ hold an "up" sub-triangle with corners
// (i, j), (i+1, j), (i, j+1) and, when i + j ≤ n − 2, a "down" one with corners (i+1, j),
// (i+1, j+1), (i, j+1). Index = 2n·i − i² + 2j + (down ? 1 : 0), in [0, n²).
//
// Visibility (SurfaceVisibilityRecorder): a sub-triangle is visible when, in at least one frame,
// its centroid p_C
//   - lies within [min_depth_m, max_depth_m] (z-depth) and projects inside the image,
//   - is seen at an incidence angle (between the ray and the face normal) ≤ max_incidence_deg,
//   - is not occluded: the depth at which the ray of the pixel it falls in meets the
//     sub-triangle's plane agrees with that pixel's ground-truth depth within
//     depth_tolerance_m + depth_tolerance_ratio · depth; or, when that pixel saw nothing there
//     or something behind (the point lies on the rim of a surface, within a pixel of its
//     outline), one of the four pixels around the projection agrees. A pixel that sees
//     something in front means occluded, so occlusion outlines are split at pixel centres and
//     a surface that ends inside the image keeps its rim.
// The depth compared against is the noise-free depth the camera rendered, dynamic objects
// included (a diver occludes what lies behind it). The range and incidence limits are the
// depth sensor's (depth_noise.h drops the same pixels), so the visible surface is the part of
// the scene a noise-free sensor returned depth for, resolved to a pixel footprint or cell_m,
// whichever is coarser.

#include <cstdint>
#include <limits>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "reefmap/core/geometry/pinhole_camera.h"
#include "reefmap/core/geometry/se3.h"
#include "reefmap/core/geometry/triangle_mesh.h"
#include "reefmap/core/status.h"

namespace reefmap {

// Larger triangles get coarser sub-triangles (a level-8192 triangle already holds 67M).
inline constexpr std::uint32_t kMaxSubdivisionLevel = 8192;

// Level of the barycentric grid that keeps every sub-triangle edge of (a, b, c) ≤ cell_m.
std::uint32_t SubdivisionLevel(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                               const Eigen::Vector3d& c, double cell_m);
// Index of the level-n sub-triangle holding barycentric (s, t) (clamped into the triangle).
std::uint64_t SubTriangleIndex(double s, double t, std::uint32_t n);

// Per triangle of one mesh: its level and which of its sub-triangles are visible.
class SurfaceVisibility {
 public:
  // Built only by the factories below (no default constructor, so that `{}` in a call that
  // also takes per-triangle flags stays the empty flag list).
  // Whole triangles: level 1, visible where `flags` is non-zero.
  static SurfaceVisibility FromTriangleFlags(const std::vector<std::uint8_t>& flags);
  // From per-triangle levels and bits: triangle t owns `words` [word_begin[t], word_begin[t+1]),
  // bit k of the range being sub-triangle k (word_begin has num_triangles + 1 entries; bits
  // past level² must be zero). Triangles with every or no bit set are stored without bits.
  // Throws InputError for inconsistent sizes.
  static SurfaceVisibility FromBits(std::vector<std::uint32_t> levels,
                                    const std::vector<std::uint64_t>& word_begin,
                                    const std::vector<std::uint64_t>& words, double cell_m);

  std::size_t num_triangles() const { return levels_.size(); }
  std::uint32_t level(std::size_t t) const { return levels_[t]; }
  std::uint64_t num_sub_triangles(std::size_t t) const {
    return static_cast<std::uint64_t>(levels_[t]) * levels_[t];
  }
  std::uint64_t num_visible(std::size_t t) const { return visible_[t]; }
  bool AnyVisible(std::size_t t) const { return visible_[t] > 0; }
  bool AllVisible(std::size_t t) const { return visible_[t] == num_sub_triangles(t); }
  double VisibleFraction(std::size_t t) const {
    return static_cast<double>(visible_[t]) / static_cast<double>(num_sub_triangles(t));
  }
  bool IsVisible(std::size_t t, std::uint64_t sub) const;
  // Sub-triangle edge bound the levels were chosen for, metres (0 for whole triangles).
  double cell_m() const { return cell_m_; }

  // Partly visible triangles and their bits, for writing (word_begin[t] is meaningful only for
  // them; every other triangle has no bits).
  bool Partial(std::size_t t) const { return AnyVisible(t) && !AllVisible(t); }
  const std::vector<std::uint64_t>& words() const { return words_; }
  std::uint64_t word_begin(std::size_t t) const { return word_begin_[t]; }

 private:
  explicit SurfaceVisibility(double cell_m) : cell_m_(cell_m) {}

  std::vector<std::uint32_t> levels_;
  std::vector<std::uint64_t> visible_;     // visible sub-triangles per triangle
  std::vector<std::uint64_t> word_begin_;  // first word of a partly visible triangle's bits
  std::vector<std::uint64_t> words_;
  double cell_m_ = 0.0;
};

struct SurfaceVisibilityOptions {
  double cell_m = 0.01;              // sub-triangle edge bound, metres (> 0)
  double min_depth_m = 0.0;          // nearer than this is not seen (≥ 0)
  double max_depth_m = std::numeric_limits<double>::infinity();  // > min_depth_m
  double max_incidence_deg = 90.0;   // in (0, 90]
  // Occlusion test: |plane depth − pixel depth| ≤ tolerance_m + tolerance_ratio · pixel depth.
  // A few mm absorb the plane-versus-neighbouring-facet difference on curved meshes; anything
  // thicker in front of the surface occludes it.
  double depth_tolerance_m = 0.003;
  double depth_tolerance_ratio = 0.002;

  Status Validate() const;
};

// Accumulates visibility frame by frame. Frames are independent: AddFrame is parallel inside
// (in parallel over triangles) and its result does not depend on the thread count.
class SurfaceVisibilityRecorder {
 public:
  // Throws InputError for invalid options or an invalid mesh.
  SurfaceVisibilityRecorder(const TriangleMesh& mesh, const SurfaceVisibilityOptions& options);

  // `depth_m`: the frame's noise-free z-depth (CV_32FC1, camera-sized, 0/NaN = no hit), seen
  // from camera pose T_W_C. Throws InputError for a wrong image or an invalid camera or pose.
  void AddFrame(const PinholeCamera& camera, const SE3d& T_W_C, const cv::Mat& depth_m);

  std::size_t num_frames() const { return frames_; }
  SurfaceVisibility Result() const;

 private:
  struct Triangle {
    Eigen::Vector3d a, b, c;      // world frame
    Eigen::Vector3d centre;       // centroid
    double radius = 0.0;          // bounding sphere about the centroid
    Eigen::Vector3d normal;       // unit; zero for a degenerate triangle
    std::uint32_t level = 1;
  };
  SurfaceVisibilityOptions options_;
  std::vector<Triangle> triangles_;
  std::vector<std::uint64_t> word_begin_;  // num_triangles + 1 entries
  std::vector<std::uint64_t> words_;
  std::vector<std::uint64_t> visible_;     // per triangle
  std::size_t frames_ = 0;
};

}  // namespace reefmap
