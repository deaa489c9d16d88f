#pragma once
// A camera trajectory: stamped camera-to-world poses (StampedPose::T is T_W_C). TUM trajectory
// files load with ReadTumTrajectory (io/tum_files.h), which names the file and line of a bad line.

#include <vector>

#include <Eigen/Core>

#include "reefmap/core/geometry/se3.h"
#include "reefmap/datasets/io/tum_files.h"

namespace reefmap {

using Trajectory = std::vector<StampedPose>;

// Camera pose at `eye` looking at `target`, with `image_up_W` pointing up in the image
// (the camera's −y axis is the part of image_up_W orthogonal to the viewing direction).
// `image_up_W` must not be parallel to the viewing direction (programmer error).
SE3d LookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
            const Eigen::Vector3d& image_up_W);

}  // namespace reefmap
