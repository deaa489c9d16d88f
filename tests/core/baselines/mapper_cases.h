#pragma once
// The mappers the shared property suite runs over: every mapper of the registry (OctoMap, voxel
// TSDF, surfel, pixel-surfel) and, when built, the Open3D peer. A new mapper joins the suite with
// one entry in AllMapperCases(). LabelFreeMapperCases() are the same mappers made for a sequence
// without classes (a TUM or ICL-NUIM recording): they must map geometry only.

#include <functional>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "reefmap/core/baselines/octomap_mapper.h"
#include "reefmap/core/baselines/pixel_surfel_mapper.h"
#include "reefmap/core/baselines/voxel_mapper.h"
#include "reefmap/core/mapping/mapper.h"
#include "reefmap/core/mapping/surfel_mapper.h"
#ifdef REEFMAP_HAVE_OPEN3D
#include "reefmap/core/baselines/open3d_tsdf_mapper.h"
#endif

namespace reefmap::testing {

using MapperFactory =
    std::function<std::unique_ptr<Mapper>(const PinholeCamera&, const ClassList&)>;

struct MapperCase {
  std::string name;          // test name suffix
  MapperFactory make;
  float resolution_m = 0.0f; // voxel size / element spacing the tolerances scale with
  bool fuses_labels = true;  // false for geometry-only peers
  bool label_free = false;   // made with an empty class list and fed frames without labels
  bool has_pose_graph = false;  // keeps keyframes (Mapper::KeyframeTrajectory non-empty)
  bool native_octree = false;   // hands an occupancy octree to Mapper::VisitNativeOutputs
};

inline std::ostream& operator<<(std::ostream& os, const MapperCase& c) { return os << c.name; }

inline std::vector<MapperCase> AllMapperCases() {
  constexpr float kRes = 0.05f;
  std::vector<MapperCase> cases;
  cases.push_back({"octomap",
                   [](const PinholeCamera& camera, const ClassList& classes) {
                     OctoMapMapperOptions o;
                     o.resolution_m = kRes;
                     if (HasSemanticClasses(classes)) o.semantics.num_classes = int(classes.size());
                     return std::make_unique<OctoMapMapper>(camera, classes, o);
                   },
                   kRes, true});
  cases.back().native_octree = true;
  cases.push_back({"voxel",
                   [](const PinholeCamera& camera, const ClassList& classes) {
                     VoxelMapperOptions o;
                     o.voxel_size_m = kRes;
                     o.truncation_distance_m = 3 * kRes;
                     if (HasSemanticClasses(classes)) o.semantics.num_classes = int(classes.size());
                     return std::make_unique<VoxelMapper>(camera, classes, o);
                   },
                   kRes, true});
  cases.push_back({"surfel",
                   [](const PinholeCamera& camera, const ClassList& classes) {
                     // One superpixel per 4 px, so that the 64x48 test view yields ~190 surfels
                     // spaced about one resolution apart.
                     SurfelMapperOptions o;
                     o.superpixels.grid_size_px = 4;
                     o.superpixels.min_valid_depth_pixels = 8;
                     return std::make_unique<SurfelMapper>(camera, classes, o);
                   },
                   kRes, true});
  cases.back().has_pose_graph = true;
  cases.push_back({"pixel_surfel",
                   [](const PinholeCamera& camera, const ClassList& classes) {
                     // The default 4-px blocks: 16x12 surfels on the 64x48 test view.
                     return std::make_unique<PixelSurfelMapper>(camera, classes,
                                                                PixelSurfelMapperOptions{});
                   },
                   kRes, true});
  cases.back().has_pose_graph = true;
#ifdef REEFMAP_HAVE_OPEN3D
  cases.push_back({"open3d_tsdf",
                   [](const PinholeCamera& camera, const ClassList& classes) {
                     Open3DTsdfMapperOptions o;
                     o.voxel_size_m = kRes;
                     o.truncation_distance_m = 3 * kRes;
                     return std::make_unique<Open3DTsdfMapper>(camera, classes, o);
                   },
                   kRes, false});
#endif
  return cases;
}

inline std::vector<MapperCase> LabelFreeMapperCases() {
  std::vector<MapperCase> cases = AllMapperCases();
  for (MapperCase& c : cases) {
    c.name += "_label_free";
    c.label_free = true;
  }
  return cases;
}

}  // namespace reefmap::testing
