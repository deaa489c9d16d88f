#pragma once
// Options of SlicSuperpixels (thesis §4.3 eq. 4.2 with the inverse-depth term of Wang et al. 2019).
//
// Assignment distance between pixel i and seed k (all terms squared, then summed):
//   D = (d_xy / (spatial_scale_grid·S))² + (d_I / intensity_scale)² + (d_invz / inverse_depth_scale_per_m)²
// This is eq. 4.2 written in squared form with d_lab replaced by the grey-value difference d_I,
// and m/S = intensity_scale / (spatial_scale_grid·S); the inverse-depth term is Wang et al.'s.
// The defaults are Wang et al.'s constants: d_xy²/(S/2)², d_I²/100, d_invz²·400.

#include "reefmap/core/status.h"

namespace reefmap {

struct SlicOptions {
  // S: seed spacing of the initial regular grid and nominal superpixel size, pixels (eq. 4.2).
  int grid_size_px = 8;
  // Assignment rounds (each but the last followed by a seed update), at least 1.
  int num_iterations = 3;

  // Pixel distance, as a fraction of grid_size_px, that costs 1 in D (Wang et al.: S/2).
  float spatial_scale_grid = 0.5f;
  // Grey-value difference (0–255 scale) that costs 1 in D; eq. 4.2's colour normaliser.
  float intensity_scale = 10.0f;
  // Inverse-depth difference, 1/m, that costs 1 in D (Wang et al.: weight 400 = 1/0.05²).
  float inverse_depth_scale_per_m = 0.05f;

  // Depth outside [min_depth_m, max_depth_m] is treated like ≤0/NaN/inf: missing. Pixels with
  // missing depth are compared with every candidate by space and intensity only, and never enter
  // depth statistics or the plane fit. A seed none of whose members has depth counts as
  // infinitely far (inverse depth 0), so pixels with depth prefer seeds with depth.
  float min_depth_m = 0.1f;
  float max_depth_m = 20.0f;

  // Huber threshold of the robust seed depth, metres.
  float depth_huber_m = 0.05f;
  // IRLS re-weighting rounds (≥ 1) for the Huber depth mean and for the Huber plane fit.
  int robust_iterations = 3;

  // Point-to-plane distance threshold at depth z: plane_inlier_base_m + plane_inlier_quadratic_per_m·z².
  // Used both as the Huber threshold of the plane fit and to count inliers. The z² term follows
  // the RGB-D/stereo depth error growth (∝ z²).
  float plane_inlier_base_m = 0.005f;
  float plane_inlier_quadratic_per_m = 0.0025f;

  // A superpixel is valid only with at least this many member pixels with valid depth...
  int min_valid_depth_pixels = 16;
  // ...at least this fraction of them within the inlier threshold of the fitted plane...
  float min_inlier_ratio = 0.8f;
  // ...and a centre ray meeting the plane with |cos| of at least this; grazing planes give an
  // ill-conditioned centre point p_C.
  float min_view_cos = 0.05f;

  // Threads for every stage; 0 = the calling thread's default (MaxThreadsForThisThread in
  // core/parallelism.h). Results do not depend on it.
  int num_threads = 0;
  // Run the hot loops with AVX2 when the CPU has it (chosen at run time, no -march needed);
  // false keeps them on the SSE2 baseline. Results are bit-identical either way.
  bool use_avx2 = true;

  // Checks every field; the message names the first offending field.
  Status Validate() const;
};

}  // namespace reefmap
