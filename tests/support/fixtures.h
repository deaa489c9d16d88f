#pragma once
// Synthetic frames made by the tests themselves (core layer; the TUM RGB-D and ICL-NUIM folder
// writers are in sequence_fixtures.h).

#include <vector>

#include "reefmap/core/class_list.h"
#include "reefmap/core/frame.h"
#include "reefmap/core/geometry/pinhole_camera.h"
#include "reefmap/core/geometry/se3.h"

namespace reefmap::testing {

// Deterministic frame: a gradient rgb, depth of a tilted plane quantised to 1/5000 m (so a PNG
// round trip is exact), labels cycling through `class_ids`, pose on a circle.
Frame MakeSyntheticFrame(const PinholeCamera& camera, std::size_t index, double stamp,
                         const std::vector<std::uint16_t>& class_ids = {});

// Pose of MakeSyntheticFrame at a continuous time t (seconds).
SE3d SyntheticPose(double t);

// A view of the fronto-parallel plane z = depth_m (camera frame) with vertical colour stripes
// `stripe_px` wide, texture for SLIC: frame `index` (stamp 0.1 s per index) at pose T_W_C.
Frame StripedPlaneFrame(const PinholeCamera& camera, float depth_m, int stripe_px,
                        std::size_t index = 0, const SE3d& T_W_C = SE3d::Identity());

ClassList TwoClasses();  // {0 "background", 1 "blue_object"}

// The quickstart camera: a Kinect at half resolution (320×240, f = 262.5 px, centred).
PinholeCamera HalfKinectCamera();

}  // namespace reefmap::testing
