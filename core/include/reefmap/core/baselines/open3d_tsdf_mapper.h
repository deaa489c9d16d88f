#pragma once
// Open3D peer: open3d::pipelines::integration::ScalableTSDFVolume (geometry and colour, no
// semantics) behind the Mapper interface, as an external reference TSDF the field trusts.
//
// Built only when CMake finds Open3D 0.16 (libopen3d-dev): the target reefmap_open3d_peer
// defines REEFMAP_HAVE_OPEN3D. This header has no Open3D include, so users of the peer do not
// compile Open3D's headers.
//
// Stages reported per frame (StageTimings, ms): conversion, integration.

#include <memory>
#include <string>

#include "reefmap/core/mapping/mapper.h"

namespace reefmap {

struct Open3DTsdfMapperOptions {
  float voxel_size_m = 0.05f;           // Open3D voxel_length
  float truncation_distance_m = 0.15f;  // Open3D sdf_trunc; at least one voxel
  float max_depth_m = 5.0f;             // Open3D depth_trunc: deeper pixels are ignored; (0, 1000]
  int volume_unit_resolution = 16;      // voxels per side of one hashed unit (Open3D default)
  int depth_sampling_stride = 4;        // pixel stride of unit allocation (Open3D default)

  // Checks every field; the message names it.
  Status Validate() const;
};

class Open3DTsdfMapper final : public Mapper {
 public:
  // `classes` is accepted for a uniform factory signature and ignored (geometry only). Throws
  // InputError when the options or the camera are invalid.
  Open3DTsdfMapper(const PinholeCamera& camera, const ClassList& classes,
                   const Open3DTsdfMapperOptions& options);
  ~Open3DTsdfMapper() override;

  std::string Name() const override { return "open3d_tsdf"; }
  // ScalableTSDFVolume::ExtractPointCloud: zero crossings with normals and colours, no labels;
  // radius = voxel/2, area = voxel².
  MapCloud ExportCloud() const override;
  // ScalableTSDFVolume::ExtractTriangleMesh (marching cubes), vertex colours, no labels.
  MapMesh ExportMesh() const override;

 private:
  struct Impl;
  IntegrateResult DoIntegrate(const Frame& frame) override;
  // num_elements = observed voxels (weight > 0); map_bytes = allocated units' voxel arrays.
  MapperStats MapSize() const override;

  Open3DTsdfMapperOptions options_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace reefmap
