#pragma once
// Simple, obvious reference computations shared by the superpixel tests.

#include <cmath>
#include <vector>

#include "reefmap/core/superpixel/slic_options.h"

namespace reefmap::testing {

// robust_iterations IRLS steps m ← Σw·z / Σw with w = min(1, depth_huber_m / |z − m|), in double.
inline double ReferenceHuberMean(const std::vector<float>& depths, double start,
                                 const SlicOptions& o) {
  double mean = start;
  for (int it = 0; it < o.robust_iterations; ++it) {
    double sw = 0.0, swz = 0.0;
    for (float z : depths) {
      const double r = std::abs(z - mean);
      const double wt = r <= o.depth_huber_m ? 1.0 : o.depth_huber_m / r;
      sw += wt;
      swz += wt * z;
    }
    mean = swz / sw;
  }
  return mean;
}

inline double PlainMean(const std::vector<float>& values) {
  double sum = 0.0;
  for (float v : values) sum += v;
  return sum / values.size();
}

}  // namespace reefmap::testing
