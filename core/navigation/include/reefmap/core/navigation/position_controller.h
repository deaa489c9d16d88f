#pragma once
// Position controller of the under-actuated AUV (thesis §3.5.5, eqs. 3.4–3.9, after Mohta et
// al. 2017). World frame z up.
//
//   f = Kp·e_pos + Kd·e_vel                                   (3.4)
//   thrust = (R_bwᵀ f)·e₁ = f · b₁,current                     (3.5)  then clamped
//   b₁ = sgn(thrust)·f/‖f‖                                    (3.6)
//   b₂,ref = [0, cos θ, sin θ] with roll θ = 0                 (3.7)
//   b₃ = b₁ × b₂,ref / ‖b₁ × b₂,ref‖                            (3.8)
//   b₂ = b₃ × b₁                                              (3.9)
// R_des = [b₁ b₂ b₃]. Eq. 3.7 fixes b₂,ref to the world y axis, which turns the vehicle upside
// down whenever b₁ points towards −x (b₃ then points down) and is singular when b₁ ∥ y. With
// heading_aligned_roll_reference (default) b₂,ref is the same roll-θ vector rotated about world
// z to the heading of b₁ — identical to eq. 3.7 for heading 0 and keeps the downward camera
// pointing down for every heading. If b₁ is (nearly) vertical, the current heading is used.
// Tilt limit (an actuator limit, like PX4's tilt limit; not in the thesis): b₁'s elevation above
// the horizontal is clamped to ±max_pitch_rad before eqs. 3.7–3.9, so a large depth error does
// not point the vehicle (and its forward camera) straight up or down.
// Thrust sign: eq. 3.6 takes sgn(thrust) of eq. 3.5. When the vehicle must back off from the
// diver while descending, f points backwards and down; its downward part keeps f·b₁ > 0 with the
// nose pitched down, so eq. 3.6 turns the nose round to face backwards, the forward camera loses
// the diver and the vehicle circles (seen at the coral reef's drop-off). With
// ThrustSign::kHorizontalForce (default) the sign comes from the horizontal parts only,
// sgn(f_h · b₁,h) (eq. 3.6's sign when f is nearly vertical): backing off is reverse thrust with
// the nose, and the camera, still towards the diver. kEquation36 is the thesis' rule.

#include <Eigen/Core>
#include <string>

#include "reefmap/core/navigation/auv_model.h"
#include "reefmap/core/status.h"
#include "reefmap/core/enum_names.h"

namespace reefmap {

enum class ThrustSign {
  kEquation36,      // sgn(f · b₁,current) (thesis)
  kHorizontalForce, // sgn(f_h · b₁,current,h); eq. 3.6 when f is nearly vertical (default)
};
template <>
struct EnumNames<ThrustSign> {
  static constexpr const char* kWhat = "thrust_sign";
  static constexpr EnumNameEntry<ThrustSign> kTable[] = {
      {ThrustSign::kEquation36, "equation_3_6"},
      {ThrustSign::kHorizontalForce, "horizontal_force"},
  };
};

struct PositionControllerOptions {
  Eigen::Vector3d kp_Npm{2.0, 2.0, 4.0};       // Kp of eq. 3.4 per world axis, N/m
  Eigen::Vector3d kd_Nspm{2.0, 2.0, 3.0};      // Kd of eq. 3.4 per world axis, N·s/m
  double roll_rad = 0.0;                       // θ of eq. 3.7 (thesis: 0, camera down)
  double max_pitch_rad = 0.5;                  // |elevation of b₁| limit, rad (π/2: no limit)
  bool heading_aligned_roll_reference = true;  // rotate eq. 3.7's b₂ to b₁'s heading (see above)
  double min_force_N = 1e-6;                   // below this ‖f‖ the attitude is held
  ThrustSign thrust_sign = ThrustSign::kHorizontalForce;  // sign of b₁ in eq. 3.6 (see above)

  Status Validate() const;
};

struct PositionControlOutput {
  Eigen::Vector3d force_W = Eigen::Vector3d::Zero();      // f of eq. 3.4
  double thrust_N = 0.0;                                  // eq. 3.5 (before actuator limits)
  Eigen::Matrix3d R_W_des = Eigen::Matrix3d::Identity();  // [b₁ b₂ b₃], eqs. 3.6–3.9
};

// Desired attitude of eqs. 3.6–3.9 for force f, thrust sign and the current attitude (used for
// the heading when b₁ is vertical, and returned when ‖f‖ is below min_force_N).
Eigen::Matrix3d DesiredAttitude(const Eigen::Vector3d& force_W, double thrust_N,
                                const Eigen::Matrix3d& R_W_B,
                                const PositionControllerOptions& options);

PositionControlOutput ComputePositionControl(const Eigen::Vector3d& p_target_W,
                                             const Eigen::Vector3d& v_target_W,
                                             const AuvState& state,
                                             const PositionControllerOptions& options);

}  // namespace reefmap
