#include "reefmap/datasets/scenes/coral_reef.h"

#include <algorithm>
#include <cmath>

#include "reefmap/datasets/scenes/primitives.h"
#include "reefmap/datasets/scenes/scene_classes.h"
#include "reefmap/core/geometry/angles.h"
#include "procedural_noise.h"
#include "scene_validation.h"

namespace reefmap {
namespace {


class ReefTerrain {
 public:
  ReefTerrain(const CoralReefOptions& o, std::uint64_t seed) : o_(o), seed_(seed) {}

  float Height(double x, double y) const {
    const double relief = o_.relief_amplitude_m *
                          procedural::Fbm(x, y, o_.relief_wavelength_m, o_.relief_octaves, 0.5, seed_);
    const double line = o_.drop_meander_m * procedural::Fbm(x, 0.5, 12.0, 3, 0.5, seed_ + 7);
    const double step = 0.5 * (1.0 + std::tanh((y - line) / o_.drop_width_m));
    return static_cast<float>(o_.base_z_m + relief + o_.drop_height_m * step);
  }

  // Surface normal by central differences, for slope checks when placing colonies.
  Eigen::Vector3f Normal(double x, double y) const {
    const double h = 0.05;
    const double dzdx = (Height(x + h, y) - Height(x - h, y)) / (2 * h);
    const double dzdy = (Height(x, y + h) - Height(x, y - h)) / (2 * h);
    return Eigen::Vector3f(static_cast<float>(-dzdx), static_cast<float>(-dzdy), 1.0f).normalized();
  }

  bool IsRockPatch(double x, double y) const {
    // The fBm value is roughly uniform on [−0.6, 0.6]; the threshold maps rock_fraction onto it.
    const double threshold = 0.6 - 1.2 * o_.rock_fraction;
    return procedural::Fbm(x, y, 6.0, 3, 0.5, seed_ + 31) > threshold;
  }

