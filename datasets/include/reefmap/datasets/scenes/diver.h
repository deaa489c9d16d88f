#pragma once
// A scuba diver in a prone swimming pose, built from capsules and ellipsoids (class "diver").
//
// Diver frame D: origin at the hips, x towards the head, y to the diver's left, z out of the
// back (the tank side). Place it per frame with Renderer::SetDynamicObjectPose(T_W_D).

#include <cstdint>

#include "reefmap/core/status.h"
#include "reefmap/datasets/scenes/scene.h"

namespace reefmap {

struct DiverOptions {
  double height_m = 1.8;            // body length from head to heels, excluding the fins
  std::uint16_t instance_id = 1;    // instance id of every diver triangle (non-zero)
  int segments = 16;                // segments around each capsule and ellipsoid (≥ 6)
  Status Validate() const;
};

// The seed is unused (the diver is fully determined by its options); it keeps the signature of
// every scene builder.
Scene BuildDiver(const DiverOptions& options, std::uint64_t seed);

}  // namespace reefmap
