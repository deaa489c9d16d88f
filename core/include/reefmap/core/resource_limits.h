#pragma once
// Process-wide resource limits: the bounds that turn an absurd but valid input (a sweep of a
// billion runs, 0.1 mm voxels, a million frames, a YAML alias bomb) into an error that names the
// limit and how to raise it, instead of hours of work or an out-of-memory abort.
//
// The command line sets them (`--limit name=value`, an experiment config's `limits:` block);
// library code reads them. Set them before starting work: they are read without locking.

#include <cstddef>
#include <cstdint>

#include "reefmap/core/status.h"

namespace reefmap {

struct ResourceLimits {
  std::size_t max_runs = 10000;             // runs in one experiment matrix (after sweeps × seeds)
  std::size_t max_yaml_nodes = 1000000;     // nodes of one YAML file once aliases are expanded
  double max_map_memory_gb = 8.0;           // map memory of one run: estimated up front, measured
                                            // (resident memory) while mapping
  std::size_t max_generated_frames = 20000; // frames of one generated (or simulated) sequence
  std::size_t max_image_pixels = 16777216;  // width × height of a camera (4096 × 4096)

  // Every limit must be positive (and finite).
  Status Validate() const;
  std::uint64_t max_map_bytes() const {
    return static_cast<std::uint64_t>(max_map_memory_gb * 1024.0 * 1024.0 * 1024.0);
  }
};

// Error when a width × height image is larger than max_image_pixels (the message names the
// limit and how to raise it).
Status CheckImageSizeLimit(long long width, long long height);

// The limits in force (the defaults above until SetResourceLimits is called).
const ResourceLimits& CurrentResourceLimits();
// Replaces the limits in force; throws InputError when `limits` is invalid.
void SetResourceLimits(const ResourceLimits& limits);

}  // namespace reefmap
