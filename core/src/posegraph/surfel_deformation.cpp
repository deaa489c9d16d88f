#include "reefmap/core/posegraph/surfel_deformation.h"

#include <cassert>

namespace reefmap {

std::size_t DeformSurfels(const std::vector<SE3d>& T_W_K_old, const std::vector<SE3d>& T_W_K_new,
                          SurfelMap* map) {
  assert(T_W_K_old.size() == T_W_K_new.size());
  // Corrections are composed in double once per keyframe; surfels only see one float transform.
  std::vector<Eigen::Matrix3f> R(T_W_K_old.size());
  std::vector<Eigen::Vector3f> t(T_W_K_old.size());
  std::vector<std::uint8_t> moves(T_W_K_old.size(), 0);
  for (std::size_t k = 0; k < T_W_K_old.size(); ++k) {
    const SE3d correction = T_W_K_new[k] * Inverse(T_W_K_old[k]);
    R[k] = correction.linear().cast<float>();
    t[k] = correction.translation().cast<float>();
    moves[k] = !correction.isApprox(SE3d::Identity(), 1e-12);
  }
  std::size_t moved = 0;
  map->ForEachLive([&](SurfelSlot, Surfel& s) {
    if (s.keyframe >= moves.size() || !moves[s.keyframe]) return;
    s.p_W = R[s.keyframe] * s.p_W + t[s.keyframe];
    s.n_W = (R[s.keyframe] * s.n_W).normalized();
    ++moved;
  });
  return moved;
}

}  // namespace reefmap
