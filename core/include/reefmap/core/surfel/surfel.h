#pragma once
// One surfel of the dense map (thesis §4.3.1: S = [S_p, S_n, S_c, S_w, S_r, S_t, S_i]).
//
// Frames: position and normal are stored in the world frame. Every surfel is attached to one
// keyframe (`keyframe`); when the pose graph moves that keyframe from T_W_K_old to T_W_K_new the
// surfel is moved by T_W_K_new · T_W_K_old⁻¹ (posegraph/surfel_deformation.h). Because a surfel's
// world position was computed from its keyframe's pose, applying that correction is exactly what
// storing it in the keyframe frame would give, without a per-frame transform per keyframe.

#include <cstdint>

#include <Eigen/Core>

namespace reefmap {

// Dense keyframe index (position in the KeyframeGraph), also used as "time" for pruning.
using KeyframeId = std::uint32_t;
inline constexpr KeyframeId kNoKeyframe = 0xFFFFFFFFu;

struct Surfel {
  Eigen::Vector3f p_W = Eigen::Vector3f::Zero();  // S_p: position, world frame, metres
  Eigen::Vector3f n_W = Eigen::Vector3f::Zero();  // S_n: unit normal, world frame
  float radius_m = 0.0f;                          // S_r: disc radius, metres
  float weight = 0.0f;                            // S_w: accumulated fusion weight
  std::uint32_t count = 0;                        // S_t: number of observations fused
  KeyframeId keyframe = kNoKeyframe;              // S_i: keyframe the surfel is attached to
  KeyframeId last_update_keyframe = kNoKeyframe;  // reference keyframe of the last fusion
  KeyframeId created_keyframe = kNoKeyframe;      // reference keyframe at initialisation
  std::uint8_t r = 0, g = 0, b = 0;               // S_c: colour of the latest observation
  // Frames whose measurement contradicted the surfel: it was in view and not occluded at a usable
  // superpixel, yet failed the depth or normal gate (lay in front of the measured surface, or
  // disagreed with its orientation). Saturates at 255; read by the "contradicted" pruning rule.
  std::uint8_t contradictions = 0;
};

}  // namespace reefmap
