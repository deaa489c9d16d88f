#include "reefmap/datasets/scenes/indoor_room.h"

#include <cmath>
#include <string>
#include <vector>

#include "reefmap/datasets/scenes/primitives.h"
#include "reefmap/datasets/scenes/scene_classes.h"
#include "procedural_noise.h"
#include "scene_validation.h"

namespace reefmap {
namespace {

SE3d At(double x, double y, double z, double yaw = 0.0) {
  SE3d T = SE3d::Identity();
  T.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(x, y, z);
  return T;
}

struct Footprint {
  double x, y, radius;
};

}  // namespace

Status IndoorRoomOptions::Validate() const {
  using namespace scene_checks;
  REEFMAP_RETURN_IF_ERROR(Positive(size_x_m, "size_x_m"));
  REEFMAP_RETURN_IF_ERROR(Positive(size_y_m, "size_y_m"));
  if (size_x_m < 3.0 || size_y_m < 3.0) {
    return Status::Error("size_x_m and size_y_m must be >= 3 (room for the table and shelf)");
  }
  REEFMAP_RETURN_IF_ERROR(Positive(wall_height_m, "wall_height_m"));
  REEFMAP_RETURN_IF_ERROR(Positive(floor_cell_m, "floor_cell_m"));
  REEFMAP_RETURN_IF_ERROR(GridSize(size_x_m, size_y_m, floor_cell_m, "floor_cell_m"));
  if (blue_objects < 0 || other_objects < 0) {
    return Status::Error("blue_objects and other_objects must be >= 0");
  }
  if (distractor_objects < 0 || distractor_objects > 64) {
    return Status::Error("distractor_objects must lie in [0, 64] (got " +
                         std::to_string(distractor_objects) + ")");
  }
  REEFMAP_RETURN_IF_ERROR(Positive(object_size_m, "object_size_m"));
  return Status::Ok();
}

Scene BuildIndoorRoom(const IndoorRoomOptions& o, std::uint64_t seed) {
  o.Validate().WithContext("scene.indoor_room.").ThrowIfError();
  namespace sc = scene_classes;
  const ClassInfo floor = sc::Info(sc::kFloor), wall = sc::Info(sc::kWall);
  const ClassInfo furniture = sc::Info(sc::kFurniture);
  const double hx = 0.5 * o.size_x_m, hy = 0.5 * o.size_y_m, wall_h = o.wall_height_m;
  Scene scene;
  TriangleMesh& mesh = scene.mesh;

  const HeightfieldGrid grid{static_cast<float>(-hx), static_cast<float>(-hy),
                             static_cast<float>(o.size_x_m), static_cast<float>(o.size_y_m),
                             static_cast<float>(o.floor_cell_m)};
  mesh = MakeHeightfield(grid, [](float, float) { return 0.0f; },
                         [&](const Eigen::Vector3f&, const Eigen::Vector3f&) {
                           return SurfaceAttributes{floor.id, kNoInstanceId,
                                                    {floor.r, floor.g, floor.b}};
                         });
  // Walls are slabs outside the floor: their outward faces on the room side face inwards.
  const float t = 0.1f;
  const SurfaceAttributes wall_s{wall.id, kNoInstanceId, {wall.r, wall.g, wall.b}};
  const Eigen::Vector3f long_half(static_cast<float>(hx) + 2 * t, t, static_cast<float>(0.5 * wall_h));
  const Eigen::Vector3f short_half(t, static_cast<float>(hy), static_cast<float>(0.5 * wall_h));
  mesh.Append(MakeBox(long_half, wall_s), At(0, hy + t, 0.5 * wall_h));
  mesh.Append(MakeBox(long_half, wall_s), At(0, -hy - t, 0.5 * wall_h));
  mesh.Append(MakeBox(short_half, wall_s), At(hx + t, 0, 0.5 * wall_h));
  mesh.Append(MakeBox(short_half, wall_s), At(-hx - t, 0, 0.5 * wall_h));

  std::uint16_t instance = 1;
  std::vector<Footprint> taken;
  // Table near one corner, shelf against the opposite wall.
  {
    const SurfaceAttributes s{furniture.id, instance++, {furniture.r, furniture.g, furniture.b}};
    const double tx = -hx + 1.3, ty = hy - 1.0, top_z = 0.75;
    TriangleMesh table = MakeBox({0.8f, 0.45f, 0.025f}, s);
    table.Transform(At(0, 0, top_z - 0.025));
    for (double lx : {-0.72, 0.72}) {
      for (double ly : {-0.38, 0.38}) {
        table.Append(MakeBox({0.03f, 0.03f, 0.36f}, s), At(lx, ly, 0.36));
      }
    }
    mesh.Append(table, At(tx, ty, 0.0));
    taken.push_back({tx, ty, 1.0});
    const SurfaceAttributes shelf_s{furniture.id, instance++, {120, 80, 45}};
    mesh.Append(MakeBox({0.2f, 0.6f, 0.9f}, shelf_s), At(hx - 0.25, -hy + 1.2, 0.9));
    taken.push_back({hx - 0.25, -hy + 1.2, 0.7});
  }

  procedural::Random rng(seed);
  const Rgb8 others[] = {{220, 40, 40}, {40, 170, 60}, {240, 200, 30}, {240, 120, 20},
                         {150, 60, 170}, {240, 240, 240}};
  // Hue / saturation / value of each: 194°/0.85/0.78, 263°/0.82/0.86, 223°/0.35/0.78, 226°/0.86/0.27.
  const Rgb8 distractors[] = {{30, 160, 200}, {110, 40, 220}, {130, 150, 200}, {10, 24, 70}};
  const int listed = o.blue_objects + o.other_objects;
  const int total = listed + o.distractor_objects;
  for (int k = 0; k < total; ++k) {
    const bool blue = k < o.blue_objects;
    const bool distractor = k >= listed;
    const double size = o.object_size_m * rng.Uniform(0.6, 1.4);
    const double r = 0.75 * size;
    double x = 0, y = 0;
    bool free = false;
    for (int attempt = 0; attempt < 200 && !free; ++attempt) {
      x = rng.Uniform(-hx + r + 0.2, hx - r - 0.2);
      y = rng.Uniform(-hy + r + 0.2, hy - r - 0.2);
      free = true;
      for (const Footprint& f : taken) {
        if (std::hypot(x - f.x, y - f.y) < f.radius + r + 0.1) free = false;
      }
    }
    if (!free) continue;  // the room is full; fewer objects is better than overlapping ones
    taken.push_back({x, y, r});
    const Rgb8 color = blue         ? Rgb8{30, static_cast<std::uint8_t>(50 + 40 * rng.Uniform()), 230}
                       : distractor ? distractors[(k - listed) % 4]
                                    : others[k % 6];
    const SurfaceAttributes s{blue ? sc::kBlueObject : sc::kOtherObject, instance++, color};
    const float h = static_cast<float>(size);
    switch (k % 3) {
      case 0:
        mesh.Append(MakeBox(Eigen::Vector3f(0.5f * h, 0.4f * h, 0.5f * h), s),
                    At(x, y, 0.5 * size, rng.Uniform(0.0, 3.14159)));
        break;
      case 1:
        mesh.Append(MakeCylinder(0.35f * h, 1.2f * h, 32, s), At(x, y, 0.0));
        break;
      default:
        mesh.Append(MakeEllipsoid(Eigen::Vector3f::Constant(0.5f * h), 32, s), At(x, y, 0.5 * size));
        break;
    }
  }
  scene.classes = sc::ListOf({sc::kFloor, sc::kWall, sc::kFurniture, sc::kBlueObject, sc::kOtherObject});
  return scene;
}

}  // namespace reefmap
