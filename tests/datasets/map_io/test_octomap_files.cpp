// OctoMapMapper's maps as files: .ot/.bt round trips, the label side export and file errors.

#include <set>

#include <gtest/gtest.h>

#include "core/baselines/octomap_plane.h"
#include "reefmap/datasets/map_io/octomap_io.h"
#include "reefmap/datasets/map_io/ply_io.h"
#include "support/expect_error.h"
#include "support/temp_dir.h"

namespace reefmap::testing {
namespace {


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

}  // namespace
}  // namespace reefmap::testing
