#pragma once
// Embree 3 raycast renderer for a static triangle scene plus one optional dynamic object.
//
// Rays are traced in 4×4 packets (rtcIntersect16) over image tiles, tile rows in parallel.
// Each pixel's ray direction has unit z in the camera frame, so the hit distance is the
// z-depth exactly (no range-to-depth conversion). The dynamic object (e.g. the diver) is an
// Embree instance; moving it only recommits a two-instance top-level scene.

#include <cstdint>
#include <memory>
#include <vector>

#include "reefmap/core/geometry/pinhole_camera.h"
#include "reefmap/core/geometry/se3.h"
#include "reefmap/core/geometry/triangle_mesh.h"
#include "reefmap/datasets/render/render_options.h"
#include "reefmap/datasets/render/rendered_frame.h"

namespace reefmap {

class Renderer {
 public:
  // Builds the acceleration structure of `scene` (world frame). Throws InputError for invalid
  // options or an empty or invalid mesh.
  Renderer(const TriangleMesh& scene, const RenderOptions& options);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Adds (or replaces) the dynamic object, given in its own frame O, at pose T_W_O.
  void SetDynamicObject(const TriangleMesh& object, const SE3d& T_W_O);
  void SetDynamicObjectPose(const SE3d& T_W_O);
  bool has_dynamic_object() const;

  // Renders the view of `camera` at pose T_W_C. Throws InputError for an invalid camera or when
  // the camera is inside geometry (see RenderOptions::max_backface_fraction).
  RenderedFrame Render(const PinholeCamera& camera, const SE3d& T_W_C);

  // First hit of the ray origin + t·direction (world frame, direction need not be unit) with
  // the static scene for t in (0, max_t]; the dynamic object is ignored. Returns false on a
  // miss; *t is in units of ‖direction‖. Thread-safe (read-only on the committed scene).
  bool IntersectStatic(const Eigen::Vector3d& origin_W, const Eigen::Vector3d& direction_W,
                       double max_t, double* t) const;

  // Height z of the static scene's topmost surface at world (x, y) — a vertical ray from above
  // the scene's bounding box — or NaN where nothing is below. The terrain of the navigation
  // missions (core/navigation/terrain.h); thread-safe.
  double TopSurfaceHeight(double x_m, double y_m) const;

  // Per static-scene triangle: 1 if any ray of any Render() since construction or the last
  // ResetSeen() hit it (requires RenderOptions::record_seen).
  std::vector<std::uint8_t> SeenTriangles() const;
  void ResetSeen();

  const RenderOptions& options() const { return options_; }

 private:
  struct Impl;
  RenderOptions options_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace reefmap
