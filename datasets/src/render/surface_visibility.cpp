#include "reefmap/datasets/render/surface_visibility.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "reefmap/core/frame.h"
#include "reefmap/core/parallelism.h"

namespace reefmap {
namespace {

std::uint64_t WordsFor(std::uint64_t bits) { return (bits + 63) / 64; }

std::uint64_t PopCount(const std::uint64_t* words, std::uint64_t count) {
  std::uint64_t n = 0;
  for (std::uint64_t w = 0; w < count; ++w) n += static_cast<std::uint64_t>(__builtin_popcountll(words[w]));
  return n;
}

}  // namespace

std::uint32_t SubdivisionLevel(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                               const Eigen::Vector3d& c, double cell_m) {
  const double longest = std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()});
  if (!(cell_m > 0.0) || !std::isfinite(longest)) return 1;
  const double n = std::ceil(longest / cell_m);
  return static_cast<std::uint32_t>(std::clamp(n, 1.0, static_cast<double>(kMaxSubdivisionLevel)));
}

std::uint64_t SubTriangleIndex(double s, double t, std::uint32_t n) {
  const double S = std::clamp(s, 0.0, 1.0) * n, T = std::clamp(t, 0.0, 1.0) * n;
  const std::int64_t last = static_cast<std::int64_t>(n) - 1;
  const std::int64_t i = std::clamp<std::int64_t>(static_cast<std::int64_t>(std::floor(S)), 0, last);
  const std::int64_t j = std::clamp<std::int64_t>(static_cast<std::int64_t>(std::floor(T)), 0, last - i);
  const bool down = i + j <= last - 1 && (S - i) + (T - j) > 1.0;
  const std::int64_t N = n;
  return static_cast<std::uint64_t>(2 * N * i - i * i + 2 * j + (down ? 1 : 0));
}

SurfaceVisibility SurfaceVisibility::FromTriangleFlags(const std::vector<std::uint8_t>& flags) {
  SurfaceVisibility v(0.0);
  v.levels_.assign(flags.size(), 1u);
  v.visible_.resize(flags.size());
  v.word_begin_.assign(flags.size(), 0);
  for (std::size_t t = 0; t < flags.size(); ++t) v.visible_[t] = flags[t] != 0 ? 1 : 0;
  return v;
}

SurfaceVisibility SurfaceVisibility::FromBits(std::vector<std::uint32_t> levels,
                                              const std::vector<std::uint64_t>& word_begin,
                                              const std::vector<std::uint64_t>& words,
                                              double cell_m) {
  const std::size_t n = levels.size();
  if (word_begin.size() != n + 1 || word_begin.back() != words.size()) {
    throw InputError("surface visibility: " + std::to_string(word_begin.size()) +
                     " word offsets for " + std::to_string(n) + " triangles and " +
                     std::to_string(words.size()) + " words");
  }
  SurfaceVisibility v(cell_m);
  v.visible_.resize(n);
  v.word_begin_.assign(n, 0);
  for (std::size_t t = 0; t < n; ++t) {
    if (levels[t] < 1 || levels[t] > kMaxSubdivisionLevel) {
      throw InputError("surface visibility: triangle " + std::to_string(t) + " has level " +
                       std::to_string(levels[t]) + " (1.." + std::to_string(kMaxSubdivisionLevel) + ")");
    }
    const std::uint64_t bits = static_cast<std::uint64_t>(levels[t]) * levels[t];
    if (word_begin[t + 1] < word_begin[t] || word_begin[t + 1] - word_begin[t] != WordsFor(bits)) {
      throw InputError("surface visibility: triangle " + std::to_string(t) + " (level " +
                       std::to_string(levels[t]) + ") needs " + std::to_string(WordsFor(bits)) +
                       " words");
    }
    const std::uint64_t* first = words.data() + word_begin[t];
    if (bits % 64 != 0 && (first[WordsFor(bits) - 1] >> (bits % 64)) != 0) {
      throw InputError("surface visibility: triangle " + std::to_string(t) +
                       " has bits set past its " + std::to_string(bits) + " sub-triangles");
    }
    v.visible_[t] = PopCount(first, WordsFor(bits));
    if (v.visible_[t] > 0 && v.visible_[t] < bits) {
      v.word_begin_[t] = v.words_.size();
      v.words_.insert(v.words_.end(), first, first + WordsFor(bits));
    }
  }
  v.levels_ = std::move(levels);
  return v;
}

bool SurfaceVisibility::IsVisible(std::size_t t, std::uint64_t sub) const {
  if (visible_[t] == 0) return false;
  if (AllVisible(t)) return true;
  return (words_[word_begin_[t] + sub / 64] >> (sub % 64)) & 1u;
}

