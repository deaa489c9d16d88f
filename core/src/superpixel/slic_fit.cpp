// Per-superpixel statistics and the robust plane fit (see FitSuperpixels in slic_steps.h).

#include <Eigen/Core>

#include <algorithm>
#include <cmath>

#include "reefmap/core/superpixel/slic_steps.h"

namespace reefmap {
namespace {

// Valid-depth members of one superpixel, reused across superpixels by one thread.
struct FitScratch {
  std::vector<float> depth;
  std::vector<double> u, v;       // pixel relative to the valid members' mean pixel
  std::vector<double> inv_depth;  // 1 / z
  std::vector<double> huber;      // τ(z) / z², the Huber threshold in inverse depth
  std::vector<double> threshold;  // τ(z), metres
};

enum class Weighting {
  kToMeanDepth,   // Huber on 1/z − 1/mean depth (first round)
  kToPlane,       // Huber on the inverse-depth residual to the previous plane
  kPlaneInliers,  // 1 for points within τ(z) of the previous plane, else 0
};

// Sums of the weighted normal equations of 1/z ≈ a·u + b·v + c.
struct PlaneSums {
  double uu = 0, uv = 0, u = 0, vv = 0, v = 0, one = 0, uz = 0, vz = 0, z = 0;

  void Add(double w, double pu, double pv, double iz) {
    const double wu = w * pu, wv = w * pv;
    uu += wu * pu;
    uv += wu * pv;
    u += wu;
    vv += wv * pv;
    v += wv;
    one += w;
    uz += wu * iz;
    vz += wv * iz;
    z += w * iz;
  }
};

PlaneSums UnweightedSums(const FitScratch& s, int n) {
  PlaneSums sums;
  for (int i = 0; i < n; ++i) sums.Add(1.0, s.u[i], s.v[i], s.inv_depth[i]);
  return sums;
}

// One IRLS round: weights from the previous estimate `abc` (see Weighting), then the weighted
// least squares of 1/z ≈ a·u + b·v + c. The weighted sums are the unweighted ones minus the
// (1 − w) shares of the points with w < 1, which are few, so a round costs little more than the
// residuals. False when the weighted pixels do not determine a plane (e.g. all on one line), or
// for kPlaneInliers when fewer than three are inliers.
bool FitRound(const FitScratch& s, int n, const PlaneSums& unweighted, Weighting weighting,
              double inv_mean_depth, double plane_norm, Eigen::Vector3d* abc) {
  PlaneSums deficit;
  int outliers = 0;
  const Eigen::Vector3d c = *abc;
  for (int i = 0; i < n; ++i) {
    const double u = s.u[i], v = s.v[i], iz = s.inv_depth[i];
    if (weighting == Weighting::kPlaneInliers) {
      const double predicted = c.x() * u + c.y() * v + c.z();
      // Point-to-plane distance |z·predicted − 1| / |N| against τ(z).
      if (std::abs(s.depth[i] * predicted - 1.0) > s.threshold[i] * plane_norm) {
        deficit.Add(1.0, u, v, iz);
        ++outliers;
      }
    } else {
      const double residual = weighting == Weighting::kToMeanDepth
                                  ? iz - inv_mean_depth
                                  : c.x() * u + c.y() * v + c.z() - iz;
      const double a = std::abs(residual);
      if (a > s.huber[i]) deficit.Add(1.0 - s.huber[i] / a, u, v, iz);
    }
  }
  if (weighting == Weighting::kPlaneInliers && n - outliers < 3) return false;
  const double suu = unweighted.uu - deficit.uu, suv = unweighted.uv - deficit.uv;
  const double su = unweighted.u - deficit.u, svv = unweighted.vv - deficit.vv;
  const double sv = unweighted.v - deficit.v, s1 = unweighted.one - deficit.one;
  const double suz = unweighted.uz - deficit.uz, svz = unweighted.vz - deficit.vz;
  const double sz = unweighted.z - deficit.z;
  // Symmetric 3×3 normal equations [suu suv su; suv svv sv; su sv s1]·abc = [suz svz sz] by
  // cofactors. For a positive semi-definite matrix det ≤ suu·svv·s1 (Hadamard), so a tiny ratio
  // means the weighted pixels (nearly) lie on a line and do not determine a plane.
  const double c00 = svv * s1 - sv * sv, c01 = su * sv - suv * s1, c02 = suv * sv - su * svv;
  const double c11 = suu * s1 - su * su, c12 = suv * su - suu * sv, c22 = suu * svv - suv * suv;
  const double det = suu * c00 + suv * c01 + su * c02;
  if (!(det > 1e-9 * suu * svv * s1)) return false;
  const Eigen::Vector3d solution(c00 * suz + c01 * svz + c02 * sz, c01 * suz + c11 * svz + c12 * sz,
                                 c02 * suz + c12 * svz + c22 * sz);
  if (!solution.allFinite()) return false;
  *abc = solution / det;
  return true;
}

Superpixel FitOne(int k, const SlicPlanes& planes, const SlicMembers& members,
                  const SlicSeed& seed, const PinholeCamera& camera, const SlicOptions& options,
                  FitScratch* s) {
  Superpixel sp;
  const int first = members.offsets[k];
  const int count = members.offsets[k + 1] - first;
  if (count == 0) return sp;
  const int width = planes.width;
  s->depth.resize(count);
  s->u.resize(count);
  s->v.resize(count);
  double sum_u = 0, sum_v = 0, sum_i = 0, sum_r = 0, sum_g = 0, sum_b = 0;
  double sum_valid_u = 0, sum_valid_v = 0, sum_z = 0;
  int n = 0;
  for (int i = first; i < first + count; ++i) {
    const int x = members.x[i], y = members.y[i];
    const std::size_t p = static_cast<std::size_t>(y) * width + x;
    sum_u += x;
    sum_v += y;
    sum_i += planes.intensity_feature[p];
    const std::uint8_t* c = planes.rgb.ptr<std::uint8_t>(y) + 3 * x;
    sum_r += c[0];
    sum_g += c[1];
    sum_b += c[2];
    const float z = planes.depth_m[p];
    if (z > 0.0f) {
      s->depth[n] = z;
      s->u[n] = x;
      s->v[n] = y;
      ++n;
      sum_valid_u += x;
      sum_valid_v += y;
      sum_z += z;
    }
  }
  sp.num_pixels = static_cast<std::uint32_t>(count);
  sp.num_valid_depth = static_cast<std::uint32_t>(n);
  sp.centre_px = Eigen::Vector2f(static_cast<float>(sum_u / count), static_cast<float>(sum_v / count));
  sp.mean_intensity = static_cast<float>(sum_i / count / planes.scales.intensity);
  sp.r = static_cast<std::uint8_t>(std::lround(sum_r / count));
  sp.g = static_cast<std::uint8_t>(std::lround(sum_g / count));
  sp.b = static_cast<std::uint8_t>(std::lround(sum_b / count));
  if (n == 0) return sp;
  sp.mean_depth_m =
      HuberMeanDepth(s->depth.data(), n, seed.has_depth ? seed.depth_m : sum_z / n, options);
  if (n < options.min_valid_depth_pixels) return sp;

  const double mean_u = sum_valid_u / n, mean_v = sum_valid_v / n;
  s->inv_depth.resize(n);
  s->huber.resize(n);
  s->threshold.resize(n);
  for (int i = 0; i < n; ++i) {
    const double z = s->depth[i];
    const double iz = 1.0 / z;
    s->u[i] -= mean_u;
    s->v[i] -= mean_v;
    s->inv_depth[i] = iz;
    s->threshold[i] = options.plane_inlier_base_m + options.plane_inlier_quadratic_per_m * z * z;
    s->huber[i] = s->threshold[i] * iz * iz;
  }
  // With u = fx·x/z + cx, v = fy·y/z + cy the fit 1/z = a(u − ū) + b(v − v̄) + c is the plane
  // N·p = 1, and N·ray(u, v) equals the predicted inverse depth at (u, v).
  auto plane_of = [&](const Eigen::Vector3d& c) {
    return Eigen::Vector3d(c.x() * camera.fx, c.y() * camera.fy,
                           c.x() * (camera.cx - mean_u) + c.y() * (camera.cy - mean_v) + c.z());
  };
  const double inv_mean_depth = 1.0 / sp.mean_depth_m;
  const PlaneSums unweighted = UnweightedSums(*s, n);
  Eigen::Vector3d abc = Eigen::Vector3d::Zero();
  if (!FitRound(*s, n, unweighted, Weighting::kToMeanDepth, inv_mean_depth, 0.0, &abc)) return sp;
  for (int it = 0; it < options.robust_iterations; ++it) {
    if (!FitRound(*s, n, unweighted, Weighting::kToPlane, inv_mean_depth, 0.0, &abc)) return sp;
  }
  // Huber still lets every outlier pull by τ; a last least-squares refit on the inliers removes
  // that bias (skipped when the inliers do not determine a plane).
  FitRound(*s, n, unweighted, Weighting::kPlaneInliers, inv_mean_depth, plane_of(abc).norm(),
           &abc);
  const Eigen::Vector3d N = plane_of(abc);
  const double N_norm = N.norm();
  if (!(N_norm > 0.0)) return sp;
  sp.n_C = (-N / N_norm).cast<float>();  // faces the camera: the origin has N·p = 0 < 1
  int inliers = 0;
  for (int i = 0; i < n; ++i) {
    const double predicted = abc.x() * s->u[i] + abc.y() * s->v[i] + abc.z();
    inliers += std::abs(s->depth[i] * predicted - 1.0) <= s->threshold[i] * N_norm;
  }
  sp.inlier_ratio = static_cast<float>(static_cast<double>(inliers) / n);

  const double inv_fx = 1.0 / camera.fx, inv_fy = 1.0 / camera.fy;
  auto ray = [&](double u, double v) {
    return Eigen::Vector3d((u - camera.cx) * inv_fx, (v - camera.cy) * inv_fy, 1.0);
  };
  const Eigen::Vector3d centre_ray = ray(sp.centre_px.x(), sp.centre_px.y());
  const double view_cos = N.dot(centre_ray) / (N_norm * centre_ray.norm());
  sp.view_cos = static_cast<float>(view_cos);
  if (!(view_cos >= options.min_view_cos)) return sp;
  const Eigen::Vector3d p_C = centre_ray / N.dot(centre_ray);
  sp.p_C = p_C.cast<float>();

  // A pixel row maps to a line on the plane, along which the distance to p_C has no interior
  // maximum, so only the first and last member of each row (members are row-major) can be the
  // farthest.
  double radius_sq = 0.0;
  const double min_cos_N = options.min_view_cos * N_norm;
  auto consider = [&](int i) {
    const Eigen::Vector3d r = ray(members.x[i], members.y[i]);
    const double ray_dot_N = N.dot(r);
    if (!(ray_dot_N >= min_cos_N * r.norm())) return;
    radius_sq = std::max(radius_sq, (r / ray_dot_N - p_C).squaredNorm());
  };
  const int end = first + count;
  for (int i = first; i < end;) {
    int last = i;
    while (last + 1 < end && members.y[last + 1] == members.y[i]) ++last;
    consider(i);
    if (last != i) consider(last);
    i = last + 1;
  }
  sp.radius_m = static_cast<float>(std::sqrt(radius_sq));
  sp.valid = sp.inlier_ratio >= options.min_inlier_ratio && sp.p_C.allFinite() &&
             sp.n_C.allFinite() && sp.radius_m > 0.0f;
  return sp;
}

}  // namespace

std::vector<Superpixel> FitSuperpixels(const SlicPlanes& planes, const SlicMembers& members,
                                       const std::vector<SlicSeed>& seeds,
                                       const PinholeCamera& camera, const SlicOptions& options) {
  const int num_seeds = static_cast<int>(seeds.size());
  std::vector<Superpixel> superpixels(num_seeds);
#pragma omp parallel num_threads(SlicThreadCount(options))
  {
    FitScratch scratch;
#pragma omp for schedule(static)
    for (int k = 0; k < num_seeds; ++k) {
      superpixels[k] = FitOne(k, planes, members, seeds[k], camera, options, &scratch);
    }
  }
  return superpixels;
}

}  // namespace reefmap
