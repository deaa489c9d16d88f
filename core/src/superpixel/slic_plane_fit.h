#pragma once
// The robust plane fit of one superpixel (see FitSuperpixels in slic_steps.h), on native width W
// (slic_lanes.h).
//
// The fit works on the valid-depth members of one superpixel, gathered once into contiguous float
// arrays (PlanePoints) in a pass that also sums the unweighted normal equations and classifies
// the points for the first IRLS round. Every later round is one vectorised pass that classifies
// the points and, only when some have weight w < 1, a second pass that sums their (1 − w) shares:
// the weighted normal equations are the unweighted ones minus those shares, solved in double.
// Rounds stop early at an exact fixed point (FitPlane).

#include <Eigen/Core>

#include <algorithm>
#include <vector>

#include "reefmap/core/superpixel/internal/slic_steps.h"
#include "slic_lanes.h"
#include "slic_member_sums.h"

namespace reefmap::slic_internal {

// Valid-depth members of one superpixel, reused across superpixels by one thread: the pixel
// relative to the members' mean pixel (du, dv), the depth z, its inverse iz, the inlier threshold
// τ(z) and the Huber threshold in inverse depth τ(z)/z².
struct PlanePoints {
  int n = 0;  // the arrays hold at least n + kSlicLanes entries
  const float* z = nullptr;
  std::vector<float> du, dv, iz, tau, huber;
  std::vector<float> deficit;  // 1 − w of the current IRLS round
};

// Sums of the weighted normal equations of 1/z ≈ a·du + b·dv + c.
struct PlaneSums {
  double uu = 0, uv = 0, u = 0, vv = 0, v = 0, one = 0, uz = 0, vz = 0, z = 0;

  PlaneSums operator-(const PlaneSums& o) const {
    return {uu - o.uu,   uv - o.uv, u - o.u,   vv - o.vv, v - o.v,
            one - o.one, uz - o.uz, vz - o.vz, z - o.z};
  }
};

// Σ w·(du², du·dv, du, dv², dv, 1, du·iz, dv·iz, iz) in float lanes, one part of a block at a
// time, added to a PlaneSums in double every kSlicFloatSumBlock points.
template <int W>
struct PlaneAccumulator {
  using F = typename SlicVec<W>::F;
  static constexpr int K = SlicVec<W>::kParts;
  F uu[K] = {}, uv[K] = {}, u[K] = {}, vv[K] = {}, v[K] = {}, one[K] = {}, uz[K] = {}, vz[K] = {},
    z[K] = {};

  REEFMAP_SLIC_INLINE void Add(int part, const F& w, const F& du, const F& dv, const F& iz) {
    const F wu = w * du, wv = w * dv;
    uu[part] += wu * du;
    uv[part] += wu * dv;
    u[part] += wu;
    vv[part] += wv * dv;
    v[part] += wv;
    one[part] += w;
    uz[part] += wu * iz;
    vz[part] += wv * iz;
    z[part] += w * iz;
  }

