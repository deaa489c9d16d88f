// OctoMapMapper: .ot/.bt round trips, the label side export, options and per-voxel semantics.

#include <set>
#include <tuple>

#include <gtest/gtest.h>

#include "core/baselines/plane_scene.h"
#include "reefmap/core/baselines/octomap_mapper.h"
#include "reefmap/datasets/map_io/octomap_io.h"
#include "reefmap/datasets/map_io/ply_io.h"
#include "support/expect_error.h"
#include "support/fixtures.h"
#include "support/temp_dir.h"

namespace reefmap::testing {
namespace {

using KeyTuple = std::tuple<int, int, int>;

OctoMapMapperOptions PlaneOptions() {
  OctoMapMapperOptions o;
  o.resolution_m = 0.05;
  return o;
}

OctoMapMapper PlaneMap(int frames = 4) {
  const PinholeCamera camera = PlaneCamera();
  OctoMapMapper mapper(camera, TwoClasses(), PlaneOptions());
  for (int i = 0; i < frames; ++i) {
    const IntegrateResult r = mapper.Integrate(PlaneFrame(camera, i));
    EXPECT_TRUE(r.status.ok()) << r.status.message();
  }
  return mapper;
}

// Keys of the occupied full-resolution voxels (pruned leaves expanded).
std::set<KeyTuple> OccupiedKeys(const octomap::OcTree& tree) {
  std::set<KeyTuple> keys;
  const unsigned depth = tree.getTreeDepth();
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    if (!tree.isNodeOccupied(*it)) continue;
    const unsigned shift = depth - it.getDepth();
    const octomap::OcTreeKey k = it.getKey();
    const int n = 1 << shift;
    for (int z = 0; z < n; ++z)
      for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x)
          keys.emplace(((k[0] >> shift) << shift) + x, ((k[1] >> shift) << shift) + y,
                       ((k[2] >> shift) << shift) + z);
  }
  return keys;
}

TEST(OctoMapMapper, OtAndBtFilesReloadWithTheSameOccupiedVoxels) {
  const OctoMapMapper mapper = PlaneMap();
  const std::set<KeyTuple> expected = OccupiedKeys(mapper.tree());
  ASSERT_GT(expected.size(), 100u);
  EXPECT_EQ(expected.size(), mapper.Stats().num_elements);
  TempDir dir;
  for (const char* name : {"map.ot", "map.bt"}) {
    SCOPED_TRACE(name);
    WriteOctoMap(dir / name, mapper.tree());
    const std::unique_ptr<octomap::OcTree> loaded = ReadOctoMap(dir / name);
    ASSERT_NE(loaded, nullptr);
    EXPECT_DOUBLE_EQ(loaded->getResolution(), 0.05);
    EXPECT_EQ(OccupiedKeys(*loaded), expected);
  }
  // .ot keeps the log-odds of every leaf, not only free / occupied.
  const std::unique_ptr<octomap::OcTree> full = ReadOctoMap(dir / "map.ot");
  for (auto it = mapper.tree().begin_leafs(); it != mapper.tree().end_leafs(); ++it) {
    const octomap::OcTreeNode* node = full->search(it.getKey(), it.getDepth());
    ASSERT_NE(node, nullptr);
    ASSERT_FLOAT_EQ(node->getLogOdds(), it->getLogOdds());
  }
}

TEST(OctoMapMapper, SideExportKeepsTheLabelOfEveryOccupiedVoxel) {
  const OctoMapMapper mapper = PlaneMap();
  TempDir dir;
  const OctoMapExportPaths paths = WriteOctoMapWithLabels(dir / "reef.ot", mapper);
  EXPECT_EQ(paths.labels, dir / "reef_labels.ply");
  const std::unique_ptr<octomap::OcTree> tree = ReadOctoMap(paths.tree);
  const MapCloud labels = ReadCloudPly(paths.labels);
  const std::set<KeyTuple> occupied = OccupiedKeys(*tree);
  ASSERT_EQ(labels.elements.size(), occupied.size());
  std::size_t labelled = 0;
  for (const MapElement& e : labels.elements) {
    const octomap::OcTreeKey key = tree->coordToKey(octomap::point3d(e.p_W.x(), e.p_W.y(), e.p_W.z()));
    ASSERT_TRUE(occupied.count({key[0], key[1], key[2]})) << "centre " << e.p_W.transpose();
    std::uint16_t label;
    float confidence, entropy;
    mapper.semantics().Describe(mapper.SlotOf(key), &label, &confidence, &entropy);
    ASSERT_EQ(e.label, label) << "centre " << e.p_W.transpose();
    labelled += label != kUnknownClassId ? 1 : 0;
  }
  EXPECT_GT(labelled, labels.elements.size() * 9 / 10);
}

