#pragma once
// The mission sensors of core/navigation rendered by Embree: the downward and forward cameras
// of the AUV (or the multirotor's depth camera) see the scene mesh and the diver mesh, so the
// closed-loop missions of thesis chapters 2–3 run against the same geometry the mapping
// experiments use (instead of the analytic height function of analytic_sensors.h).
//
//   downward camera  rendered z-depth, sampled every downward_stride_px pixels, Gaussian depth
//                    noise from the elevation map's point model (σ(z) along the ray), points
//                    beyond max_range_m dropped; the diver occludes the seabed as it would
//   forward camera   rendered class labels (the diver's triangles carry the diver class) and
//                    z-depth of everything, seabed included
//
// The terrain of the mission is the topmost static surface under (x, y) (Renderer::
// TopSurfaceHeight), so corals count as terrain and the diver does not.

#include <cstdint>
#include <memory>
#include <optional>
#include <random>
#include <vector>

#include "reefmap/core/geometry/triangle_mesh.h"
#include "reefmap/core/navigation/elevation_map.h"
#include "reefmap/core/navigation/mission_sensors.h"
#include "reefmap/core/navigation/terrain.h"
#include "reefmap/datasets/render/renderer.h"

namespace reefmap {

struct RenderedSensorsOptions {
  SensorRig rig;                                           // cameras and mounting
  int downward_stride_px = 4;                              // sample every n-th downward pixel
  double max_range_m = 8.0;                                // downward points beyond: dropped, m
  PointNoiseOptions depth_noise = PointNoiseOptions::Stereo();  // σ(z) of the downward points
  bool add_depth_noise = true;                             // false: exact rendered depth
  RenderOptions render;                                    // shading and underwater model

  Status Validate() const;
};

class RenderedMissionSensors final : public MissionSensors {
 public:
  // `scene`: the static world (z up). `diver_D`: the diver mesh in its own frame (x forward,
  // z up; datasets/scenes/diver.h), or null for none. Throws InputError for invalid options or
  // meshes. The generator is seeded here and owned.
  RenderedMissionSensors(const TriangleMesh& scene, const TriangleMesh* diver_D,
                         const RenderedSensorsOptions& options, std::uint64_t seed);

  const SensorRig& rig() const override { return options_.rig; }
  void PlaceDiver(const DiverState& diver) override;
  void DownwardPointCloud(const SE3d& T_W_Cd, double t_s,
                          std::vector<Eigen::Vector3d>* points_W) override;
  void ForwardImages(const SE3d& T_W_Cf, const DiverState& diver, double t_s, cv::Mat* labels,
                     cv::Mat* depth_m) override;

  // The terrain of this scene; valid while the sensors live.
  TerrainHeightFn Terrain() const;

  // Renderer time summed over every call so far, milliseconds, and the number of renders.
  double render_ms() const { return render_ms_; }
  std::size_t renders() const { return renders_; }

 private:
  RenderedSensorsOptions options_;
  std::unique_ptr<Renderer> renderer_;
  bool has_diver_ = false;
  std::optional<DiverState> last_diver_;  // where the diver was last placed
  std::mt19937_64 rng_;
  double render_ms_ = 0.0;
  std::size_t renders_ = 0;
};

}  // namespace reefmap
