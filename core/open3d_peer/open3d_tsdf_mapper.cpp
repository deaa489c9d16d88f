// Compiled only into reefmap_open3d_peer (when CMake found Open3D), not into reefmap_core.

#include "reefmap/core/baselines/open3d_tsdf_mapper.h"
#include "reefmap/core/mapping/stage_clock.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <string>

#include <open3d/camera/PinholeCameraIntrinsic.h>
#include <open3d/geometry/Image.h>
#include <open3d/geometry/PointCloud.h>
#include <open3d/geometry/RGBDImage.h>
#include <open3d/geometry/TriangleMesh.h>
#include <open3d/pipelines/integration/ScalableTSDFVolume.h>
#include <open3d/pipelines/integration/UniformTSDFVolume.h>

namespace reefmap {
namespace {


std::uint8_t ToByte(double c) { return std::uint8_t(std::lround(std::clamp(c, 0.0, 1.0) * 255.0)); }

}  // namespace

Status Open3DTsdfMapperOptions::Validate() const {
  if (!(voxel_size_m > 0.0f) || !std::isfinite(voxel_size_m)) {
    return Status::Error("voxel_size_m must be > 0, got " + std::to_string(voxel_size_m));
  }
  if (!(truncation_distance_m >= voxel_size_m) || !std::isfinite(truncation_distance_m)) {
    return Status::Error("truncation_distance_m (" + std::to_string(truncation_distance_m) +
                         ") must be at least one voxel (voxel_size_m = " +
                         std::to_string(voxel_size_m) + ")");
  }
  if (!(max_depth_m > 0.0f && max_depth_m <= 1000.0f)) {
    return Status::Error("max_depth_m must be in (0, 1000] m, got " + std::to_string(max_depth_m));
  }
  if (volume_unit_resolution < 1) {
    return Status::Error("volume_unit_resolution must be ≥ 1, got " +
                         std::to_string(volume_unit_resolution));
  }
  if (depth_sampling_stride < 1) {
    return Status::Error("depth_sampling_stride must be ≥ 1, got " +
                         std::to_string(depth_sampling_stride));
  }
  return Status::Ok();
}

struct Open3DTsdfMapper::Impl {
  open3d::pipelines::integration::ScalableTSDFVolume volume;
  open3d::camera::PinholeCameraIntrinsic intrinsic;

  Impl(const PinholeCamera& c, const Open3DTsdfMapperOptions& o)
      : volume(o.voxel_size_m, o.truncation_distance_m,
               open3d::pipelines::integration::TSDFVolumeColorType::RGB8,
               o.volume_unit_resolution, o.depth_sampling_stride),
        intrinsic(c.width, c.height, c.fx, c.fy, c.cx, c.cy) {}
};

namespace {

const Open3DTsdfMapperOptions& CheckedOptions(const Open3DTsdfMapperOptions& options,
                                              const PinholeCamera& camera) {
  options.Validate().ThrowIfError();
  camera.Validate().WithContext("camera: ").ThrowIfError();
  return options;
}

}  // namespace

Open3DTsdfMapper::Open3DTsdfMapper(const PinholeCamera& camera, const ClassList& /*classes*/,
                                   const Open3DTsdfMapperOptions& options)
    : Mapper(camera),
      options_(CheckedOptions(options, camera)),
      impl_(std::make_unique<Impl>(camera, options_)) {}

Open3DTsdfMapper::~Open3DTsdfMapper() = default;

IntegrateResult Open3DTsdfMapper::DoIntegrate(const Frame& frame) {
  IntegrateResult result;
  Stopwatch watch;
  const int w = camera().width, h = camera().height;
  open3d::geometry::Image depth, colour;
  depth.Prepare(w, h, 1, 4);
  colour.Prepare(w, h, 3, 1);
  bool any_depth = false;
  for (int v = 0; v < h; ++v) {
    const float* src = frame.depth_m.ptr<float>(v);
    float* dst = depth.PointerAt<float>(0, v);
    for (int u = 0; u < w; ++u) {
      dst[u] = IsValidDepth(src[u]) ? src[u] : 0.0f;  // Open3D's "no depth" is 0
      any_depth = any_depth || dst[u] > 0.0f;
    }
    if (frame.rgb.empty()) {
      std::memset(colour.PointerAt<std::uint8_t>(0, v), 128, std::size_t(3) * w);
    } else {
      std::memcpy(colour.PointerAt<std::uint8_t>(0, v), frame.rgb.ptr<std::uint8_t>(v),
                  std::size_t(3) * w);
    }
  }
  const auto rgbd = open3d::geometry::RGBDImage::CreateFromColorAndDepth(
      colour, depth, /*depth_scale=*/1.0, options_.max_depth_m,
      /*convert_rgb_to_intensity=*/false);
  result.timings.Add("conversion", watch.Lap());

  // An empty frame allocates nothing in Open3D either; skipping it keeps that explicit.
  if (any_depth) {
    impl_->volume.Integrate(*rgbd, impl_->intrinsic, Inverse(frame.T_W_C).matrix());
  }
  result.timings.Add("integration", watch.Lap());
  return result;
}

MapCloud Open3DTsdfMapper::ExportCloud() const {
  MapCloud cloud;
  const auto points = impl_->volume.ExtractPointCloud();
  const float voxel = options_.voxel_size_m;
  cloud.elements.resize(points->points_.size());
  for (std::size_t i = 0; i < points->points_.size(); ++i) {
    MapElement& e = cloud.elements[i];
    e.p_W = points->points_[i].cast<float>();
    if (points->HasNormals()) e.n_W = points->normals_[i].cast<float>();
    if (points->HasColors()) {
      e.r = ToByte(points->colors_[i].x());
      e.g = ToByte(points->colors_[i].y());
      e.b = ToByte(points->colors_[i].z());
    }
    e.radius_m = 0.5f * voxel;
    e.area_m2 = voxel * voxel;
  }
  return cloud;
}

MapMesh Open3DTsdfMapper::ExportMesh() const {
  MapMesh mesh;
  const auto m = impl_->volume.ExtractTriangleMesh();
  mesh.vertices_W.reserve(m->vertices_.size());
  for (const Eigen::Vector3d& p : m->vertices_) mesh.vertices_W.push_back(p.cast<float>());
  mesh.triangles.assign(m->triangles_.begin(), m->triangles_.end());
  for (const Eigen::Vector3d& c : m->vertex_colors_) {
    mesh.vertex_colours.emplace_back(ToByte(c.x()), ToByte(c.y()), ToByte(c.z()));
  }
  return mesh;
}

MapperStats Open3DTsdfMapper::MapSize() const {
  MapperStats stats;
  for (const auto& [index, unit] : impl_->volume.volume_units_) {
    for (const auto& voxel : unit.volume_->voxels_) stats.num_elements += voxel.weight_ > 0 ? 1 : 0;
    stats.map_bytes += unit.volume_->voxels_.size() * sizeof(open3d::geometry::TSDFVoxel) +
                       sizeof(unit) + sizeof(*unit.volume_);
  }
  stats.bytes_per_element = sizeof(open3d::geometry::TSDFVoxel);
  return stats;
}

}  // namespace reefmap