TEST(OctoMapMapper, UnknownExtensionAndMissingFileNameTheFile) {
  const OctoMapMapper mapper = PlaneMap(1);
  TempDir dir;
  ExpectInputError([&] { WriteOctoMap(dir / "map.octo", mapper.tree()); }, {"map.octo", ".bt"});
  ExpectInputError([&] { ReadOctoMap(dir / "missing.ot"); }, {"missing.ot"});
  WriteTextFile(dir / "garbage.bt", "not an octree\n");
  ExpectInputError([&] { ReadOctoMap(dir / "garbage.bt"); }, {"garbage.bt"});
}

TEST(OctoMapMapper, EachVoxelReceivesOneSemanticUpdatePerFrame) {
  // Many endpoint pixels fall into one 5 cm voxel; the voxel must count frames, not pixels.
  const OctoMapMapper mapper = PlaneMap(3);
  std::size_t checked = 0;
  for (const MapElement& e : mapper.ExportCloud().elements) {
    const octomap::OcTreeKey key =
        mapper.tree().coordToKey(octomap::point3d(e.p_W.x(), e.p_W.y(), e.p_W.z()));
    const std::int32_t slot = mapper.SlotOf(key);
    if (slot < 0) continue;
    ++checked;
    ASSERT_LE(mapper.semantics().layer().NumUpdates(std::size_t(slot)), 3u);
  }
  EXPECT_GT(checked, 100u);
}

TEST(OctoMapMapper, InvalidOptionsNameTheField) {
  const PinholeCamera camera = PlaneCamera();
  const auto expect = [&](OctoMapMapperOptions o, const std::string& field) {
    ExpectInputError([&] { OctoMapMapper(camera, TwoClasses(), o); }, {field});
  };
  OctoMapMapperOptions o = PlaneOptions();
  o.resolution_m = 0.0;
  expect(o, "resolution_m");
  o = PlaneOptions();
  o.max_range_m = -1.0;
  expect(o, "max_range_m");
  o = PlaneOptions();
  o.max_range_m = 1e6;
  expect(o, "max_range_m");
  o = PlaneOptions();
  o.prob_hit = 0.4;
  expect(o, "prob_hit");
  o = PlaneOptions();
  o.clamping_max = 0.3;
  expect(o, "clamping_max");
  o = PlaneOptions();
  o.pixel_stride = 0;
  expect(o, "pixel_stride");
  o = PlaneOptions();
  o.semantics.num_classes = 4;
  ExpectInputError([&] { OctoMapMapper(camera, TwoClasses(), o); },
                   {"semantics.num_classes", "4", "2 classes"});
}

TEST(OctoMapMapper, RaysBeyondMaxRangeInsertNoOccupiedVoxel) {
  const PinholeCamera camera = PlaneCamera();
  OctoMapMapperOptions o = PlaneOptions();
  o.max_range_m = 0.8;  // the plane is 1 m below the camera
  OctoMapMapper mapper(camera, TwoClasses(), o);
  ASSERT_TRUE(mapper.Integrate(PlaneFrame(camera, 0)).status.ok());
  EXPECT_EQ(mapper.Stats().num_elements, 0u);
  EXPECT_GT(mapper.tree().getNumLeafNodes(), 0u);  // the free space up to 0.8 m is mapped
}

}  // namespace
}  // namespace reefmap::testing