  REEFMAP_SLIC_INLINE void MoveTo(PlaneSums* sums) {
    sums->uu += SumLanes(uu);
    sums->uv += SumLanes(uv);
    sums->u += SumLanes(u);
    sums->vv += SumLanes(vv);
    sums->v += SumLanes(v);
    sums->one += SumLanes(one);
    sums->uz += SumLanes(uz);
    sums->vz += SumLanes(vz);
    sums->z += SumLanes(z);
    *this = PlaneAccumulator();
  }
};

// The plane sums weighted by `weights` (the deficits of an IRLS round).
template <int W>
REEFMAP_SLIC_INLINE PlaneSums SumPlane(const PlanePoints& p, const float* weights) {
  using F = typename SlicVec<W>::F;
  PlaneSums total;
  PlaneAccumulator<W> lanes;
  for (int begin = 0; begin < p.n; begin += kSlicFloatSumBlock) {
    const int end = std::min(p.n, begin + kSlicFloatSumBlock);
    for (int i = begin; i < end; i += kSlicLanes) {
      for (int part = 0; part < SlicVec<W>::kParts; ++part) {
        const int j = i + part * W;
        // Lanes past the end hold zeros in du, dv and iz (GatherPlanePoints); w = 0 masks them.
        const F w = LaneMask<W>(end - j) ? Load<F>(weights + j) : F{};
        lanes.Add(part, w, Load<F>(p.du.data() + j), Load<F>(p.dv.data() + j),
                  Load<F>(p.iz.data() + j));
      }
    }
    lanes.MoveTo(&total);
  }
  return total;
}

// Solves the symmetric 3×3 normal equations [uu uv u; uv vv v; u v one]·abc = [uz vz z] by
// cofactors. For a positive semi-definite matrix det ≤ uu·vv·one (Hadamard), so a tiny ratio
// means the weighted pixels (nearly) lie on a line and do not determine a plane: false.
inline bool SolvePlane(const PlaneSums& s, Eigen::Vector3d* abc) {
  const double c00 = s.vv * s.one - s.v * s.v, c01 = s.u * s.v - s.uv * s.one,
               c02 = s.uv * s.v - s.u * s.vv;
  const double c11 = s.uu * s.one - s.u * s.u, c12 = s.uv * s.u - s.uu * s.v,
               c22 = s.uu * s.vv - s.uv * s.uv;
  const double det = s.uu * c00 + s.uv * c01 + s.u * c02;
  if (!(det > 1e-9 * s.uu * s.vv * s.one)) return false;
  const Eigen::Vector3d solution(c00 * s.uz + c01 * s.vz + c02 * s.z,
                                 c01 * s.uz + c11 * s.vz + c12 * s.z,
                                 c02 * s.uz + c12 * s.vz + c22 * s.z);
  if (!solution.allFinite()) return false;
  *abc = solution / det;
  return true;
}

// Huber deficits 1 − min(1, τ_i/|r_i|) of the residuals r_i = a·du_i + b·dv_i + c − iz_i from
// the plane (a, b, c) into p.deficit. Returns how many points have |r_i| > τ_i (τ_i = p.huber[i],
// in inverse depth).
template <int W>
REEFMAP_SLIC_INLINE int HuberDeficits(float a, float b, float c, PlanePoints* p) {
  using V = SlicVec<W>;
  using F = typename V::F;
  constexpr int K = V::kParts;
  typename V::I outliers[K] = {};
  for (int i = 0; i < p->n; i += kSlicLanes) {
    for (int k = 0; k < K; ++k) {
      const int j = i + k * W;
      const F residual = Abs(a * Load<F>(p->du.data() + j) + b * Load<F>(p->dv.data() + j) + c -
                             Load<F>(p->iz.data() + j));
      const F huber = Load<F>(p->huber.data() + j);
      // For inliers huber / residual ≥ 1 (or +inf at 0), and the select discards it.
      const typename V::I outlier = LaneMask<W>(p->n - j) & (residual > huber);
      Store(outlier ? 1.0f - huber / residual : F{}, p->deficit.data() + j);
      outliers[k] -= outlier;
    }
  }
  return static_cast<int>(SumLanes(outliers));
}

// Marks (deficit 1) the points farther than τ(z) from the plane 1/z = a·du + b·dv + c, whose
// normal N = PlaneFrame::Normal(abc) has norm plane_norm: the point-to-plane distance is
// |z·(a·du + b·dv + c) − 1| / |N|. Returns how many there are.
template <int W>
REEFMAP_SLIC_INLINE int PlaneOutliers(const Eigen::Vector3d& abc, double plane_norm,
                                      PlanePoints* p) {
  using V = SlicVec<W>;
  using F = typename V::F;
  constexpr int K = V::kParts;
  const float a = static_cast<float>(abc.x()), b = static_cast<float>(abc.y()),
              c = static_cast<float>(abc.z()), norm = static_cast<float>(plane_norm);
  typename V::I outliers[K] = {};
  for (int i = 0; i < p->n; i += kSlicLanes) {
    for (int k = 0; k < K; ++k) {
      const int j = i + k * W;
      const F predicted = a * Load<F>(p->du.data() + j) + b * Load<F>(p->dv.data() + j) + c;
      const F distance = Abs(Load<F>(p->z + j) * predicted - 1.0f);
      const typename V::I outlier =
          LaneMask<W>(p->n - j) & (distance > Load<F>(p->tau.data() + j) * norm);
      Store(outlier ? Splat<F>(1.0f) : F{}, p->deficit.data() + j);
      outliers[k] -= outlier;
    }
  }
  return static_cast<int>(SumLanes(outliers));
}

// Gathers the n valid members starting at `first` into `p`, relative to their mean pixel, and in
// the same pass takes the unweighted sums of the normal equations and the first IRLS round: Huber
// deficits of 1/z from c = 1/mean depth. Returns that round's outlier count.
template <int W>
REEFMAP_SLIC_INLINE int GatherPlanePoints(const SlicMembers& members, int first, int n,
                                          float mean_u, float mean_v, float c,
                                          const SlicOptions& options, PlanePoints* p,
                                          PlaneSums* unweighted) {
  using V = SlicVec<W>;
  using F = typename V::F;
  using I = typename V::I;
  constexpr int K = V::kParts;
  p->n = n;
  for (std::vector<float>* v : {&p->du, &p->dv, &p->iz, &p->tau, &p->huber, &p->deficit}) {
    if (static_cast<int>(v->size()) < n + kSlicLanes) v->resize(n + kSlicLanes);
  }
  p->z = members.depth_m.data() + first;
  const float base = options.plane_inlier_base_m, quadratic = options.plane_inlier_quadratic_per_m;
  I outliers[K] = {};
  *unweighted = PlaneSums();
  PlaneAccumulator<W> lanes;
  for (int begin = 0; begin < n; begin += kSlicFloatSumBlock) {
    const int end = std::min(n, begin + kSlicFloatSumBlock);
    for (int i = begin; i < end; i += kSlicLanes) {
      for (int part = 0; part < K; ++part) {
        const int j = i + part * W;
        // Lanes past n read the next members (or padding, possibly without depth); they are
        // stored as 0 so that later rounds never carry inf or NaN into a sum.
        const I in = LaneMask<W>(end - j);
        const F z = Load<F>(p->z + j);
        const F tau = in ? base + quadratic * z * z : F{};
        const F iz = in ? 1.0f / z : F{};
        const F huber = tau * iz * iz;
        const typename V::U xy = Load<typename V::U>(members.xy.data() + first + j);
        const F du = in ? ToFloat<W>(xy & 0xffffu) - mean_u : F{};
        const F dv = in ? ToFloat<W>(xy >> 16) - mean_v : F{};
        Store(du, p->du.data() + j);
        Store(dv, p->dv.data() + j);
        Store(iz, p->iz.data() + j);
        Store(tau, p->tau.data() + j);
        Store(huber, p->huber.data() + j);
        lanes.Add(part, in ? Splat<F>(1.0f) : F{}, du, dv, iz);
        const F residual = Abs(c - iz);
        const I outlier = in & (residual > huber);
        Store(outlier ? 1.0f - huber / residual : F{}, p->deficit.data() + j);
        outliers[part] -= outlier;
      }
    }
    lanes.MoveTo(unweighted);
  }
  return static_cast<int>(SumLanes(outliers));
}

// The plane of one IRLS round: the unweighted sums minus the deficit shares of the round's
// `outliers` points (p.deficit). (A function, not a lambda: lambdas do not take the instruction
// set of the function they are written in, and this one holds lane loops.)
template <int W>
REEFMAP_SLIC_INLINE bool SolveRound(const PlanePoints& p, const PlaneSums& unweighted, int outliers,
                                    Eigen::Vector3d* abc) {
  if (outliers == 0) return SolvePlane(unweighted, abc);
  return SolvePlane(unweighted - SumPlane<W>(p, p.deficit.data()), abc);
}

// Maps the fit 1/z = a·(u − ū) + b·(v − v̄) + c to the plane N·p = 1: with u = fx·x/z + cx and
// v = fy·y/z + cy, N·ray(u, v) equals the predicted inverse depth at (u, v).
struct PlaneFrame {
  double fx, fy, cx, cy, mean_u, mean_v;

