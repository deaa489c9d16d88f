#include "reefmap/core/navigation/analytic_sensors.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "reefmap/core/option_checks.h"

namespace reefmap {

Status SensorRig::Validate() const {
  REEFMAP_RETURN_IF_ERROR(forward_camera.Validate().WithContext("forward_camera."));
  REEFMAP_RETURN_IF_ERROR(downward_camera.Validate().WithContext("downward_camera."));
  if (!IsFinite(T_B_Cf)) return Status::Error("T_B_Cf must be finite");
  if (!IsFinite(T_B_Cd)) return Status::Error("T_B_Cd must be finite");
  return Status::Ok();
}

Status AnalyticSensorsOptions::Validate() const {
  REEFMAP_RETURN_IF_ERROR(rig.Validate().WithContext("rig."));
  if (downward_stride_px < 1) return Status::Error("downward_stride_px must be >= 1");
  REEFMAP_RETURN_IF_ERROR(Positive(max_range_m, "max_range_m"));
  REEFMAP_RETURN_IF_ERROR(Positive(march_step_m, "march_step_m"));
  REEFMAP_RETURN_IF_ERROR(depth_noise.Validate().WithContext("depth_noise."));
  if (!diver_semi_axes_m.allFinite() || (diver_semi_axes_m.array() <= 0.0).any())
    return Status::Error("diver_semi_axes_m must be > 0");
  if (diver_class_id == background_class_id)
    return Status::Error("diver_class_id must differ from background_class_id");
  return Status::Ok();
}

AnalyticSensors::AnalyticSensors(const AnalyticSensorsOptions& options, TerrainHeightFn terrain,
                                 std::uint64_t seed)
    : options_(options), terrain_(std::move(terrain)), rng_(seed) {}

bool AnalyticSensors::IntersectTerrain(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                                       double max_t, double* t_hit) const {
  // Height of the ray point above the terrain; NaN terrain (none) counts as far above.
  auto gap = [&](double t) {
    const Eigen::Vector3d p = o + t * d;
    const double h = terrain_(p.x(), p.y());
    return std::isnan(h) ? std::numeric_limits<double>::infinity() : p.z() - h;
  };
  // March with steps of half the current height gap (at least march_step_m) along the ray,
  // then bisect the bracketing step. Half-gap steps cannot jump through terrain whose slope is
  // below ~1 for rays within 45° of vertical; grazing rays fall back to march_step_m steps.
  const double inv_len = 1.0 / d.norm();
  double t0 = 0.0;
  double g0 = gap(t0);
  if (!(g0 > 0.0)) return false;  // origin inside the terrain
  while (t0 < max_t) {
    const double vertical = std::abs(d.z()) * inv_len;
    const double stride = vertical > 0.7 && std::isfinite(g0)
                              ? std::max(options_.march_step_m, 0.5 * g0)
                              : options_.march_step_m;
    const double t1 = std::min(t0 + stride * inv_len, max_t);
    const double g1 = gap(t1);
    if (!(g1 > 0.0)) {
      // 12 halvings of a ≤ ~2 m bracket, then a secant step: sub-millimetre.
      double lo = t0, hi = t1, g_lo = g0, g_hi = g1;
      for (int i = 0; i < 12; ++i) {
        const double tm = 0.5 * (lo + hi);
        const double gm = gap(tm);
        if (gm > 0.0) {
          lo = tm;
          g_lo = gm;
        } else {
          hi = tm;
          g_hi = gm;
        }
      }
      const bool secant = std::isfinite(g_lo) && std::isfinite(g_hi) && g_lo - g_hi > 0.0;
      *t_hit = secant ? lo + (hi - lo) * g_lo / (g_lo - g_hi) : 0.5 * (lo + hi);
      return true;
    }
    t0 = t1;
    g0 = g1;
  }
  return false;
}

void AnalyticSensors::DownwardPointCloud(const SE3d& T_W_Cd, double /*t_s*/,
                                         std::vector<Eigen::Vector3d>* points_W) {
  points_W->clear();
  const PinholeCamera& cam = options_.rig.downward_camera;
  const Eigen::Vector3d o = T_W_Cd.translation();
  const Eigen::Matrix3d R = T_W_Cd.linear();
  std::normal_distribution<double> normal(0.0, 1.0);
  const int s = options_.downward_stride_px;
  for (int v = s / 2; v < cam.height; v += s) {
    for (int u = s / 2; u < cam.width; u += s) {
      // Ray scaled so that t is the z-depth in the camera frame.
      const Eigen::Vector3d d = R * cam.RayZ1(u, v);
      const double noise = normal(rng_);  // drawn for every ray: the stream never depends on hits
      double t = 0.0;
      if (!IntersectTerrain(o, d, options_.max_range_m, &t)) continue;
      if (options_.add_depth_noise) t += noise * options_.depth_noise.DepthSigma(t);
      if (t > 0.0) points_W->push_back(o + t * d);
    }
  }
}

void AnalyticSensors::ForwardImages(const SE3d& T_W_Cf, const DiverState& diver, double /*t_s*/,
                                    cv::Mat* labels, cv::Mat* depth_m) {
  const PinholeCamera& cam = options_.rig.forward_camera;
  labels->create(cam.height, cam.width, CV_16UC1);
  labels->setTo(options_.background_class_id);
  depth_m->create(cam.height, cam.width, CV_32FC1);
  depth_m->setTo(0.0f);

  const Eigen::Vector3d o_W = T_W_Cf.translation();
  const Eigen::Vector3d c_W = diver.T_W_D.translation();
  // Terrain between camera and diver centre hides the diver.
  double t_hit = 0.0;
  if (IntersectTerrain(o_W, c_W - o_W, 1.0, &t_hit)) return;

  // Ray–ellipsoid intersection in the diver frame scaled to the unit sphere.
  const SE3d T_D_C = Inverse(diver.T_W_D) * T_W_Cf;
  const Eigen::Vector3d inv_axes = options_.diver_semi_axes_m.cwiseInverse();
  const Eigen::Vector3d o_s = T_D_C.translation().cwiseProduct(inv_axes);
  const Eigen::Matrix3d R_s = inv_axes.asDiagonal() * T_D_C.linear();

  // Pixel rectangle from the projected bounding sphere; the whole image if it reaches behind.
  const SE3d T_C_D = Inverse(T_D_C);
  const Eigen::Vector3d c_C = T_C_D.translation();
  const double radius = options_.diver_semi_axes_m.maxCoeff();
  int u0 = 0, v0 = 0, u1 = cam.width - 1, v1 = cam.height - 1;
  if (c_C.z() - radius <= 0.0) {
    if (c_C.z() + radius <= 0.0) return;  // entirely behind the camera
  } else {
    // x/z over the sphere lies within [lo, hi] since x ∈ [cx − r, cx + r], z ∈ [cz − r, cz + r].
    auto ratio_range = [&](double c, double* lo, double* hi) {
      const double zn = c_C.z() - radius, zf = c_C.z() + radius;
      *lo = (c - radius) / (c - radius >= 0.0 ? zf : zn);
      *hi = (c + radius) / (c + radius >= 0.0 ? zn : zf);
    };
    double xlo, xhi, ylo, yhi;
    ratio_range(c_C.x(), &xlo, &xhi);
    ratio_range(c_C.y(), &ylo, &yhi);
    const double ua = cam.fx * xlo + cam.cx, ub = cam.fx * xhi + cam.cx;
    const double va = cam.fy * ylo + cam.cy, vb = cam.fy * yhi + cam.cy;
    u0 = std::max(u0, static_cast<int>(std::floor(std::min(ua, ub))));
    u1 = std::min(u1, static_cast<int>(std::ceil(std::max(ua, ub))));
    v0 = std::max(v0, static_cast<int>(std::floor(std::min(va, vb))));
    v1 = std::min(v1, static_cast<int>(std::ceil(std::max(va, vb))));
  }
  const double oo = o_s.squaredNorm() - 1.0;
  for (int v = v0; v <= v1; ++v) {
    std::uint16_t* lrow = labels->ptr<std::uint16_t>(v);
    float* drow = depth_m->ptr<float>(v);
    for (int u = u0; u <= u1; ++u) {
      const Eigen::Vector3d r = R_s * cam.RayZ1(u, v);
      const double a = r.squaredNorm();
      const double b = o_s.dot(r);
      const double disc = b * b - a * oo;
      if (disc < 0.0) continue;
      const double sq = std::sqrt(disc);
      double t = (-b - sq) / a;
      if (t <= 0.0) t = (-b + sq) / a;
      if (t <= 0.0) continue;
      lrow[u] = options_.diver_class_id;
      drow[u] = static_cast<float>(t);
    }
  }
}

}  // namespace reefmap