 private:
  const CoralReefOptions& o_;
  std::uint64_t seed_;
};

Rgb8 Jittered(const ClassInfo& c, double jitter, std::uint64_t key) {
  return {procedural::JitterChannel(c.r, jitter, key), procedural::JitterChannel(c.g, jitter, key + 1),
          procedural::JitterChannel(c.b, jitter, key + 2)};
}

SE3d PoseAlong(const Eigen::Vector3f& base, const Eigen::Vector3f& direction) {
  SE3d T = SE3d::Identity();
  T.linear() = Eigen::Quaternionf::FromTwoVectors(Eigen::Vector3f::UnitZ(), direction)
                   .toRotationMatrix()
                   .cast<double>();
  T.translation() = base.cast<double>();
  return T;
}

void AddBranch(TriangleMesh* out, procedural::Random* rng, const Eigen::Vector3f& base,
               const Eigen::Vector3f& direction, float length, float radius, int depth,
               const SurfaceAttributes& s) {
  out->Append(MakeCylinder(radius, length, 6, s), PoseAlong(base, direction));
  if (depth == 0) return;
  const Eigen::Vector3f tip = base + length * direction;
  const int children = rng->UniformInt(2, 3);
  const Eigen::Vector3f side = direction.unitOrthogonal();
  for (int k = 0; k < children; ++k) {
    const double azimuth = 2.0 * 3.14159265358979 * (k + rng->Uniform(0.0, 0.5)) / children;
    const double tilt = rng->Uniform(20.0, 45.0) * kDegToRad;
    const Eigen::Vector3f around =
        Eigen::AngleAxisf(static_cast<float>(azimuth), direction) * side;
    Eigen::Vector3f child =
        (std::cos(tilt) * direction + std::sin(tilt) * around).normalized();
    child = (child + 0.3f * Eigen::Vector3f::UnitZ()).normalized();  // corals grow towards light
    AddBranch(out, rng, tip - 0.5f * radius * direction, child,
              length * static_cast<float>(rng->Uniform(0.65, 0.8)), radius * 0.72f, depth - 1, s);
  }
}

TriangleMesh BranchingColony(procedural::Random* rng, float scale, const SurfaceAttributes& s) {
  TriangleMesh colony;
  const int trunks = rng->UniformInt(1, 3);
  for (int t = 0; t < trunks; ++t) {
    const Eigen::Vector3f base(static_cast<float>(rng->Uniform(-0.15, 0.15)) * scale,
                               static_cast<float>(rng->Uniform(-0.15, 0.15)) * scale, -0.05f);
    const Eigen::Vector3f dir = Eigen::Vector3f(static_cast<float>(rng->Uniform(-0.3, 0.3)),
                                                static_cast<float>(rng->Uniform(-0.3, 0.3)), 1.0f)
                                    .normalized();
    AddBranch(&colony, rng, base, dir, scale * static_cast<float>(rng->Uniform(0.25, 0.4)),
              scale * static_cast<float>(rng->Uniform(0.05, 0.08)), 3, s);
  }
  return colony;
}

TriangleMesh MoundColony(procedural::Random* rng, float scale, const SurfaceAttributes& s) {
  const float r = scale * static_cast<float>(rng->Uniform(0.3, 1.0));
  TriangleMesh mound = MakeEllipsoid(Eigen::Vector3f(r, r * 0.9f, r * 0.65f), 28, s);
  // Brain-coral bumps: a radial displacement keeps the surface star-shaped, so winding stays valid.
  const std::uint64_t bump_seed = rng->Next();
  for (Eigen::Vector3f& v : mound.vertices) {
    const Eigen::Vector3f d = v.normalized();
    const double bump = procedural::ValueNoise(4.0 * d.x() + 3.0 * d.z(), 4.0 * d.y() - 2.0 * d.z(),
                                               bump_seed);
    v *= static_cast<float>(1.0 + 0.08 * bump);
  }
  mound.Transform(SE3d(Eigen::Translation3d(0.0, 0.0, -0.25 * r)));  // half buried
  return mound;
}

TriangleMesh TableColony(procedural::Random* rng, float scale, const SurfaceAttributes& s) {
  const float stalk = scale * static_cast<float>(rng->Uniform(0.3, 0.6));
  const float radius = scale * static_cast<float>(rng->Uniform(0.4, 1.1));
  TriangleMesh table = MakeCylinder(0.08f * scale, stalk + 0.1f, 10, s);
  table.Transform(SE3d(Eigen::Translation3d(0.0, 0.0, -0.1)));
  TriangleMesh disc = MakeCylinder(radius, 0.06f * scale, 32, s);
  table.Append(disc, SE3d(Eigen::Translation3d(0.0, 0.0, stalk)));
  return table;
}

}  // namespace

Status CoralReefOptions::Validate() const {
  using namespace scene_checks;
  REEFMAP_RETURN_IF_ERROR(Positive(size_x_m, "size_x_m"));
  REEFMAP_RETURN_IF_ERROR(Positive(size_y_m, "size_y_m"));
  REEFMAP_RETURN_IF_ERROR(Positive(cell_m, "cell_m"));
  REEFMAP_RETURN_IF_ERROR(GridSize(size_x_m, size_y_m, cell_m, "cell_m"));
  REEFMAP_RETURN_IF_ERROR(Finite(base_z_m, "base_z_m"));
  REEFMAP_RETURN_IF_ERROR(NonNegative(relief_amplitude_m, "relief_amplitude_m"));
  REEFMAP_RETURN_IF_ERROR(Positive(relief_wavelength_m, "relief_wavelength_m"));
  if (relief_octaves < 1 || relief_octaves > 12) {
    return Status::Error("relief_octaves must lie in [1, 12]");
  }
  REEFMAP_RETURN_IF_ERROR(NonNegative(drop_height_m, "drop_height_m"));
  REEFMAP_RETURN_IF_ERROR(Positive(drop_width_m, "drop_width_m"));
  REEFMAP_RETURN_IF_ERROR(NonNegative(drop_meander_m, "drop_meander_m"));
  if (!(rock_slope_deg > 0.0 && rock_slope_deg <= 90.0)) {
    return Status::Error("rock_slope_deg must lie in (0, 90]");
  }
  if (!(rock_fraction >= 0.0 && rock_fraction <= 1.0)) {
    return Status::Error("rock_fraction must lie in [0, 1]");
  }
  if (branching_colonies < 0 || mound_colonies < 0 || table_colonies < 0) {
    return Status::Error("branching_colonies, mound_colonies and table_colonies must be >= 0");
  }
  REEFMAP_RETURN_IF_ERROR(Positive(colony_scale, "colony_scale"));
  if (!(max_colony_slope_deg > 0.0 && max_colony_slope_deg <= 90.0)) {
    return Status::Error("max_colony_slope_deg must lie in (0, 90]");
  }
  return Status::Ok();
}

Scene BuildCoralReef(const CoralReefOptions& o, std::uint64_t seed) {
  o.Validate().WithContext("scene.coral_reef.").ThrowIfError();
  namespace sc = scene_classes;
  const ReefTerrain terrain(o, seed);
  const double cos_rock = std::cos(o.rock_slope_deg * kDegToRad);
  const ClassInfo sand = sc::Info(sc::kSand), rock = sc::Info(sc::kRock);

  const HeightfieldGrid grid{static_cast<float>(-0.5 * o.size_x_m),
                             static_cast<float>(-0.5 * o.size_y_m), static_cast<float>(o.size_x_m),
                             static_cast<float>(o.size_y_m), static_cast<float>(o.cell_m)};
  Scene scene;
  scene.mesh = MakeHeightfield(
      grid, [&terrain](float x, float y) { return terrain.Height(x, y); },
      [&](const Eigen::Vector3f& c, const Eigen::Vector3f& n) {
        const std::uint64_t key = procedural::SplitMix64(
            seed ^ (static_cast<std::uint64_t>(std::lround(c.x() * 61.0)) * 0x100000001B3ull +
                    static_cast<std::uint64_t>(std::lround(c.y() * 67.0))));
        const bool is_rock = n.z() < cos_rock || terrain.IsRockPatch(c.x(), c.y());
        const ClassInfo& info = is_rock ? rock : sand;
        return SurfaceAttributes{info.id, kNoInstanceId, Jittered(info, is_rock ? 25.0 : 14.0, key)};
      });

  procedural::Random rng(seed ^ 0xC0FFEEull);
  const double cos_colony = std::cos(o.max_colony_slope_deg * kDegToRad);
  const double margin = 1.0;
  std::uint16_t instance = 1;
  auto place = [&](int count, std::uint16_t class_id, auto make) {
    const ClassInfo info = sc::Info(class_id);
    for (int k = 0, attempts = 0; k < count && attempts < 50 * count; ++attempts) {
      const double x = rng.Uniform(-0.5 * o.size_x_m + margin, 0.5 * o.size_x_m - margin);
      const double y = rng.Uniform(-0.5 * o.size_y_m + margin, 0.5 * o.size_y_m - margin);
      if (terrain.Normal(x, y).z() < cos_colony) continue;
      const SurfaceAttributes s{class_id, instance, Jittered(info, 30.0, rng.Next())};
      SE3d T_W_P = SE3d::Identity();
      T_W_P.linear() = Eigen::AngleAxisd(rng.Uniform(0.0, 6.283185307), Eigen::Vector3d::UnitZ())
                           .toRotationMatrix();
      T_W_P.translation() = Eigen::Vector3d(x, y, terrain.Height(x, y));
      scene.mesh.Append(make(&rng, static_cast<float>(o.colony_scale), s), T_W_P);
      ++instance;
      ++k;
    }
  };
  place(o.branching_colonies, sc::kCoralBranching, BranchingColony);
  place(o.mound_colonies, sc::kCoralMound, MoundColony);
  place(o.table_colonies, sc::kCoralTable, TableColony);

  scene.classes =
      sc::ListOf({sc::kSand, sc::kRock, sc::kCoralBranching, sc::kCoralMound, sc::kCoralTable});
  return scene;
}

}  // namespace reefmap