  Eigen::Vector3d Normal(const Eigen::Vector3d& abc) const {
    return {abc.x() * fx, abc.y() * fy,
            abc.x() * (cx - mean_u) + abc.y() * (cy - mean_v) + abc.z()};
  }
};

// The plane of the IRLS schedule of slic_steps.h in the (du, dv) parametrisation, given the
// unweighted sums and the first round (weighted by the distance to the mean depth) from
// GatherPlanePoints: robust_iterations rounds weighted by the distance to the previous plane,
// then a least-squares refit on the inliers. False when the points do not determine a plane.
// `inliers` receives the final inlier count.
//
// Exact shortcut: a round without outliers returns the unweighted solution U; when its input was
// U already, every later Huber round would return U again, so they are skipped.
template <int W>
REEFMAP_SLIC_INLINE bool FitPlane(const PlaneFrame& frame, const PlaneSums& unweighted,
                                  int first_round_outliers, int robust_iterations, PlanePoints* p,
                                  Eigen::Vector3d* abc_out, int* inliers) {
  Eigen::Vector3d abc;
  int outliers = first_round_outliers;
  if (!SolveRound<W>(*p, unweighted, outliers, &abc)) return false;
  bool at_unweighted = outliers == 0;
  for (int it = 0; it < robust_iterations; ++it) {
    outliers = HuberDeficits<W>(static_cast<float>(abc.x()), static_cast<float>(abc.y()),
                                static_cast<float>(abc.z()), p);
    if (outliers == 0 && at_unweighted) break;
    if (!SolveRound<W>(*p, unweighted, outliers, &abc)) return false;
    at_unweighted = outliers == 0;
  }

  // Huber still lets every outlier pull by τ; a last least-squares refit on the inliers removes
  // that bias (skipped when fewer than three are inliers or they do not determine a plane).
  outliers = PlaneOutliers<W>(abc, frame.Normal(abc).norm(), p);
  *inliers = p->n - outliers;
  // Without outliers the refit of U is U.
  Eigen::Vector3d refit = abc;
  const bool refit_changes = p->n - outliers >= 3 && !(outliers == 0 && at_unweighted) &&
                             SolveRound<W>(*p, unweighted, outliers, &refit) && refit != abc;
  if (refit_changes) {
    abc = refit;
    *inliers = p->n - PlaneOutliers<W>(abc, frame.Normal(abc).norm(), p);
  }
  *abc_out = abc;
  return true;
}

}  // namespace reefmap::slic_internal
