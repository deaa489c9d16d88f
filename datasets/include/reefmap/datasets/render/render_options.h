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

  // Per-pixel shading, off by default (then each triangle's flat Lambert colour is precomputed).
  // Any of the three below switches every pixel to
  //   L_c = albedo_c · (ambient + Σ_k E_k · max(0, n·ω_k)) + specular_weight · Σ_k E_k · max(0, n·h_k)^s
  // over the directional light (E = light_intensity) and the lamp, with ω_k the direction to
  // light k, h_k the half vector between ω_k and the direction to the camera, s the exponent
  // (Blinn–Phong; highlights are the light's colour, white, as on any dielectric surface).
  //
  // A lamp (ceiling light): irradiance falls off with the inverse square of the distance d,
  // E = point_light_intensity · r² / (d² + (0.1 m)²) with r = point_light_reference_m (the
  // softening keeps surfaces touching the lamp finite). 0 = no lamp.
  double point_light_intensity = 0.0;            // weight at point_light_reference_m, ≥ 0
  Eigen::Vector3d point_light_W{0.0, 0.0, 2.5};  // lamp position, world frame, metres
  double point_light_reference_m = 1.0;          // > 0
  double specular_weight = 0.0;    // Blinn–Phong k_s ≥ 0 of every surface; 0 = matte
  double specular_exponent = 40.0; // Blinn–Phong shininess s ≥ 1 (larger: smaller, sharper highlights)
  // Shading normals interpolated over each triangle from per-corner normals that average the
  // faces meeting at a vertex within this angle, so tessellated cylinders and spheres shade
  // round while box edges stay sharp; 0 = flat shading. Depth, labels and normals_C keep the
  // face geometry.
  double smooth_shading_crease_deg = 0.0;  // in [0, 180)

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

  // True when a lamp, highlights or smooth shading need the per-pixel shading path.
  bool per_pixel_shading() const;
  Status Validate() const;
};

}  // namespace reefmap
