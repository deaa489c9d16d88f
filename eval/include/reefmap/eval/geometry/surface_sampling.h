#pragma once
// Uniform random samples of the observed ground-truth surface, for area-weighted completeness
// and class area.

#include <cstddef>
#include <cstdint>
#include <random>
#include <vector>

#include <Eigen/Core>

#include "reefmap/core/status.h"
#include "reefmap/eval/geometry/ground_truth_surface.h"

namespace reefmap {

struct SurfaceSamplingOptions {
  // Samples per m² of observed surface. 5e4 puts samples ~4.5 mm apart, below the smallest
  // completeness threshold (1 cm); the sampling error of a completeness is then at most
  // 0.5 / sqrt(samples), 0.22 % for 1 m² observed.
  double density_per_m2 = 5e4;
  // Upper bound on the sample count (memory); the density is lowered to fit and reported.
  std::size_t max_samples = 4'000'000;

  Status Validate() const;
};

struct SurfaceSamples {
  std::vector<Eigen::Vector3d> points;     // mesh frame
  std::vector<std::uint32_t> triangles;    // triangle each point lies on
  double area_m2 = 0.0;                    // observed area the samples cover
  double density_per_m2 = 0.0;             // effective density (after max_samples)
};

// Draws round(area × density) points, each on a triangle picked with probability proportional
// to its observed area and uniformly within the observed part of it (GroundTruthSurface::
// visibility()), so every sample stands for the same area. Any density works: the observed part
// is a set of sub-triangles, sampled continuously, so a higher density resolves coverage
// finer while the observed region's outline stays at the resolution it was recorded with.
// Deterministic for a given generator state (the conversion to [0, 1) is done here, not by a
// library distribution).
SurfaceSamples SampleObservedSurface(const GroundTruthSurface& ground_truth,
                                     const SurfaceSamplingOptions& options,
                                     std::mt19937_64& rng);

}  // namespace reefmap
