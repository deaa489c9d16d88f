#pragma once
// Depth sums and the Huber mean depth, shared by the initial seeds, the seed update and the fit.
// Kernels on native width W (slic_lanes.h); ranges are read in whole blocks of kSlicLanes from
// padded arrays.

#include <algorithm>
#include <limits>

#include "reefmap/core/superpixel/internal/slic_steps.h"
#include "slic_lanes.h"

namespace reefmap::slic_internal {

// Float partial sums stay within ~1e-7 of the exact sum for blocks of this many values per
// logical lane; longer ranges are summed block by block into double.
inline constexpr int kSlicFloatSumBlock = 32 * kSlicLanes;

// Σz, min z and max z of n > 0 depths.
struct DepthSums {
  double sum = 0.0;
  float min = 0.0f, max = 0.0f;
};

template <int W>
REEFMAP_SLIC_INLINE DepthSums SumDepths(const float* z, int n) {
  using V = SlicVec<W>;
  constexpr int K = V::kParts;
  typename V::F lo[K], hi[K];
  for (int k = 0; k < K; ++k) {
    lo[k] = Splat<typename V::F>(std::numeric_limits<float>::infinity());
    hi[k] = -lo[k];
  }
  DepthSums sums;
  for (int begin = 0; begin < n; begin += kSlicFloatSumBlock) {
    const int end = std::min(n, begin + kSlicFloatSumBlock);
    typename V::F sum[K] = {};
    for (int i = begin; i < end; i += kSlicLanes) {
      for (int k = 0; k < K; ++k) {
        const int j = i + k * W;
        const typename V::I in = LaneMask<W>(end - j);
        const typename V::F v = Load<typename V::F>(z + j);
        sum[k] += in ? v : typename V::F{};
        lo[k] = (in & (v < lo[k])) ? v : lo[k];
        hi[k] = (in & (v > hi[k])) ? v : hi[k];
      }
    }
    sums.sum += SumLanes(sum);
  }
  sums.min = lo[0][0];
  sums.max = hi[0][0];
  for (int k = 0; k < K; ++k) {
    for (int l = 0; l < W; ++l) {
      sums.min = std::min(sums.min, lo[k][l]);
      sums.max = std::max(sums.max, hi[k][l]);
    }
  }
  return sums;
}

// Σ(1 − w) and Σ(1 − w)·z of one Huber step (w = min(1, h/|z − m|)).
struct HuberDeficitSums {
  double w = 0.0, wz = 0.0;
};

// 1 − w of depths v from m, in the lanes of `mask`, 0 elsewhere. For inliers huber / residual
// ≥ 1 (or +inf at 0), and the select discards it.
template <int W>
REEFMAP_SLIC_INLINE typename SlicVec<W>::F HuberDeficit(const typename SlicVec<W>::F& v, float m,
                                                        float huber,
                                                        const typename SlicVec<W>::I& mask) {
  const typename SlicVec<W>::F residual = Abs(v - m);
  return (mask & (residual > huber)) ? 1.0f - huber / residual : typename SlicVec<W>::F{};
}

// The depths of a Huber mean as one contiguous, padded array.
template <int W>
struct ContiguousDepths {
  const float* z;
  int n;

  REEFMAP_SLIC_INLINE HuberDeficitSums Deficits(float m, float huber) const {
    using V = SlicVec<W>;
    constexpr int K = V::kParts;
    HuberDeficitSums sums;
    for (int begin = 0; begin < n; begin += kSlicFloatSumBlock) {
      const int end = std::min(n, begin + kSlicFloatSumBlock);
      typename V::F dw[K] = {}, dwz[K] = {};
      for (int i = begin; i < end; i += kSlicLanes) {
        for (int k = 0; k < K; ++k) {
          const int j = i + k * W;
          const typename V::F v = Load<typename V::F>(z + j);
          const typename V::F deficit = HuberDeficit<W>(v, m, huber, LaneMask<W>(end - j));
          dw[k] += deficit;
          dwz[k] += deficit * v;
        }
      }
      sums.w += SumLanes(dw);
      sums.wz += SumLanes(dwz);
    }
    return sums;
  }
};

// Huber mean of n > 0 depths by `iterations` IRLS steps from start_m (see HuberMeanDepth);
// `depths` has a Deficits(m, huber) giving the HuberDeficitSums of one step from m.
//
// One step is m ← Σw·z / Σw with w = min(1, h/|z − m|), written as the plain sums minus the
// (1 − w) shares of the outliers (|z − m| > h); the residuals are taken in float from m rounded to
// float. Two shortcuts give the same result as the full step: when min and max are within h of m
// no depth is an outlier (rounding is monotonic, so no |z − m| exceeds the larger of max − m and
// m − min) and the step is the plain mean; and a step that returns its input is a fixed point,
// so the remaining steps are skipped. On smooth surfaces most superpixels never read their
// depths here.
inline bool HuberWithoutOutliers(const DepthSums& sums, double mean, float huber) {
  const float m = static_cast<float>(mean);
  return sums.max - m <= huber && m - sums.min <= huber;
}

template <typename Depths>
REEFMAP_SLIC_INLINE double HuberMean(const Depths& depths, int n, const DepthSums& sums,
                                     double start_m, float huber, int iterations) {
  double mean = start_m;
  for (int it = 0; it < iterations; ++it) {
    double next;
    if (HuberWithoutOutliers(sums, mean, huber)) {
      next = sums.sum / n;
    } else {
      const HuberDeficitSums deficit = depths.Deficits(static_cast<float>(mean), huber);
      next = (sums.sum - deficit.wz) / (n - deficit.w);
    }
    if (next == mean) break;
    mean = next;
  }
  return mean;
}

}  // namespace reefmap::slic_internal
