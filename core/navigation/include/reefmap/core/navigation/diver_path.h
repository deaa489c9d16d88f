#pragma once
// Diver motion for the diver-following missions (thesis §3.6).
//
// The diver moves at constant speed along a horizontal path — the sinusoid y = A·sin(ω·x)
// (the thesis uses 5·sin(0.2x) on flat terrain and 2·sin(0.2x) on the sinusoidal terrain),
// parametrised by arc length, or a polyline through waypoints — at a fixed height above the
// terrain. Heading (yaw) is along the path tangent; the diver's body x points forward, z up.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "reefmap/core/geometry/se3.h"
#include "reefmap/core/navigation/terrain.h"
#include "reefmap/core/status.h"
#include "reefmap/core/enum_names.h"

namespace reefmap {

enum class DiverPathKind {
  kSinusoid,   // y = y0 + A·sin(ω·(x − x0)), moving towards +x
  kWaypoints,  // polyline through the waypoints; the diver stops at the last one
};
template <>
struct EnumNames<DiverPathKind> {
  static constexpr const char* kWhat = "diver path kind";
  static constexpr EnumNameEntry<DiverPathKind> kTable[] = {
      {DiverPathKind::kSinusoid, "sinusoid"},
      {DiverPathKind::kWaypoints, "waypoints"},
  };
};

struct DiverPathOptions {
  DiverPathKind kind = DiverPathKind::kSinusoid;  // path shape
  double amplitude_m = 5.0;  // A of y = A·sin(ω·x), metres (thesis: 5 flat, 2 sinusoidal)
  double angular_frequency_radpm = 0.2;  // ω of y = A·sin(ω·x), radians per metre (thesis: 0.2)
  Eigen::Vector2d start_xy_m = Eigen::Vector2d::Zero();  // (x0, y0) of the sinusoid, metres
  std::vector<Eigen::Vector2d> waypoints_xy_m;  // polyline vertices (kWaypoints), metres, ≥ 2
  double speed_mps = 0.25;                      // constant speed along the path, m/s
  double height_above_terrain_m = 1.75;         // diver height above the terrain surface, metres
  double max_duration_s = 600.0;  // the sinusoid's arc-length table covers this long, seconds

  Status Validate() const;
};

// Diver ground truth at one time.
struct DiverState {
  SE3d T_W_D = SE3d::Identity();                         // diver body to world (x forward, z up)
  Eigen::Vector3d velocity_W = Eigen::Vector3d::Zero();  // m/s, world frame
  double terrain_height_m = 0.0;                         // terrain z under the diver
};

class DiverPath {
 public:
  explicit DiverPath(const DiverPathOptions& options);  // options must Validate()

  // Horizontal position and unit tangent after travelling arc length s (metres).
  void AtArcLength(double s_m, Eigen::Vector2d* xy, Eigen::Vector2d* tangent) const;

  // Pose at time t ≥ 0 with the height given by the terrain; velocity by central differences.
  DiverState At(double t_s, const TerrainHeightFn& terrain) const;

  // Total length of the path (the sinusoid's table length for kSinusoid), metres.
  double length_m() const { return s_.empty() ? 0.0 : s_.back(); }

 private:
  DiverPathOptions options_;
  std::vector<Eigen::Vector2d> xy_;  // polyline vertices (dense samples for the sinusoid)
  std::vector<double> s_;            // cumulative arc length at each vertex
};

}  // namespace reefmap