Status SurfaceVisibilityOptions::Validate() const {
  if (!(cell_m > 0.0) || !std::isfinite(cell_m)) return Status::Error("cell_m must be positive");
  if (!(min_depth_m >= 0.0) || !std::isfinite(min_depth_m)) {
    return Status::Error("min_depth_m must be finite and >= 0");
  }
  if (!(max_depth_m > min_depth_m)) return Status::Error("max_depth_m must be greater than min_depth_m");
  if (!(max_incidence_deg > 0.0 && max_incidence_deg <= 90.0)) {
    return Status::Error("max_incidence_deg must be in (0, 90]");
  }
  if (!(depth_tolerance_m >= 0.0) || !std::isfinite(depth_tolerance_m)) {
    return Status::Error("depth_tolerance_m must be finite and >= 0");
  }
  if (!(depth_tolerance_ratio >= 0.0) || !std::isfinite(depth_tolerance_ratio)) {
    return Status::Error("depth_tolerance_ratio must be finite and >= 0");
  }
  return Status::Ok();
}

SurfaceVisibilityRecorder::SurfaceVisibilityRecorder(const TriangleMesh& mesh,
                                                     const SurfaceVisibilityOptions& options)
    : options_(options) {
  options.Validate().WithContext("surface visibility: ").ThrowIfError();
  mesh.Validate().WithContext("surface visibility: mesh: ").ThrowIfError();
  triangles_.resize(mesh.num_triangles());
  word_begin_.resize(mesh.num_triangles() + 1, 0);
  for (std::size_t t = 0; t < mesh.num_triangles(); ++t) {
    Triangle& tri = triangles_[t];
    const Eigen::Vector3i& idx = mesh.triangles[t];
    tri.a = mesh.vertices[idx[0]].cast<double>();
    tri.b = mesh.vertices[idx[1]].cast<double>();
    tri.c = mesh.vertices[idx[2]].cast<double>();
    tri.centre = (tri.a + tri.b + tri.c) / 3.0;
    tri.radius = std::max({(tri.a - tri.centre).norm(), (tri.b - tri.centre).norm(),
                           (tri.c - tri.centre).norm()});
    const Eigen::Vector3d n = (tri.b - tri.a).cross(tri.c - tri.a);
    tri.normal = n.norm() > 0.0 ? Eigen::Vector3d(n.normalized()) : Eigen::Vector3d::Zero();
    tri.level = SubdivisionLevel(tri.a, tri.b, tri.c, options.cell_m);
    word_begin_[t + 1] = word_begin_[t] + WordsFor(static_cast<std::uint64_t>(tri.level) * tri.level);
  }
  words_.assign(word_begin_.back(), 0);
  visible_.assign(mesh.num_triangles(), 0);
}

