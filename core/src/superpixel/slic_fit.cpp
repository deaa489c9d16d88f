// Per-superpixel statistics and the surfel geometry (see FitSuperpixels in slic_steps.h); the
// plane itself is fitted in slic_plane_fit.h.

#include <Eigen/Core>

#include <algorithm>
#include <cmath>

#include "reefmap/core/parallelism.h"
#include "reefmap/core/superpixel/internal/slic_steps.h"
#include "slic_lanes.h"
#include "slic_member_sums.h"
#include "slic_plane_fit.h"

namespace reefmap {

using namespace slic_internal;  // this module's internal headers

namespace {
// Largest squared distance from p_C to where a member pixel's ray meets the plane N·p = 1, over
// the rays meeting it with a cosine of at least min_view_cos (without a square root:
// N·r ≥ min_cos·|N|·|r| ⇔ N·r > 0 and (N·r)² ≥ (min_cos·|N|)²·|r|²).
template <int W>
REEFMAP_SLIC_INLINE float RadiusSq(const SlicMembers& members, int first, int count,
                                   const PinholeCamera& camera, const Eigen::Vector3d& N,
                                   const Eigen::Vector3d& p_C, double min_view_cos) {
  using V = SlicVec<W>;
  using F = typename V::F;
  const float cx = static_cast<float>(camera.cx), cy = static_cast<float>(camera.cy);
  const float inv_fx = static_cast<float>(1.0 / camera.fx);
  const float inv_fy = static_cast<float>(1.0 / camera.fy);
  const float nx = static_cast<float>(N.x()), ny = static_cast<float>(N.y()),
              nz = static_cast<float>(N.z());
  const float px = static_cast<float>(p_C.x()), py = static_cast<float>(p_C.y()),
              pz = static_cast<float>(p_C.z());
  const float min_cos_sq = static_cast<float>(min_view_cos * min_view_cos * N.squaredNorm());
  F best = {};
  for (int i = 0; i < count; i += W) {
    const typename V::U xy = Load<typename V::U>(members.xy.data() + first + i);
    const F rx = (ToFloat<W>(xy & 0xffffu) - cx) * inv_fx;
    const F ry = (ToFloat<W>(xy >> 16) - cy) * inv_fy;
    const F dot = nx * rx + ny * ry + nz;
    const typename V::I well_conditioned =
        (dot > 0.0f) & (dot * dot >= min_cos_sq * (rx * rx + ry * ry + 1.0f));
    const F t = 1.0f / dot;  // the ray r meets the plane at r·t
    const F ex = rx * t - px, ey = ry * t - py, ez = t - pz;
    const F d2 = ex * ex + ey * ey + ez * ez;
    best = (LaneMask<W>(count - i) & well_conditioned & (d2 > best)) ? d2 : best;
  }
  float radius_sq = 0.0f;
  for (int l = 0; l < W; ++l) radius_sq = std::max(radius_sq, best[l]);
  return radius_sq;
}

// Σx and Σy of members [first, first + count) (exact).
template <int W>
REEFMAP_SLIC_INLINE void SumPixels(const SlicMembers& members, int first, int count, double* x,
                                   double* y) {
  using V = SlicVec<W>;
  using U = typename V::U;
  constexpr int K = V::kParts;
  // A logical lane adds at most 2^15 coordinates below 2^16 (a window has at most 2^18 pixels).
  U sx[K] = {}, sy[K] = {};
  for (int i = 0; i < count; i += kSlicLanes) {
    for (int k = 0; k < K; ++k) {
      const int j = i + k * W;
      const U xy =
          reinterpret_cast<U>(LaneMask<W>(count - j)) & Load<U>(members.xy.data() + first + j);
      sx[k] += xy & 0xffffu;
      sy[k] += xy >> 16;
    }
  }
  *x = static_cast<double>(SumLanes(sx));
  *y = static_cast<double>(SumLanes(sy));
}

// round(sum / count) for sum ≥ 0, count > 0, halves up (as std::lround does for them).
std::uint8_t RoundedMean(std::int64_t sum, int count) {
  return static_cast<std::uint8_t>((2 * sum + count) / (2 * std::int64_t{count}));
}

// Centre, colour, intensity, depth counts and mean depth of superpixel k.
template <int W>
REEFMAP_SLIC_INLINE void FitStatistics(int k, const SlicMembers& members, const SlicSeed& seed,
                                       const SlicOptions& options, Superpixel* sp, double* valid_x,
                                       double* valid_y) {
  const int first = members.offsets[k];
  const int count = members.offsets[k + 1] - first;
  const int n = members.num_valid[k];
  double missing_x, missing_y;
  SumPixels<W>(members, first, n, valid_x, valid_y);
  SumPixels<W>(members, first + n, count - n, &missing_x, &missing_y);
  sp->num_pixels = static_cast<std::uint32_t>(count);
  sp->num_valid_depth = static_cast<std::uint32_t>(n);
  sp->centre_px = Eigen::Vector2f(static_cast<float>((*valid_x + missing_x) / count),
                                  static_cast<float>((*valid_y + missing_y) / count));
  const std::int64_t* colour = members.colour_sum.data() + 3 * static_cast<std::size_t>(k);
  // The grey value is linear in the colour, so the mean grey value is that of the mean colour
  // (from exact sums, where the per-pixel feature is rounded to float).
  sp->mean_intensity =
      static_cast<float>((kGreyR * colour[0] + kGreyG * colour[1] + kGreyB * colour[2]) / count);
  sp->r = RoundedMean(colour[0], count);
  sp->g = RoundedMean(colour[1], count);
  sp->b = RoundedMean(colour[2], count);
  if (n == 0) return;
  const float* depths = members.depth_m.data() + first;
  const DepthSums depth_sums = SumDepths<W>(depths, n);
  const double start = seed.has_depth ? seed.depth_m : depth_sums.sum / n;
  sp->mean_depth_m =
      static_cast<float>(HuberMean(ContiguousDepths<W>{depths, n}, n, depth_sums, start,
                                   options.depth_huber_m, options.robust_iterations));
}

// Plane, normal, view cosine, surface point, radius and validity of superpixel k, whose valid
// members sum to (valid_x, valid_y).
template <int W>
REEFMAP_SLIC_INLINE void FitSurface(int k, const SlicMembers& members, double valid_x,
                                    double valid_y, const PinholeCamera& camera,
                                    const SlicOptions& options, PlanePoints* points,
                                    Superpixel* sp) {
  const int first = members.offsets[k];
  const int n = members.num_valid[k];
  // The points are taken relative to the mean pixel rounded to float, and the plane maps back
  // from that same mean.
  const float mean_u = static_cast<float>(valid_x / n), mean_v = static_cast<float>(valid_y / n);
  const PlaneFrame frame{camera.fx, camera.fy, camera.cx, camera.cy, mean_u, mean_v};
  PlaneSums unweighted;
  const int first_round_outliers = GatherPlanePoints<W>(members, first, n, mean_u, mean_v,
                                                        static_cast<float>(1.0 / sp->mean_depth_m),
                                                        options, points, &unweighted);
  Eigen::Vector3d abc;
  int inliers = 0;
  if (!FitPlane<W>(frame, unweighted, first_round_outliers, options.robust_iterations, points, &abc,
                   &inliers)) {
    return;
  }
  const Eigen::Vector3d N = frame.Normal(abc);
  const double N_norm = N.norm();
  if (!(N_norm > 0.0)) return;
  sp->n_C = (-N / N_norm).cast<float>();  // faces the camera: the origin has N·p = 0 < 1
  sp->inlier_ratio = static_cast<float>(static_cast<double>(inliers) / n);

  const Eigen::Vector3d centre_ray((sp->centre_px.x() - camera.cx) / camera.fx,
                                   (sp->centre_px.y() - camera.cy) / camera.fy, 1.0);
  const double view_cos = N.dot(centre_ray) / (N_norm * centre_ray.norm());
  sp->view_cos = static_cast<float>(view_cos);
  if (!(view_cos >= options.min_view_cos)) return;
  const Eigen::Vector3d p_C = centre_ray / N.dot(centre_ray);
  sp->p_C = p_C.cast<float>();
  const int count = members.offsets[k + 1] - first;
  sp->radius_m =
      std::sqrt(RadiusSq<W>(members, first, count, camera, N, p_C, options.min_view_cos));
  sp->valid = sp->inlier_ratio >= options.min_inlier_ratio && sp->p_C.allFinite() &&
              sp->n_C.allFinite() && sp->radius_m > 0.0f;
}

template <int W>
REEFMAP_SLIC_INLINE Superpixel FitOne(int k, const SlicMembers& members, const SlicSeed& seed,
                                      const PinholeCamera& camera, const SlicOptions& options,
                                      PlanePoints* points) {
  Superpixel sp;
  if (members.offsets[k + 1] == members.offsets[k]) return sp;
  double valid_x = 0.0, valid_y = 0.0;
  FitStatistics<W>(k, members, seed, options, &sp, &valid_x, &valid_y);
  if (members.num_valid[k] >= options.min_valid_depth_pixels) {
    FitSurface<W>(k, members, valid_x, valid_y, camera, options, points, &sp);
  }
  return sp;
}

Superpixel FitOneBaseline(int k, const SlicMembers& members, const SlicSeed& seed,
                          const PinholeCamera& camera, const SlicOptions& options,
                          PlanePoints* points) {
  return FitOne<4>(k, members, seed, camera, options, points);
}

#if REEFMAP_SLIC_HAVE_AVX2
REEFMAP_SLIC_AVX2 Superpixel FitOneAvx2(int k, const SlicMembers& members, const SlicSeed& seed,
                                        const PinholeCamera& camera, const SlicOptions& options,
                                        PlanePoints* points) {
  return FitOne<8>(k, members, seed, camera, options, points);
}
#endif

}  // namespace

void FitSuperpixels(const SlicMembers& members, const std::vector<SlicSeed>& seeds,
                    const PinholeCamera& camera, const SlicOptions& options,
                    std::vector<Superpixel>* superpixels) {
  const int num_seeds = static_cast<int>(seeds.size());
  superpixels->resize(num_seeds);
  auto* fit_one = FitOneBaseline;
#if REEFMAP_SLIC_HAVE_AVX2
  if (SlicUseAvx2(options.use_avx2)) fit_one = FitOneAvx2;
#endif
ParallelForChunks(0, num_seeds, kSlicSeedGrain, SlicThreadCount(options),
                    [&](int first, int last) {
                      PlanePoints points;
                      for (int k = first; k < last; ++k) {
                        (*superpixels)[k] = fit_one(k, members, seeds[k], camera, options, &points);
                      }
                    });
}

std::vector<Superpixel> FitSuperpixels(const SlicMembers& members,
                                       const std::vector<SlicSeed>& seeds,
                                       const PinholeCamera& camera, const SlicOptions& options) {
  std::vector<Superpixel> superpixels;
  FitSuperpixels(members, seeds, camera, options, &superpixels);
  return superpixels;
}

}  // namespace reefmap
