#include "reefmap/datasets/scenes/diver.h"

#include "reefmap/core/option_checks.h"
#include "reefmap/datasets/scenes/primitives.h"
#include "reefmap/datasets/scenes/scene_classes.h"

namespace reefmap {

Status DiverOptions::Validate() const {
  REEFMAP_RETURN_IF_ERROR(Positive(height_m, "height_m"));
  if (instance_id == kNoInstanceId) return Status::Error("instance_id must be non-zero");
  if (segments < 6) return Status::Error("segments must be >= 6");
  return Status::Ok();
}

Scene BuildDiver(const DiverOptions& o, std::uint64_t) {
  o.Validate().WithContext("scene.diver.").ThrowIfError();
  const std::uint16_t id = scene_classes::kDiver;
  const SurfaceAttributes suit{id, o.instance_id, {25, 25, 30}};
  const SurfaceAttributes tank{id, o.instance_id, {240, 210, 20}};
  const SurfaceAttributes skin{id, o.instance_id, {225, 180, 150}};
  const SurfaceAttributes fin{id, o.instance_id, {20, 70, 210}};
  const int n = o.segments;
  // Proportions of a 1.8 m diver: hips to head top 0.84 m, hips to heels 0.96 m.
  using V = Eigen::Vector3f;
  TriangleMesh m = MakeCapsule(V(0.0f, 0, 0), V(0.45f, 0, 0), 0.17f, n, suit);     // torso
  m.Append(MakeCapsule(V(0.0f, 0, 0.22f), V(0.42f, 0, 0.22f), 0.09f, n, tank));    // tank
  TriangleMesh head = MakeEllipsoid(V(0.12f, 0.1f, 0.12f), n, skin);
  m.Append(head, SE3d(Eigen::Translation3d(0.72, 0.0, 0.03)));
  for (float side : {1.0f, -1.0f}) {
    m.Append(MakeCapsule(V(0.42f, side * 0.2f, 0), V(0.62f, side * 0.3f, -0.14f), 0.05f, n, suit));
    m.Append(MakeCapsule(V(0.62f, side * 0.3f, -0.14f), V(0.86f, side * 0.22f, -0.1f), 0.045f, n, suit));
    m.Append(MakeCapsule(V(0.0f, side * 0.1f, 0), V(-0.48f, side * 0.13f, 0), 0.08f, n, suit));
    m.Append(MakeCapsule(V(-0.48f, side * 0.13f, 0), V(-0.9f, side * 0.13f, 0.06f), 0.06f, n, suit));
    TriangleMesh flipper = MakeEllipsoid(V(0.22f, 0.09f, 0.02f), n, fin);
    m.Append(flipper, SE3d(Eigen::Translation3d(-1.1, side * 0.13, 0.08)));
  }
  // Scale the 1.8 m reference figure (hips→head 0.84 m + hips→heels 0.96 m) to height_m.
  const float scale = static_cast<float>(o.height_m / 1.8);
  for (Eigen::Vector3f& v : m.vertices) v *= scale;
  Scene scene;
  scene.mesh = std::move(m);
  scene.classes = scene_classes::ListOf({id});
  return scene;
}

}  // namespace reefmap
