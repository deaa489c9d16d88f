#include "reefmap/datasets/scenes/fault_scarp.h"

#include <algorithm>
#include <cmath>

#include "reefmap/datasets/scenes/primitives.h"
#include "reefmap/datasets/scenes/scene_classes.h"
#include "procedural_noise.h"
#include "scene_validation.h"

namespace reefmap {

Status FaultScarpOptions::Validate() const {
  using namespace scene_checks;
  REEFMAP_RETURN_IF_ERROR(Positive(size_x_m, "size_x_m"));
  REEFMAP_RETURN_IF_ERROR(Positive(size_y_m, "size_y_m"));
  REEFMAP_RETURN_IF_ERROR(Positive(cell_m, "cell_m"));
  REEFMAP_RETURN_IF_ERROR(GridSize(size_x_m, size_y_m, cell_m, "cell_m"));
  REEFMAP_RETURN_IF_ERROR(Finite(base_z_m, "base_z_m"));
  REEFMAP_RETURN_IF_ERROR(NonNegative(climb_m, "climb_m"));
  REEFMAP_RETURN_IF_ERROR(Positive(scarp_width_m, "scarp_width_m"));
  REEFMAP_RETURN_IF_ERROR(NonNegative(fault_meander_m, "fault_meander_m"));
  REEFMAP_RETURN_IF_ERROR(NonNegative(roughness_m, "roughness_m"));
  if (!(rock_slope_deg > 0.0 && rock_slope_deg <= 90.0)) {
    return Status::Error("rock_slope_deg must lie in (0, 90]");
  }
  return Status::Ok();
}

Scene BuildFaultScarp(const FaultScarpOptions& o, std::uint64_t seed) {
  o.Validate().WithContext("scene.fault_scarp.").ThrowIfError();
  namespace sc = scene_classes;
  auto height = [&o, seed](float x, float y) {
    const double line = o.fault_meander_m * procedural::Fbm(0.5, y, 15.0, 3, 0.5, seed + 3);
    // smoothstep over the face width: zero slope at both rims, steepest in the middle
    const double s = std::clamp((x - line) / o.scarp_width_m + 0.5, 0.0, 1.0);
    const double step = s * s * (3.0 - 2.0 * s);
    const double rough = o.roughness_m * procedural::Fbm(x, y, 8.0, 5, 0.55, seed);
    return static_cast<float>(o.base_z_m + o.climb_m * step + rough);
  };
  const double cos_rock = std::cos(o.rock_slope_deg * 3.14159265358979323846 / 180.0);
  const ClassInfo sand = sc::Info(sc::kSand), rock = sc::Info(sc::kRock);
  const HeightfieldGrid grid{static_cast<float>(-0.5 * o.size_x_m),
                             static_cast<float>(-0.5 * o.size_y_m), static_cast<float>(o.size_x_m),
                             static_cast<float>(o.size_y_m), static_cast<float>(o.cell_m)};
  Scene scene;
  scene.mesh = MakeHeightfield(grid, height, [&](const Eigen::Vector3f& c, const Eigen::Vector3f& n) {
    const bool is_rock = n.z() < cos_rock;
    const ClassInfo& info = is_rock ? rock : sand;
    const std::uint64_t key = procedural::SplitMix64(
        seed ^ (static_cast<std::uint64_t>(std::lround(c.x() * 41.0)) * 0x100000001B3ull +
                static_cast<std::uint64_t>(std::lround(c.y() * 43.0))));
    return SurfaceAttributes{info.id, kNoInstanceId,
                             {procedural::JitterChannel(info.r, 18.0, key),
                              procedural::JitterChannel(info.g, 18.0, key + 1),
                              procedural::JitterChannel(info.b, 18.0, key + 2)}};
  });
  scene.classes = sc::ListOf({sc::kSand, sc::kRock});
  return scene;
}

}  // namespace reefmap
