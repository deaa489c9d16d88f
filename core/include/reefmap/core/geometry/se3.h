#pragma once
// SE(3) helpers on Eigen.
//
// Naming: T_A_B maps points from frame B into frame A (p_A = T_A_B · p_B), so
// T_A_C = T_A_B · T_B_C. T_W_C is the camera-to-world pose, T_W_K a keyframe's pose.
// Camera frame: z forward along the optical axis, x along image u, y along image v
// (for a negative fy, y points against v).

#include <array>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace reefmap {

using SE3d = Eigen::Isometry3d;

// T_A_C = T_A_B · T_B_C.
inline SE3d Compose(const SE3d& T_A_B, const SE3d& T_B_C) { return T_A_B * T_B_C; }

// T_B_A from T_A_B, using the orthonormality of the rotation (no general matrix inverse).
SE3d Inverse(const SE3d& T_A_B);

// Pose at fraction alpha ∈ [0, 1] between T0 and T1: spherical linear interpolation of the
// rotation (shortest arc) and linear interpolation of the translation.
SE3d Interpolate(const SE3d& T0, const SE3d& T1, double alpha);

// Builds a pose from TUM order (tx ty tz qx qy qz qw). The quaternion is normalised; callers
// that must reject non-unit quaternions check QuaternionNormError first.
SE3d FromTum(double tx, double ty, double tz, double qx, double qy, double qz, double qw);
SE3d FromTum(const std::array<double, 7>& tum);

// TUM order (tx ty tz qx qy qz qw) with qw ≥ 0.
std::array<double, 7> ToTum(const SE3d& T);

// |‖q‖ − 1| for a quaternion given in TUM order.
double QuaternionNormError(double qx, double qy, double qz, double qw);

// True if every entry of the 4×4 matrix is finite.
bool IsFinite(const SE3d& T);

// Rotation angle of T in radians, in [0, π].
double RotationAngleRad(const SE3d& T);

// Makes the rotation block exactly orthonormal (after many compositions).
SE3d Orthonormalized(const SE3d& T);

// Pose from a rotation matrix and a translation.
SE3d MakeSE3(const Eigen::Matrix3d& R, const Eigen::Vector3d& t);

}  // namespace reefmap
