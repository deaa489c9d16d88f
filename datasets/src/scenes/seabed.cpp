#include "reefmap/datasets/scenes/seabed.h"

#include <algorithm>
#include <cmath>

#include "reefmap/datasets/scenes/primitives.h"
#include "reefmap/datasets/scenes/scene_classes.h"
#include "procedural_noise.h"
#include "scene_validation.h"

namespace reefmap {
namespace {

constexpr double kTwoPi = 6.283185307179586;

SurfaceAttributes Sand(const Eigen::Vector3f& centroid, std::uint64_t seed) {
  const ClassInfo sand = scene_classes::Info(scene_classes::kSand);
  const std::uint64_t key = procedural::SplitMix64(
      seed ^ procedural::SplitMix64(static_cast<std::uint64_t>(std::lround(centroid.x() * 97.0)) +
                                    (static_cast<std::uint64_t>(std::lround(centroid.y() * 89.0)) << 32)));
  const double shade = 14.0 * (2.0 * procedural::ToUnit(key) - 1.0);
  auto channel = [&](std::uint8_t c) {
    return static_cast<std::uint8_t>(std::lround(std::clamp(c + shade, 0.0, 255.0)));
  };
  return {scene_classes::kSand, kNoInstanceId, {channel(sand.r), channel(sand.g), channel(sand.b)}};
}

}  // namespace

Status FlatSeabedOptions::Validate() const {
  using namespace scene_checks;
  REEFMAP_RETURN_IF_ERROR(Positive(size_x_m, "size_x_m"));
  REEFMAP_RETURN_IF_ERROR(Positive(size_y_m, "size_y_m"));
  REEFMAP_RETURN_IF_ERROR(Finite(depth_z_m, "depth_z_m"));
  REEFMAP_RETURN_IF_ERROR(Positive(cell_m, "cell_m"));
  return GridSize(size_x_m, size_y_m, cell_m, "cell_m");
}

Status SinusoidalSeabedOptions::Validate() const {
  using namespace scene_checks;
  REEFMAP_RETURN_IF_ERROR(Positive(size_x_m, "size_x_m"));
  REEFMAP_RETURN_IF_ERROR(Positive(size_y_m, "size_y_m"));
  REEFMAP_RETURN_IF_ERROR(Finite(depth_z_m, "depth_z_m"));
  REEFMAP_RETURN_IF_ERROR(NonNegative(amplitude_m, "amplitude_m"));
  REEFMAP_RETURN_IF_ERROR(Positive(wavelength_m, "wavelength_m"));
  REEFMAP_RETURN_IF_ERROR(Positive(cell_m, "cell_m"));
  return GridSize(size_x_m, size_y_m, cell_m, "cell_m");
}

Scene BuildFlatSeabed(const FlatSeabedOptions& o, std::uint64_t seed) {
  o.Validate().WithContext("scene.flat_seabed.").ThrowIfError();
  const HeightfieldGrid grid{static_cast<float>(-0.5 * o.size_x_m),
                             static_cast<float>(-0.5 * o.size_y_m), static_cast<float>(o.size_x_m),
                             static_cast<float>(o.size_y_m), static_cast<float>(o.cell_m)};
  const float z = static_cast<float>(o.depth_z_m);
  Scene scene;
  scene.mesh = MakeHeightfield(
      grid, [z](float, float) { return z; },
      [seed](const Eigen::Vector3f& c, const Eigen::Vector3f&) { return Sand(c, seed); });
  scene.classes = scene_classes::ListOf({scene_classes::kSand});
  return scene;
}

Scene BuildSinusoidalSeabed(const SinusoidalSeabedOptions& o, std::uint64_t seed) {
  o.Validate().WithContext("scene.sinusoidal_seabed.").ThrowIfError();
  const HeightfieldGrid grid{static_cast<float>(-0.5 * o.size_x_m),
                             static_cast<float>(-0.5 * o.size_y_m), static_cast<float>(o.size_x_m),
                             static_cast<float>(o.size_y_m), static_cast<float>(o.cell_m)};
  Scene scene;
  scene.mesh = MakeHeightfield(
      grid,
      [&o](float x, float y) {
        return static_cast<float>(o.depth_z_m + o.amplitude_m * std::sin(kTwoPi * x / o.wavelength_m) *
                                                    std::cos(kTwoPi * y / o.wavelength_m));
      },
      [seed](const Eigen::Vector3f& c, const Eigen::Vector3f&) { return Sand(c, seed); });
  scene.classes = scene_classes::ListOf({scene_classes::kSand});
  return scene;
}

}  // namespace reefmap
