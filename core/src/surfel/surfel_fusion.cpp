#include "reefmap/core/surfel/surfel_fusion.h"

#include <algorithm>
#include <cassert>

namespace reefmap {

FusionCounts FuseAssociatedSurfels(const SurfelAssociation& association,
                                   const SuperpixelImage& image, const SE3d& T_W_C,
                                   KeyframeId keyframe, const SurfelFusionOptions& options,
                                   SurfelMap* map, std::vector<SurfelObservation>* observations) {
  FusionCounts counts;
  const std::vector<SurfelSlot>& slots = map->active_slots();
  assert(association.match.size() == slots.size());
  const Eigen::Matrix3f R_W_C = T_W_C.linear().cast<float>();
  const Eigen::Vector3f t_W_C = T_W_C.translation().cast<float>();

  for (std::size_t i = 0; i < slots.size(); ++i) {
    const std::int32_t sp = association.match[i];
    if (sp < 0) continue;
    const Superpixel& o = image.superpixels[sp];
    Surfel& s = (*map)[slots[i]];
    const Eigen::Vector3f p_W_new = R_W_C * o.p_C + t_W_C;
    const Eigen::Vector3f n_W_new = R_W_C * o.n_C;
    const float w_new = options.ObservationWeight(o.p_C.z());
    const float w_sum = s.weight + w_new;
    s.p_W = (s.p_W * s.weight + p_W_new * w_new) / w_sum;
    const Eigen::Vector3f n = s.n_W * s.weight + n_W_new * w_new;
    const float n_norm = n.norm();
    // Opposite normals of equal weight cancel; the gate prevents it, the fallback keeps it unit.
    s.n_W = n_norm > 1e-6f ? Eigen::Vector3f(n / n_norm) : n_W_new.normalized();
    s.weight = w_sum;
    s.count += 1;
    s.radius_m = std::min(s.radius_m, o.radius_m);
    s.r = o.r;
    s.g = o.g;
    s.b = o.b;
    s.keyframe = keyframe;
    s.last_update_keyframe = keyframe;
    ++counts.fused;
    if (observations) observations->push_back({slots[i], sp, false});
  }

  for (SurfelSlot slot : association.contradicted) {
    Surfel& s = (*map)[slot];
    if (s.contradictions < 255) ++s.contradictions;
  }
  for (SurfelSlot slot : association.free_space_violations) {
    if (options.free_space == FreeSpacePolicy::kRemove) {
      map->Free(slot);
      ++counts.removed_free_space;
    } else if (options.free_space == FreeSpacePolicy::kDownWeight) {
      (*map)[slot].weight *= options.free_space_down_weight_factor;
      ++counts.down_weighted;
    }
  }
  return counts;
}

std::size_t InitialiseSurfels(const SurfelAssociation& association, const SuperpixelImage& image,
                              const SE3d& T_W_C, KeyframeId keyframe,
                              const SurfelFusionOptions& options, SurfelMap* map,
                              std::vector<SurfelObservation>* observations) {
  const Eigen::Matrix3f R_W_C = T_W_C.linear().cast<float>();
  const Eigen::Vector3f t_W_C = T_W_C.translation().cast<float>();
  std::size_t created = 0;
  for (std::size_t i = 0; i < image.superpixels.size(); ++i) {
    if (!association.superpixel_usable[i] || association.superpixel_matched[i]) continue;
    const Superpixel& o = image.superpixels[i];
    Surfel s;
    s.p_W = R_W_C * o.p_C + t_W_C;
    s.n_W = (R_W_C * o.n_C).normalized();
    s.radius_m = o.radius_m;
    s.weight = options.ObservationWeight(o.p_C.z());
    s.count = 1;
    s.keyframe = keyframe;
    s.last_update_keyframe = keyframe;
    s.created_keyframe = keyframe;
    s.r = o.r;
    s.g = o.g;
    s.b = o.b;
    const SurfelSlot slot = map->Allocate(s);
    ++created;
    if (observations) observations->push_back({slot, static_cast<std::int32_t>(i), true});
  }
  return created;
}

}  // namespace reefmap
