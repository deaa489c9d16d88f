// The property suite every Mapper passes, run over AllMapperCases() and, without classes and
// labels, over LabelFreeMapperCases() (mapper_property_suite.h). The suite's file properties
// run with the map files (tests/datasets/map_io/test_mapper_ply.cpp) and with generated
// sequences (tests/experiments/test_label_free_recording.cpp).

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <utility>

#include <gtest/gtest.h>

#include "core/baselines/mapper_property_suite.h"

namespace reefmap::testing {
namespace {

// Element-by-element equality with the first difference printed.
void ExpectSameCloud(const MapCloud& expected, const MapCloud& actual) {
  ASSERT_EQ(expected.elements.size(), actual.elements.size());
  for (std::size_t i = 0; i < expected.elements.size(); ++i) {
    const MapElement& e = expected.elements[i];
    const MapElement& a = actual.elements[i];
    ASSERT_TRUE(e.p_W == a.p_W && e.n_W == a.n_W && e.label == a.label &&
                e.confidence == a.confidence && e.weight == a.weight && e.r == a.r)
        << "element " << i << ": expected p " << e.p_W.transpose() << " label " << e.label
        << " weight " << e.weight << ", actual p " << a.p_W.transpose() << " label " << a.label
        << " weight " << a.weight;
  }
}

TEST_P(MapperPropertyTest, PlaneGivesSurfaceWithinToleranceAndCoversObservedArea) {
  auto mapper = Make();
  IntegratePlane(mapper.get());
  const MapCloud cloud = mapper->ExportCloud();
  ASSERT_FALSE(cloud.elements.empty());
  const float res = GetParam().resolution_m;
  const float tolerance = 1.0f * res;
  std::size_t off_plane = 0;
  float worst = 0.0f;
  // Coverage: cells of 2·res over the observed region that hold at least one element.
  std::set<std::pair<int, int>> covered;
  for (const MapElement& e : cloud.elements) {
    const float dist = std::abs(e.p_W.z() - float(kPlaneZ));
    worst = std::max(worst, dist);
    if (dist > tolerance) ++off_plane;
    if (InObservedRegion(e.p_W)) {
      covered.emplace(int(std::floor(e.p_W.x() / (2 * res))), int(std::floor(e.p_W.y() / (2 * res))));
    }
  }
  EXPECT_EQ(off_plane, 0u) << "worst distance to the plane " << worst << " m, tolerance "
                           << tolerance << " m";
  const int cells_x = int(std::round(0.6f / (2 * res))), cells_y = int(std::round(0.4f / (2 * res)));
  const double coverage = double(covered.size()) / double(cells_x * cells_y);
  EXPECT_GE(coverage, 0.95) << covered.size() << " of " << cells_x * cells_y << " cells covered";
  EXPECT_EQ(mapper->Stats().frames_integrated, std::size_t(kFrames));
}

TEST_P(MapperPropertyTest, EmptyFrameChangesNothing) {
  auto mapper = Make();
  IntegratePlane(mapper.get());
  const MapCloud before = mapper->ExportCloud();
  const MapperStats stats_before = mapper->Stats();
  const IntegrateResult r = mapper->Integrate(Input(EmptyFrame(PlaneCamera(), 1)));
  EXPECT_TRUE(r.status.ok()) << r.status.message();
  ExpectSameCloud(before, mapper->ExportCloud());
  EXPECT_EQ(stats_before.num_elements, mapper->Stats().num_elements);
  EXPECT_EQ(stats_before.map_bytes, mapper->Stats().map_bytes);
}

TEST_P(MapperPropertyTest, SameFramesGiveIdenticalMaps) {
  auto a = Make();
  auto b = Make();
  IntegratePlane(a.get());
  IntegratePlane(b.get());
  ExpectSameCloud(a->ExportCloud(), b->ExportCloud());
  const MapMesh ma = a->ExportMesh(), mb = b->ExportMesh();
  EXPECT_EQ(ma.vertices_W, mb.vertices_W);
  EXPECT_EQ(ma.triangles, mb.triangles);
  EXPECT_EQ(a->Stats().map_bytes, b->Stats().map_bytes);
}

TEST_P(MapperPropertyTest, NonFinitePoseIsRejectedNamingTheFrameAndLeavesTheMapUnchanged) {
  auto mapper = Make();
  IntegratePlane(mapper.get());
  const MapCloud before = mapper->ExportCloud();
  Frame bad = Input(PlaneFrame(PlaneCamera(), 2));
  bad.index = 7;
  bad.T_W_C.matrix()(1, 3) = std::numeric_limits<double>::quiet_NaN();
  const IntegrateResult r = mapper->Integrate(bad);
  ASSERT_FALSE(r.status.ok());
  EXPECT_NE(r.status.message().find("frame 7"), std::string::npos) << r.status.message();
  ExpectSameCloud(before, mapper->ExportCloud());
  EXPECT_EQ(mapper->Stats().frames_rejected, 1u);
  EXPECT_EQ(mapper->Stats().frames_integrated, std::size_t(kFrames));

  Frame no_pose = Input(PlaneFrame(PlaneCamera(), 2));
  no_pose.index = 8;
  no_pose.has_pose = false;
  const IntegrateResult r2 = mapper->Integrate(no_pose);
  ASSERT_FALSE(r2.status.ok());
  EXPECT_NE(r2.status.message().find("frame 8"), std::string::npos) << r2.status.message();
  ExpectSameCloud(before, mapper->ExportCloud());
}

TEST_P(MapperPropertyTest, WrongImageSizeIsRejectedNamingTheFrame) {
  auto mapper = Make();
  Frame bad = Input(PlaneFrame(PlaneCamera(), 0));
  bad.index = 3;
  bad.depth_m = cv::Mat(10, 10, CV_32FC1, cv::Scalar(1.0f));
  const IntegrateResult r = mapper->Integrate(bad);
  ASSERT_FALSE(r.status.ok());
  EXPECT_NE(r.status.message().find("frame 3"), std::string::npos) << r.status.message();
  EXPECT_TRUE(mapper->ExportCloud().elements.empty());
}

TEST_P(MapperPropertyTest, HalfLabelledPlaneEndsLabelledByHalf) {
  if (!GetParam().fuses_labels || GetParam().label_free) {
    GTEST_SKIP() << GetParam().name << " is geometry only";
  }
  auto mapper = Make();
  IntegratePlane(mapper.get());
  const float margin = 2.0f * GetParam().resolution_m;
  std::size_t judged = 0, correct = 0;
  for (const MapElement& e : mapper->ExportCloud().elements) {
    if (std::abs(e.p_W.x()) < margin) continue;  // voxels straddling the class border
    ++judged;
    correct += e.label == (e.p_W.x() > 0.0f ? 1 : 0) ? 1 : 0;
  }
  ASSERT_GT(judged, 100u);
  EXPECT_GT(double(correct) / double(judged), 0.95) << correct << " of " << judged;
}

TEST_P(LabelFreeMapperTest, MapIsTheLabelledGeometryWithUnknownLabels) {
  auto label_free = Make();
  IntegratePlane(label_free.get());
  auto labelled = GetParam().make(PlaneCamera(), TwoClasses());
  for (int i = 0; i < kFrames; ++i) {
    ASSERT_TRUE(labelled->Integrate(PlaneFrame(PlaneCamera(), i)).status.ok());
  }
  labelled->Finish();
  ExpectSameGeometryWithoutLabels(*labelled, *label_free, GetParam().fuses_labels);
}

INSTANTIATE_TEST_SUITE_P(AllMappers, MapperPropertyTest, ::testing::ValuesIn(AllMapperCases()),
                         MapperCaseName);
INSTANTIATE_TEST_SUITE_P(LabelFree, MapperPropertyTest,
                         ::testing::ValuesIn(LabelFreeMapperCases()), MapperCaseName);
INSTANTIATE_TEST_SUITE_P(LabelFree, LabelFreeMapperTest,
                         ::testing::ValuesIn(LabelFreeMapperCases()), MapperCaseName);

}  // namespace
}  // namespace reefmap::testing
