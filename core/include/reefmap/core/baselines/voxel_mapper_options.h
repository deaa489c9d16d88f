#pragma once
// Options of the voxel TSDF baseline (projective truncated signed distance fusion in hashed
// 8³ voxel blocks, as voxblox / Open3D ScalableTSDFVolume / KinectFusion).

#include <string>

#include "reefmap/core/semantics/semantic_options.h"
#include "reefmap/core/status.h"
#include "reefmap/core/enum_names.h"

namespace reefmap {

// Weight of one depth measurement in the running TSDF average.
enum class TsdfWeighting {
  kConstant,            // "constant": every measurement weighs 1 (KinectFusion, Open3D)
  kInverseSquareDepth,  // "inverse_square_depth": 1/z², the quadratic growth of depth noise
};
template <>
struct EnumNames<TsdfWeighting> {
  static constexpr const char* kWhat = "TSDF weighting";
  static constexpr EnumNameEntry<TsdfWeighting> kTable[] = {
      {TsdfWeighting::kConstant, "constant"},
      {TsdfWeighting::kInverseSquareDepth, "inverse_square_depth"},
  };
};


struct VoxelMapperOptions {
  float voxel_size_m = 0.05f;           // edge of one voxel; a block is 8 voxels on a side
  // Signed distances are clamped to ±this; voxels further behind the surface are not updated.
  // At least one voxel, or the zero crossing can fall between voxels that were never updated.
  float truncation_distance_m = 0.15f;
  float max_weight = 100.0f;            // the running weight saturates here (keeps the map adaptive)
  TsdfWeighting weighting = TsdfWeighting::kConstant;
  float min_depth_m = 0.1f;             // depths below are ignored (sensor minimum range)
  float max_depth_m = 5.0f;             // depths beyond are ignored; (0, 1000]
  // Every n-th pixel in u and v allocates blocks (its point ± truncation); integration itself
  // projects every voxel of an allocated block into the full image. Open3D uses 4.
  int allocation_pixel_stride = 4;
  // Voxels whose weight is at most this are unobserved for surface extraction.
  float min_surface_weight = 0.0f;
  // Voxels with |signed distance| ≤ this many voxel sizes receive the pixel's label; 0 (the
  // default): every voxel the measurement updates within the truncation distance, as
  // Kimera-Semantics and voxblox label. With 1 (the earlier default) a surface seen only at
  // grazing angles stays unlabelled: the voxel nearest it lies up to half a voxel from it, which
  // is more than one voxel of projective distance along rays over 60° from its normal (on the
  // noiseless comparison room at 5 cm, 7 of 77 m² of the surface were unlabelled; README).
  float semantic_band_voxels = 0.0f;
  SemanticOptions semantics;            // per-voxel label fusion (thesis §4.4)

  // Checks every field; the message names it.
  Status Validate() const;
};

}  // namespace reefmap
