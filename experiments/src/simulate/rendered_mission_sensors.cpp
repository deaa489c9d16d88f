#include "reefmap/experiments/simulate/rendered_mission_sensors.h"

#include <cmath>

#include "reefmap/core/status.h"

namespace reefmap {

Status RenderedSensorsOptions::Validate() const {
  if (Status s = rig.Validate(); !s) return s.WithContext("rig.");
  if (downward_stride_px < 1) return Status::Error("downward_stride_px must be >= 1");
  if (!(std::isfinite(max_range_m) && max_range_m > 0.0)) {
    return Status::Error("max_range_m must be > 0");
  }
  if (Status s = depth_noise.Validate(); !s) return s.WithContext("depth_noise.");
  if (Status s = render.Validate(); !s) return s.WithContext("render.");
  return Status::Ok();
}

namespace {

// The mission needs depth and labels only; RGB, normals and instances would be wasted rays'
// work (a recorded sequence is rendered separately by the generator).
RenderOptions DepthAndLabelsOnly(RenderOptions o) {
  o.render_rgb = false;
  o.render_normals = false;
  o.render_instances = false;
  o.record_seen = false;
  return o;
}

// Renders, naming the time and camera when the renderer refuses the view (a camera inside
// geometry means the vehicle flew into the scene).
RenderedFrame RenderAt(Renderer& renderer, const PinholeCamera& camera, const SE3d& T_W_C,
                       double t_s, const char* which) {
  if (!IsFinite(T_W_C)) {
    throw InputError("mission sensors: " + std::string(which) + " camera pose at t = " +
                     std::to_string(t_s) + " s is not finite (the vehicle state diverged)");
  }
  try {
    return renderer.Render(camera, T_W_C);
  } catch (const InputError& e) {
    const Eigen::Vector3d p = T_W_C.translation();
    throw InputError("mission sensors: " + std::string(which) + " camera at t = " +
                     std::to_string(t_s) + " s, position (" + std::to_string(p.x()) + ", " +
                     std::to_string(p.y()) + ", " + std::to_string(p.z()) +
                     "): " + e.what() + " — the vehicle hit the scene");
  }
}

}  // namespace

RenderedMissionSensors::RenderedMissionSensors(const TriangleMesh& scene,
                                               const TriangleMesh* diver_D,
                                               const RenderedSensorsOptions& options,
                                               std::uint64_t seed)
    : options_(options), rng_(seed) {
  options_.Validate().WithContext("sensors.").ThrowIfError();
  renderer_ = std::make_unique<Renderer>(scene, DepthAndLabelsOnly(options_.render));
  if (diver_D != nullptr) {
    // Parked far below the scene until the first forward image places it.
    renderer_->SetDynamicObject(*diver_D, MakeSE3(Eigen::Matrix3d::Identity(),
                                                  Eigen::Vector3d(0.0, 0.0, -1e4)));
    has_diver_ = true;
  }
}

TerrainHeightFn RenderedMissionSensors::Terrain() const {
  const Renderer* r = renderer_.get();
  return [r](double x, double y) { return r->TopSurfaceHeight(x, y); };
}

void RenderedMissionSensors::PlaceDiver(const DiverState& diver) {
  if (!has_diver_) return;
  if (last_diver_ && last_diver_->T_W_D.matrix() == diver.T_W_D.matrix()) return;
  renderer_->SetDynamicObjectPose(diver.T_W_D);
  last_diver_ = diver;
}

void RenderedMissionSensors::DownwardPointCloud(const SE3d& T_W_Cd, double t_s,
                                                std::vector<Eigen::Vector3d>* points_W) {
  points_W->clear();
  const PinholeCamera& cam = options_.rig.downward_camera;
  // Only every s-th pixel is used: render exactly those rays, through the camera whose pixel
  // (u', v') is the full camera's (s/2 + s·u', s/2 + s·v') — 1/s² of the rays.
  const int s = options_.downward_stride_px;
  PinholeCamera sampled = cam;
  sampled.fx = cam.fx / s;
  sampled.fy = cam.fy / s;
  sampled.cx = (cam.cx - s / 2) / s;
  sampled.cy = (cam.cy - s / 2) / s;
  sampled.width = (cam.width - 1 - s / 2) / s + 1;
  sampled.height = (cam.height - 1 - s / 2) / s + 1;
  const RenderedFrame f = RenderAt(*renderer_, sampled, T_W_Cd, t_s, "downward");
  render_ms_ += f.stats.time_ms;
  ++renders_;
  std::normal_distribution<double> normal(0.0, 1.0);
  for (int v = 0; v < sampled.height; ++v) {
    const float* row = f.depth_m.ptr<float>(v);
    for (int u = 0; u < sampled.width; ++u) {
      const double noise = normal(rng_);  // drawn for every sample: the stream never depends on hits
      double z = row[u];
      if (!(z > 0.0) || z > options_.max_range_m) continue;
      if (options_.add_depth_noise) z += noise * options_.depth_noise.DepthSigma(z);
      if (z > 0.0) points_W->push_back(T_W_Cd * sampled.BackProject(u, v, z));
    }
  }
}

void RenderedMissionSensors::ForwardImages(const SE3d& T_W_Cf, const DiverState& diver,
                                           double t_s, cv::Mat* labels, cv::Mat* depth_m) {
  PlaceDiver(diver);
  RenderedFrame f = RenderAt(*renderer_, options_.rig.forward_camera, T_W_Cf, t_s, "forward");
  render_ms_ += f.stats.time_ms;
  ++renders_;
  *labels = std::move(f.labels);
  *depth_m = std::move(f.depth_m);
}

}  // namespace reefmap
