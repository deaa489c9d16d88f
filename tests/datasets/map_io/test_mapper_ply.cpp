// The Mapper property suite's map-file property: every mapper's exported cloud reloads from
// PLY (datasets/map_io) as it was written.

#include <gtest/gtest.h>

#include "core/baselines/mapper_property_suite.h"
#include "reefmap/datasets/map_io/ply_io.h"
#include "support/temp_dir.h"

namespace reefmap::testing {
namespace {

TEST_P(MapperPropertyTest, ExportedPlyReloadsWithPositionsAndLabels) {
  auto mapper = Make();
  IntegratePlane(mapper.get());
  const MapCloud cloud = mapper->ExportCloud();
  TempDir dir;
  WriteCloudPly(dir / "map.ply", cloud);
  const MapCloud loaded = ReadCloudPly(dir / "map.ply");
  ASSERT_EQ(loaded.elements.size(), cloud.elements.size());
  for (std::size_t i = 0; i < cloud.elements.size(); ++i) {
    ASSERT_EQ(loaded.elements[i].p_W, cloud.elements[i].p_W) << "element " << i;
    ASSERT_EQ(loaded.elements[i].label, cloud.elements[i].label) << "element " << i;
    ASSERT_EQ(loaded.elements[i].n_W, cloud.elements[i].n_W) << "element " << i;
  }
}

INSTANTIATE_TEST_SUITE_P(AllMappers, MapperPropertyTest, ::testing::ValuesIn(AllMapperCases()),
                         MapperCaseName);
INSTANTIATE_TEST_SUITE_P(LabelFree, MapperPropertyTest,
                         ::testing::ValuesIn(LabelFreeMapperCases()), MapperCaseName);

}  // namespace
}  // namespace reefmap::testing
