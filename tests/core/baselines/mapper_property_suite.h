#pragma once
// The fixture of the Mapper property suite: each TEST_P runs once per MapperCase
// (mapper_cases.h) on the tilted plane of plane_scene.h. Each test binary that defines suite
// tests instantiates them with the prefixes AllMappers and LabelFree and MapperCaseName, so that
// every binary names its tests alike (AllMappers/MapperPropertyTest.X/surfel).

#include <cstdint>
#include <memory>
#include <string>

#include <gtest/gtest.h>

#include "core/baselines/mapper_cases.h"
#include "core/baselines/plane_scene.h"
#include "support/fixtures.h"

namespace reefmap::testing {

inline constexpr int kFrames = 4;

class MapperPropertyTest : public ::testing::TestWithParam<MapperCase> {
 protected:
  // Label-free cases: no classes, and frames without labels.
  ClassList Classes() const { return GetParam().label_free ? ClassList() : TwoClasses(); }
  std::unique_ptr<Mapper> Make() const { return GetParam().make(PlaneCamera(), Classes()); }
  Frame Input(Frame frame) const {
    if (GetParam().label_free) frame.labels.release();
    return frame;
  }

  // Integrates the plane frames, expecting each to be accepted.
  void IntegratePlane(Mapper* mapper) const {
    for (int i = 0; i < kFrames; ++i) {
      const IntegrateResult r = mapper->Integrate(Input(PlaneFrame(PlaneCamera(), i)));
      ASSERT_TRUE(r.status.ok()) << r.status.message();
    }
    mapper->Finish();
  }
};

// The properties only label-free mappers have, run over LabelFreeMapperCases() alone.
class LabelFreeMapperTest : public MapperPropertyTest {};

// The label-free map must be the labelled map's geometry, element by element, with the
// documented placeholder (label kUnknownClassId, confidence and entropy 0) instead of labels.
// `labelled_has_labels`: the labelled map must carry some real label, so that the comparison
// shows the labels were dropped rather than never fused.
inline void ExpectSameGeometryWithoutLabels(const Mapper& labelled, const Mapper& label_free,
                                            bool labelled_has_labels) {
  const MapCloud a = labelled.ExportCloud(), b = label_free.ExportCloud();
  ASSERT_FALSE(b.elements.empty());
  ASSERT_EQ(a.elements.size(), b.elements.size());
  std::size_t labelled_known = 0;
  for (std::size_t i = 0; i < a.elements.size(); ++i) {
    const MapElement& e = a.elements[i];
    const MapElement& f = b.elements[i];
    // Colours are left out: OctoMap cells show their class colour, having no RGB of their own.
    ASSERT_TRUE(e.p_W == f.p_W && e.n_W == f.n_W && e.radius_m == f.radius_m &&
                e.weight == f.weight)
        << "element " << i << ": labelled p " << e.p_W.transpose() << " weight " << e.weight
        << ", label-free p " << f.p_W.transpose() << " weight " << f.weight;
    ASSERT_EQ(f.label, kUnknownClassId) << "element " << i;
    ASSERT_EQ(f.confidence, 0.0f) << "element " << i;
    ASSERT_EQ(f.entropy, 0.0f) << "element " << i;
    labelled_known += e.label != kUnknownClassId ? 1 : 0;
  }
  if (labelled_has_labels) {
    EXPECT_GT(labelled_known, a.elements.size() / 2);
  }
  const MapMesh ma = labelled.ExportMesh(), mb = label_free.ExportMesh();
  EXPECT_EQ(ma.vertices_W, mb.vertices_W);
  EXPECT_EQ(ma.triangles, mb.triangles);
  for (std::uint16_t label : mb.vertex_labels) ASSERT_EQ(label, kUnknownClassId);
  EXPECT_EQ(labelled.Stats().num_elements, label_free.Stats().num_elements);
}

inline std::string MapperCaseName(const ::testing::TestParamInfo<MapperCase>& info) {
  return info.param.name;
}

}  // namespace reefmap::testing
