#pragma once
// OctoMap baseline: an octomap::OcTree fed with each frame's point cloud (insertPointCloud with
// max range and discretised update, sensor origin from T_W_C), and per-voxel semantics kept
// beside the tree — a hash map from leaf key to a SemanticLayer slot — instead of a custom node
// type, so no OctoMap static node registration is involved and .ot/.bt files stay readable by
// octovis. Labels are fused from the endpoint pixels of each voxel, one update per voxel and
// frame (voxel_semantic_fusion.h).
//
// Stages reported per frame (StageTimings, ms): point_cloud, ray_insertion, semantics.

#include <cstdint>
#include <memory>
#include <string>
#include <unordered_map>

#include <octomap/OcTree.h>

#include "reefmap/core/baselines/octomap_mapper_options.h"
#include "reefmap/core/baselines/voxel_semantic_fusion.h"
#include "reefmap/core/mapping/mapper.h"

namespace reefmap {

class OctoMapMapper final : public Mapper {
 public:
  // Throws InputError when the options, the camera or the class count are invalid.
  OctoMapMapper(const PinholeCamera& camera, const ClassList& classes,
                const OctoMapMapperOptions& options);

  std::string Name() const override { return "octomap"; }

  // Centres of the occupied leaves at full resolution (pruned larger leaves are expanded):
  // radius = resolution/2, area = resolution², weight = occupancy probability, label /
  // confidence / entropy from the voxel's semantic slot, colour = the class colour.
  MapCloud ExportCloud() const override;
  // The tree (written as .ot) with ExportCloud() as its labelled voxels.
  void VisitNativeOutputs(NativeOutputVisitor& visitor) const override;

  // The occupancy tree, for .ot/.bt export (datasets/map_io/octomap_io.h).
  const octomap::OcTree& tree() const { return *tree_; }
  // Semantic slot of a full-resolution leaf key, −1 when it has none.
  std::int32_t SlotOf(const octomap::OcTreeKey& key) const;
  const VoxelSemanticFusion& semantics() const { return semantics_; }

 private:
  // Rejects a frame whose labels do not fit the class list (VoxelSemanticFusion::CheckFrame) or
  // whose rays fail CheckRays, before the tree changes.
  IntegrateResult DoIntegrate(const Frame& frame) override;
  // num_elements = occupied full-resolution voxels; map_bytes = tree + label table + semantics.
  MapperStats MapSize() const override;

  // Rejects a frame whose ray update would exceed the map memory limit (resource_limits.h) or
  // leave the octree's key range (±32768 cells about the origin), naming the frame.
  Status CheckRays(const Frame& frame, const octomap::Pointcloud& cloud) const;

  OctoMapMapperOptions options_;
  VoxelSemanticFusion semantics_;
  std::unique_ptr<octomap::OcTree> tree_;
  std::unordered_map<octomap::OcTreeKey, std::int32_t, octomap::OcTreeKey::KeyHash> slot_of_key_;
};

}  // namespace reefmap