void SurfaceVisibilityRecorder::AddFrame(const PinholeCamera& camera, const SE3d& T_W_C,
                                         const cv::Mat& depth_m) {
  camera.Validate().WithContext("surface visibility: camera: ").ThrowIfError();
  if (!IsFinite(T_W_C)) throw InputError("surface visibility: camera pose T_W_C is not finite");
  if (depth_m.type() != CV_32FC1 || depth_m.cols != camera.width || depth_m.rows != camera.height) {
    throw InputError("surface visibility: the depth image must be CV_32FC1 of the camera's " +
                     std::to_string(camera.width) + "x" + std::to_string(camera.height) + " pixels");
  }
  const SE3d T_C_W = Inverse(T_W_C);
  const Eigen::Matrix3d R_C_W = T_C_W.rotation();
  const Eigen::Vector3d t_C_W = T_C_W.translation();
  const double min_z = options_.min_depth_m, max_z = options_.max_depth_m;
  const double min_cos = std::cos(options_.max_incidence_deg * M_PI / 180.0);
  // Frustum side planes through the camera centre, inward unit normals: u > −0.5,
  // u < W − 0.5, v > −0.5, v < H − 0.5 for z > 0, whatever the signs of fx and fy.
  const double W = camera.width, H = camera.height;
  const Eigen::Vector3d sides[4] = {
      Eigen::Vector3d(camera.fx, 0.0, camera.cx + 0.5).normalized(),
      Eigen::Vector3d(-camera.fx, 0.0, W - 0.5 - camera.cx).normalized(),
      Eigen::Vector3d(0.0, camera.fy, camera.cy + 0.5).normalized(),
      Eigen::Vector3d(0.0, -camera.fy, H - 0.5 - camera.cy).normalized()};

  ParallelForChunks(0, static_cast<int>(triangles_.size()), 64, 0, [&](int first, int last) {
    for (std::ptrdiff_t ti = first; ti < last; ++ti) {
      const Triangle& tri = triangles_[ti];
      const std::uint32_t n = tri.level;
      const std::uint64_t total = static_cast<std::uint64_t>(n) * n;
      if (visible_[ti] == total || tri.normal.squaredNorm() == 0.0) continue;
      const Eigen::Vector3d centre_C = R_C_W * tri.centre + t_C_W;
      if (centre_C.z() + tri.radius < min_z || centre_C.z() - tri.radius > max_z) continue;
      bool outside = false;
      for (const Eigen::Vector3d& side : sides) outside = outside || side.dot(centre_C) < -tri.radius;
      if (outside) continue;

      const Eigen::Vector3d a_C = R_C_W * tri.a + t_C_W;
      const Eigen::Vector3d e1 = R_C_W * (tri.b - tri.a) / n, e2 = R_C_W * (tri.c - tri.a) / n;
      const Eigen::Vector3d n_C = R_C_W * tri.normal;
      std::uint64_t* bits = words_.data() + word_begin_[ti];
      std::uint64_t added = 0;
      // Where pixel (pu, pv)'s ray meets the sub-triangle's plane, against its depth: −1 the
      // pixel sees something in front (occluded), 0 no usable reading or something behind, 1 agrees.
      const auto compare = [&](int pu, int pv, double n_dot_p) {
        const float z_pixel = depth_m.at<float>(pv, pu);
        if (!IsValidDepth(z_pixel) || z_pixel < min_z || z_pixel > max_z) return 0;
        const Eigen::Vector3d ray((pu - camera.cx) / camera.fx, (pv - camera.cy) / camera.fy, 1.0);
        const double n_dot_ray = n_C.dot(ray);
        if (n_dot_ray == 0.0) return 0;
        const double z_plane = n_dot_p / n_dot_ray;
        const double tolerance = options_.depth_tolerance_m + options_.depth_tolerance_ratio * z_pixel;
        if (std::abs(z_plane - z_pixel) <= tolerance) return 1;
        return z_pixel < z_plane || !(z_plane > 0.0) ? -1 : 0;
      };
      const auto test = [&](const Eigen::Vector3d& p, std::uint64_t index) {
        if ((bits[index / 64] >> (index % 64)) & 1u) return;
        const double z = p.z();
        if (!(z >= min_z && z <= max_z) || !(z > 0.0)) return;
        const double u = camera.fx * p.x() / z + camera.cx, v = camera.fy * p.y() / z + camera.cy;
        if (!(u > -0.5 && v > -0.5 && u < W - 0.5 && v < H - 0.5)) return;
        const double n_dot_p = n_C.dot(p);
        if (std::abs(n_dot_p) < min_cos * p.norm()) return;  // grazing
        const int pu = static_cast<int>(std::lround(u)), pv = static_cast<int>(std::lround(v));
        int verdict = compare(pu, pv, n_dot_p);
        if (verdict == 0) {
          // The nearest pixel's ray passed by (beyond the surface's edge, or out of range): the
          // point is on the rim of what a neighbouring pixel saw if one of the four around it
          // agrees. Without this, every surface that ends in the image would lose a half-pixel
          // band along its outline; where the nearest pixel shows an occluder, the point stays
          // hidden, so occlusion outlines are split at the pixel centres as before.
          const int u0 = std::clamp(static_cast<int>(std::floor(u)), 0, camera.width - 1);
          const int v0 = std::clamp(static_cast<int>(std::floor(v)), 0, camera.height - 1);
          const int u1 = std::min(u0 + 1, camera.width - 1), v1 = std::min(v0 + 1, camera.height - 1);
          const int around[4][2] = {{u0, v0}, {u1, v0}, {u0, v1}, {u1, v1}};
          for (const auto& q : around) {
            if ((q[0] != pu || q[1] != pv) && compare(q[0], q[1], n_dot_p) == 1) verdict = 1;
          }
        }
        if (verdict != 1) return;
        bits[index / 64] |= std::uint64_t{1} << (index % 64);
        ++added;
      };
      std::uint64_t index = 0;
      for (std::uint32_t i = 0; i < n; ++i) {
        for (std::uint32_t j = 0; j + i < n; ++j) {
          test(a_C + (i + 1.0 / 3.0) * e1 + (j + 1.0 / 3.0) * e2, index++);  // up
          if (i + j + 2 <= n) test(a_C + (i + 2.0 / 3.0) * e1 + (j + 2.0 / 3.0) * e2, index++);  // down
        }
      }
      visible_[ti] += added;
    }
  });
  ++frames_;
}

SurfaceVisibility SurfaceVisibilityRecorder::Result() const {
  std::vector<std::uint32_t> levels(triangles_.size());
  for (std::size_t t = 0; t < triangles_.size(); ++t) levels[t] = triangles_[t].level;
  return SurfaceVisibility::FromBits(std::move(levels), word_begin_, words_, options_.cell_m);
}

}  // namespace reefmap
