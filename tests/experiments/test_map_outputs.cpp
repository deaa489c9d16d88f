// The files WriteMapOutputs writes for every mapper: the map cloud always, and a mapper's native
// map (OctoMap's octree with its labels beside it) through Mapper::VisitNativeOutputs.

#include <filesystem>

#include <gtest/gtest.h>

#include "core/baselines/mapper_cases.h"
#include "core/baselines/plane_scene.h"
#include "reefmap/datasets/map_io/octomap_io.h"
#include "reefmap/datasets/map_io/ply_io.h"
#include "reefmap/experiments/map_outputs.h"
#include "support/fixtures.h"
#include "support/temp_dir.h"

namespace reefmap::testing {
namespace {

namespace fs = std::filesystem;

class MapOutputsTest : public ::testing::TestWithParam<MapperCase> {};

TEST_P(MapOutputsTest, NativeMapIsWrittenBesideTheCloudOnlyWhenTheMapperHasOne) {
  auto mapper = GetParam().make(PlaneCamera(), TwoClasses());
  for (int i = 0; i < 3; ++i) ASSERT_TRUE(mapper->Integrate(PlaneFrame(PlaneCamera(), i)).status.ok());
  mapper->Finish();
  TempDir dir;
  MapOutputOptions options;
  options.pcd = false;
  WriteMapOutputs(*mapper, TwoClasses(), dir.path(), options);
  const MapCloud cloud = mapper->ExportCloud();
  EXPECT_EQ(ReadCloudPly(dir / "map.ply").elements.size(), cloud.elements.size());
  EXPECT_FALSE(fs::exists(dir / "map.pcd"));
  if (!GetParam().native_octree) {
    EXPECT_FALSE(fs::exists(dir / "map.ot"));
    EXPECT_FALSE(fs::exists(dir / "map_labels.ply"));
    return;
  }
  const std::unique_ptr<octomap::OcTree> tree = ReadOctoMap(dir / "map.ot");
  std::size_t occupied = 0;
  for (auto it = tree->begin_leafs(); it != tree->end_leafs(); ++it) {
    occupied += tree->isNodeOccupied(*it) ? 1 : 0;
  }
  EXPECT_GT(occupied, 0u);
  const MapCloud labels = ReadCloudPly(dir / "map_labels.ply");
  ASSERT_EQ(labels.elements.size(), cloud.elements.size());
  for (std::size_t i = 0; i < cloud.elements.size(); ++i) {
    ASSERT_EQ(labels.elements[i].p_W, cloud.elements[i].p_W) << "element " << i;
    ASSERT_EQ(labels.elements[i].label, cloud.elements[i].label) << "element " << i;
    const octomap::OcTreeNode* node = tree->search(
        labels.elements[i].p_W.x(), labels.elements[i].p_W.y(), labels.elements[i].p_W.z());
    ASSERT_TRUE(node != nullptr && tree->isNodeOccupied(node)) << "element " << i;
  }
}

INSTANTIATE_TEST_SUITE_P(AllMappers, MapOutputsTest, ::testing::ValuesIn(AllMapperCases()),
                         [](const ::testing::TestParamInfo<MapperCase>& info) {
                           return info.param.name;
                         });

}  // namespace
}  // namespace reefmap::testing
