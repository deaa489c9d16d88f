#include "reefmap/core/navigation/trajectory_generator.h"

#include <algorithm>
#include <cmath>

#include "reefmap/core/option_checks.h"

namespace reefmap {

Status TrajectoryGeneratorOptions::Validate() const {
  REEFMAP_RETURN_IF_ERROR(Positive(target_speed_mps, "target_speed_mps"));
  REEFMAP_RETURN_IF_ERROR(Positive(lookahead_s, "lookahead_s"));
  REEFMAP_RETURN_IF_ERROR(NonNegative(follow_distance_m, "follow_distance_m"));
  if (!(std::isfinite(terrain_distance_m) && terrain_distance_m > 0.0))
    return Status::Error("terrain_distance_m must be > 0 (got " +
                         std::to_string(terrain_distance_m) + ")");
  return Status::Ok();
}

TrajectoryTarget GenerateTarget(const Eigen::Vector3d& robot_W, const Eigen::Vector3d& diver_W,
                                const ElevationMap& map,
                                const TrajectoryGeneratorOptions& options) {
  TrajectoryTarget target;
  const Eigen::Vector2d d = diver_W.head<2>() - robot_W.head<2>();
  const double dist = d.norm();
  const double max_step = options.target_speed_mps * options.lookahead_s;
  Eigen::Vector2d xy = robot_W.head<2>();
  if (dist > 1e-9) {
    const Eigen::Vector2d dir = d / dist;
    const double advance = std::clamp(dist - options.follow_distance_m, -max_step, max_step);
    xy += advance * dir;
    target.v_W.head<2>() = (advance / options.lookahead_s) * dir;
  }
  target.p_W.head<2>() = xy;
  HeightQuery h = map.Height(xy.x(), xy.y());
  target.height_source = TargetHeightSource::kMapAtTarget;
  if (!h.valid) {
    h = map.Height(robot_W.x(), robot_W.y());
    target.height_source = TargetHeightSource::kMapAtRobot;
  }
  if (h.valid) {
    target.terrain_height_m = h.height_m;
    target.p_W.z() = h.height_m + options.terrain_distance_m;
  } else {
    target.height_source = TargetHeightSource::kHoldDepth;
    target.p_W.z() = robot_W.z();
  }
  return target;
}

}  // namespace reefmap
