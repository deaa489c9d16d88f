#include "reefmap/core/surfel/association.h"

#include <cmath>

#include "reefmap/core/parallelism.h"

namespace reefmap {
namespace {

// Surfels per chunk of the parallel projection.
constexpr int kAssociationGrain = 2048;

constexpr float kDegToRad = 3.14159265358979323846f / 180.0f;
// Below this cosine between the viewing ray and the plane normal the plane is too oblique to
// intersect reliably; the superpixel's robust mean depth is used instead.
constexpr float kMinPlaneRayCos = 0.1f;

}  // namespace

bool IsUsableSuperpixel(const Superpixel& sp, const SurfelFusionOptions& options) {
  if (!sp.valid || !sp.p_C.allFinite() || !sp.n_C.allFinite()) return false;
  const float n2 = sp.n_C.squaredNorm();
  if (!(n2 > 0.81f && n2 < 1.21f)) return false;  // unit normal expected (±10 %)
  if (!(sp.p_C.z() >= options.min_depth_m && sp.p_C.z() <= options.max_depth_m)) return false;
  return std::isfinite(sp.radius_m) && sp.radius_m > 0.0f;
}

void AssociateSurfels(const SurfelMap& map, const SuperpixelImage& image,
                      const PinholeCamera& camera, const SE3d& T_W_C,
                      const SurfelFusionOptions& options, SurfelAssociation* out,
                      int num_threads) {
  const std::vector<SurfelSlot>& slots = map.active_slots();
  const std::size_t num_sp = image.superpixels.size();
  out->match.assign(slots.size(), -1);
  out->superpixel_usable.assign(num_sp, 0);
  out->superpixel_matched.assign(num_sp, 0);
  out->free_space_violations.clear();
  out->contradicted.clear();
  out->num_in_view = 0;
  out->num_matched = 0;
  out->num_usable_superpixels = 0;
  out->num_matched_superpixels = 0;
  for (std::size_t i = 0; i < num_sp; ++i) {
    if (IsUsableSuperpixel(image.superpixels[i], options)) {
      out->superpixel_usable[i] = 1;
      ++out->num_usable_superpixels;
    }
  }
  if (slots.empty() || out->num_usable_superpixels == 0) return;
  if (image.width <= 0 || image.height <= 0 ||
      image.assignment.size() != static_cast<std::size_t>(image.width) * image.height) {
    return;
  }

  const SE3d T_C_W = Inverse(T_W_C);
  const Eigen::Matrix3f R_C_W = T_C_W.linear().cast<float>();
  const Eigen::Vector3f t_C_W = T_C_W.translation().cast<float>();
  const float fx = static_cast<float>(camera.fx), fy = static_cast<float>(camera.fy);
  const float cx = static_cast<float>(camera.cx), cy = static_cast<float>(camera.cy);
  const float focal_px = std::abs(fx);
  const float cos_gate = std::cos(options.max_normal_angle_deg * kDegToRad);
  const bool check_free_space = options.free_space != FreeSpacePolicy::kIgnore;
  const int w = image.width, h = image.height;
  const std::int32_t* assignment = image.assignment.data();
  const Superpixel* superpixels = image.superpixels.data();
  const std::uint8_t* usable = out->superpixel_usable.data();

  // Chunks of surfels in parallel, each with its own counts and lists; the lists are joined in
  // chunk order, which is the order of a single pass.
  const int num_slots = static_cast<int>(slots.size());
  const int num_chunks = (num_slots + kAssociationGrain - 1) / kAssociationGrain;
  struct ChunkResult {
    std::size_t in_view = 0;
    std::vector<SurfelSlot> free_space;
    std::vector<SurfelSlot> contradicted;
  };
  std::vector<ChunkResult> chunks(num_chunks);
  std::int32_t* match = out->match.data();
  ParallelForChunks(0, num_slots, kAssociationGrain, num_threads, [&](int first, int last) {
    ChunkResult& chunk = chunks[first / kAssociationGrain];
    for (int i = first; i < last; ++i) {
      const Surfel& s = map[slots[i]];
      const Eigen::Vector3f p_C = R_C_W * s.p_W + t_C_W;
      const float z = p_C.z();
      if (!(z >= options.min_depth_m && z <= options.max_depth_m)) continue;
      const float inv_z = 1.0f / z;
      const int u = static_cast<int>(std::floor(fx * p_C.x() * inv_z + cx + 0.5f));
      const int v = static_cast<int>(std::floor(fy * p_C.y() * inv_z + cy + 0.5f));
      if (u < 0 || v < 0 || u >= w || v >= h) continue;
      ++chunk.in_view;
      const std::int32_t sp = assignment[static_cast<std::size_t>(v) * w + u];
      if (sp < 0 || static_cast<std::size_t>(sp) >= num_sp || !usable[sp]) continue;
      const Superpixel& o = superpixels[sp];

      // Measured depth along the surfel's own viewing ray: intersection with the superpixel plane.
      const Eigen::Vector3f ray = p_C * inv_z;
      const float denom = o.n_C.dot(ray);
      float z_meas = o.mean_depth_m;
      if (std::abs(denom) > kMinPlaneRayCos * ray.norm()) {
        const float z_plane = o.n_C.dot(o.p_C) / denom;
        if (z_plane > 0.0f) z_meas = z_plane;
      }
      const float tolerance = options.DepthTolerance(z_meas, focal_px);
      const float dz = z - z_meas;
      if (dz < -options.free_space_tolerance_factor * tolerance) {
        if (check_free_space) chunk.free_space.push_back(slots[i]);
        chunk.contradicted.push_back(slots[i]);
        continue;
      }
      if (dz > tolerance) continue;  // behind the measured surface: occluded, no evidence either way
      if (dz < -tolerance || (R_C_W * s.n_W).dot(o.n_C) < cos_gate) {
        chunk.contradicted.push_back(slots[i]);
        continue;
      }
      match[i] = sp;
    }
  });
  for (const ChunkResult& chunk : chunks) {
    out->num_in_view += chunk.in_view;
    out->free_space_violations.insert(out->free_space_violations.end(), chunk.free_space.begin(),
                                      chunk.free_space.end());
    out->contradicted.insert(out->contradicted.end(), chunk.contradicted.begin(),
                             chunk.contradicted.end());
  }
  for (const std::int32_t sp : out->match) {
    if (sp < 0) continue;
    ++out->num_matched;
    if (!out->superpixel_matched[sp]) {
      out->superpixel_matched[sp] = 1;
      ++out->num_matched_superpixels;
    }
  }
}

}  // namespace reefmap
