#include "reefmap/experiments/generate/observed_surface.h"

#include "reefmap/core/status.h"
#include "reefmap/datasets/mesh_io/ply_mesh.h"
#include "reefmap/datasets/mesh_io/surface_visibility_io.h"

namespace reefmap {

SurfaceVisibilityOptions VisibilityOptionsFor(const DepthNoiseOptions& depth_noise) {
  SurfaceVisibilityOptions o;
  o.min_depth_m = depth_noise.min_depth_m;
  o.max_depth_m = depth_noise.max_depth_m;
  o.max_incidence_deg = depth_noise.max_incidence_deg;
  return o;
}

GroundTruthSurface LoadGroundTruthSurface(const std::filesystem::path& sequence_folder,
                                          const std::filesystem::path& scene_mesh) {
  const std::filesystem::path file = sequence_folder / kVisibleSurfaceFile;
  if (!std::filesystem::is_regular_file(file)) {
    const bool old = std::filesystem::exists(sequence_folder / "scene_observed.ply");
    throw InputError(sequence_folder.string() + ": no " + kVisibleSurfaceFile +
                     " (the surface the cameras saw, which completeness and class area are "
                     "measured on)" +
                     (old ? "; the folder was written by an older reefmap (scene_observed.ply, "
                            "whole triangles)"
                          : "") +
                     "; regenerate it with `reefmap generate` or `reefmap simulate`");
  }
  Scene scene = ReadPlyMesh(scene_mesh);
  SurfaceVisibility visibility = ReadSurfaceVisibility(file, scene.mesh);
  return GroundTruthSurface(std::move(scene.mesh), std::move(visibility));
}

}  // namespace reefmap
