// OctoMapMapper: options and per-voxel semantics (the .ot/.bt round trips and the label side
// export are tested with the map files, tests/datasets/map_io/test_octomap_files.cpp).

#include <gtest/gtest.h>

#include "core/baselines/octomap_plane.h"
#include "reefmap/core/baselines/octomap_mapper.h"
#include "support/expect_error.h"
#include "support/fixtures.h"

namespace reefmap::testing {
namespace {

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
