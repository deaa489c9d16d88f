#include "reefmap/core/navigation/diver_path.h"

#include <algorithm>
#include <cmath>

#include "reefmap/core/option_checks.h"

namespace reefmap {

Status DiverPathOptions::Validate() const {
  if (!std::isfinite(amplitude_m)) return Status::Error("amplitude_m must be finite");
  if (!std::isfinite(angular_frequency_radpm))
    return Status::Error("angular_frequency_radpm must be finite");
  if (!start_xy_m.allFinite()) return Status::Error("start_xy_m must be finite");
  REEFMAP_RETURN_IF_ERROR(NonNegative(speed_mps, "speed_mps"));
  if (!(std::isfinite(height_above_terrain_m) && height_above_terrain_m > 0.0))
    return Status::Error(
        "height_above_terrain_m must be > 0 (the diver must stay above the "
        "terrain)");
  REEFMAP_RETURN_IF_ERROR(Positive(max_duration_s, "max_duration_s"));
  if (kind == DiverPathKind::kWaypoints) {
    if (waypoints_xy_m.size() < 2) return Status::Error("waypoints_xy_m needs at least 2 points");
    for (std::size_t i = 0; i < waypoints_xy_m.size(); ++i) {
      if (!waypoints_xy_m[i].allFinite())
        return Status::Error("waypoints_xy_m[" + std::to_string(i) + "] must be finite");
      if (i > 0 && (waypoints_xy_m[i] - waypoints_xy_m[i - 1]).norm() < 1e-9)
        return Status::Error("waypoints_xy_m[" + std::to_string(i) + "] repeats the previous one");
    }
  }
  return Status::Ok();
}

DiverPath::DiverPath(const DiverPathOptions& options) : options_(options) {
  if (options_.kind == DiverPathKind::kWaypoints) {
    xy_ = options_.waypoints_xy_m;
  } else {
    // Dense polyline in x; 1 cm steps make the chord-length error negligible (< 1e-7 relative
    // for the thesis' amplitudes). A margin of 10 % covers the end of the requested duration.
    const double length_needed = options_.speed_mps * options_.max_duration_s * 1.1 + 1.0;
    const double dx = 0.01;
    double s = 0.0, x = 0.0;
    auto point = [&](double xr) {
      return Eigen::Vector2d(
          options_.start_xy_m.x() + xr,
          options_.start_xy_m.y() +
              options_.amplitude_m * std::sin(options_.angular_frequency_radpm * xr));
    };
    xy_.push_back(point(0.0));
    while (s < length_needed) {
      x += dx;
      xy_.push_back(point(x));
      s += (xy_.back() - xy_[xy_.size() - 2]).norm();
    }
  }
  s_.resize(xy_.size());
  s_[0] = 0.0;
  for (std::size_t i = 1; i < xy_.size(); ++i) s_[i] = s_[i - 1] + (xy_[i] - xy_[i - 1]).norm();
}

void DiverPath::AtArcLength(double s_m, Eigen::Vector2d* xy, Eigen::Vector2d* tangent) const {
  const double s = std::clamp(s_m, 0.0, s_.back());
  std::size_t i = static_cast<std::size_t>(std::upper_bound(s_.begin(), s_.end(), s) - s_.begin());
  i = std::clamp<std::size_t>(i, 1, s_.size() - 1);
  const double seg = s_[i] - s_[i - 1];
  const double a = seg > 0.0 ? (s - s_[i - 1]) / seg : 0.0;
  *xy = xy_[i - 1] + a * (xy_[i] - xy_[i - 1]);
  *tangent = (xy_[i] - xy_[i - 1]).normalized();
}

DiverState DiverPath::At(double t_s, const TerrainHeightFn& terrain) const {
  auto position = [&](double t, Eigen::Vector2d* tangent, double* ground) {
    Eigen::Vector2d xy;
    AtArcLength(options_.speed_mps * std::max(t, 0.0), &xy, tangent);
    *ground = terrain(xy.x(), xy.y());
    return Eigen::Vector3d(xy.x(), xy.y(), *ground + options_.height_above_terrain_m);
  };
  DiverState state;
  Eigen::Vector2d tangent, unused;
  double ground = 0.0, g0 = 0.0, g1 = 0.0;
  const Eigen::Vector3d p = position(t_s, &tangent, &ground);
  const double h = 0.01;
  const Eigen::Vector3d p0 = position(t_s - h, &unused, &g0);
  const Eigen::Vector3d p1 = position(t_s + h, &unused, &g1);
  state.velocity_W = (p1 - p0) / (t_s >= h ? 2.0 * h : (t_s + h));
  const double yaw = std::atan2(tangent.y(), tangent.x());
  state.T_W_D = MakeSE3(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix(), p);
  state.terrain_height_m = ground;
  return state;
}

}  // namespace reefmap
