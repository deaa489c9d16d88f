#pragma once
// Settings of the Embree raycast renderer: what to render and how to shade it.

#include <Eigen/Core>

#include "reefmap/core/status.h"

namespace reefmap {

struct RenderOptions {
  // Shading: Lambertian with one directional light plus ambient, in [0, 1] of the albedo.
  Eigen::Vector3d light_direction_W{0.3, 0.2, -1.0};  // direction the light travels (world), normalised internally
  double light_intensity = 0.8;   // diffuse weight of the directional light, ≥ 0
  double ambient = 0.25;          // ambient weight, ≥ 0 (ambient + intensity ≈ 1 keeps albedo range)
  Eigen::Vector3d background_rgb{0.0, 0.0, 0.0};  // colour of rays that miss, in [0, 1] (in air)

  // Underwater image formation (Akkaynak & Treibitz 2018 simplified): the direct signal decays
  // as exp(−β_c·r) per channel (Beer–Lambert over the range r) and backscatter adds
  // B_c·(1 − exp(−β^B_c·r)); missed rays show the veiling light B.
  bool underwater = false;
  Eigen::Vector3d attenuation_rgb_per_m{0.40, 0.10, 0.06};   // β_c, 1/m (red dies first)
  Eigen::Vector3d backscatter_rgb_per_m{0.30, 0.12, 0.08};   // β^B_c, 1/m
  Eigen::Vector3d veiling_light_rgb{0.05, 0.30, 0.40};       // B_c, water colour at infinity, [0, 1]

  // Ray extent along the optical axis: rays start at z = near_clip_m and stop at far_clip_m.
  double near_clip_m = 0.0;   // ≥ 0
  double far_clip_m = 200.0;  // > near_clip_m

  bool render_rgb = true;        // RGB image (CV_8UC3)
  bool render_normals = true;    // camera-frame unit normals facing the camera (CV_32FC3)
  bool render_instances = true;  // instance ids (CV_16UC1)
  bool record_seen = false;      // accumulate which static-scene triangles were hit

  // The camera is declared inside geometry when more than this fraction of hit rays hit back
  // faces (winding: see triangle_mesh.h). 1 disables the check (e.g. for meshes with mixed winding).
  double max_backface_fraction = 0.5;

  int num_threads = 0;  // render threads; 0 = MaxThreadsForThisThread() (core/parallelism.h)

  Status Validate() const;
};

}  // namespace reefmap
