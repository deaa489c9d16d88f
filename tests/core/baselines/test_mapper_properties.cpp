// The property suite every Mapper passes, run over AllMapperCases() and, without classes and
// labels, over LabelFreeMapperCases() (mapper_property_suite.h). The suite's file properties
// run with the map files (tests/datasets/map_io/test_mapper_ply.cpp) and with generated
// sequences (tests/experiments/test_label_free_recording.cpp).

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <set>
#include <utility>

#include <gtest/gtest.h>
#include <octomap/OcTree.h>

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

// Frames that break the Frame contract, each with the reason Frame::ValidateForIntegration gives.
std::vector<Frame> InvalidFrames(const Frame& good) {
  std::vector<Frame> frames;
  const auto add = [&](std::size_t index, const std::function<void(Frame*)>& spoil) {
    Frame f = good;
    f.index = index;
    spoil(&f);
    frames.push_back(f);
  };
  add(10, [](Frame* f) { f->T_W_C.matrix()(0, 3) = std::numeric_limits<double>::infinity(); });
  add(11, [](Frame* f) { f->has_pose = false; });
  add(12, [](Frame* f) { f->T_W_C_gt = SE3d::Identity(); f->T_W_C_gt->matrix()(2, 2) = std::nan(""); });
  add(13, [](Frame* f) { f->depth_m = cv::Mat(); });
  add(14, [](Frame* f) { f->depth_m = cv::Mat(48, 63, CV_32FC1, cv::Scalar(1.0f)); });
  add(15, [](Frame* f) { f->depth_m = cv::Mat(48, 64, CV_16UC1, cv::Scalar(1000)); });
  add(16, [](Frame* f) { f->rgb = cv::Mat(47, 64, CV_8UC3, cv::Scalar(0, 0, 0)); });
  add(17, [](Frame* f) { f->labels = cv::Mat(48, 64, CV_8UC1, cv::Scalar(0)); });
  return frames;
}

// Integrate() of the base class checks every frame before the mapper sees it: the same frames are
// rejected with the same message by every mapper, no stage runs, and each is counted.
TEST_P(MapperPropertyTest, InvalidFramesAreRejectedByTheBaseClassWithOneMessage) {
  auto mapper = Make();
  IntegratePlane(mapper.get());
  const MapCloud before = mapper->ExportCloud();
  const std::vector<Frame> frames = InvalidFrames(Input(PlaneFrame(PlaneCamera(), 1)));
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const Frame& bad = frames[k];
    const Status expected = bad.ValidateForIntegration(PlaneCamera());
    ASSERT_FALSE(expected.ok()) << "frame " << bad.index << " is meant to be invalid";
    const IntegrateResult r = mapper->Integrate(bad);
    ASSERT_FALSE(r.status.ok()) << "frame " << bad.index;
    EXPECT_EQ(r.status.message(), expected.message());
    EXPECT_NE(r.status.message().find("frame " + std::to_string(bad.index)), std::string::npos);
    EXPECT_TRUE(r.timings.stages_ms.empty()) << "frame " << bad.index << " reached a stage";
    EXPECT_EQ(mapper->Stats().frames_rejected, k + 1);
    EXPECT_EQ(mapper->Stats().frames_integrated, std::size_t(kFrames));
  }
  ExpectSameCloud(before, mapper->ExportCloud());
}

std::vector<std::string> StageNames(const IntegrateResult& r) {
  std::vector<std::string> names;
  for (const auto& stage : r.timings.stages_ms) names.push_back(stage.first);
  EXPECT_EQ(r.timings.cpu_ms.size(), names.size());
  return names;
}

// timings.csv has one column per stage: a frame without valid depth, first or later, reports
// every stage of a normal frame, in the same order.
TEST_P(MapperPropertyTest, EmptyFrameReportsTheStagesOfANormalFrame) {
  auto mapper = Make();
  const IntegrateResult first_empty = mapper->Integrate(Input(EmptyFrame(PlaneCamera(), 0)));
  const IntegrateResult normal = mapper->Integrate(Input(PlaneFrame(PlaneCamera(), 1)));
  const IntegrateResult later_empty = mapper->Integrate(Input(EmptyFrame(PlaneCamera(), 2)));
  ASSERT_TRUE(first_empty.status.ok() && normal.status.ok() && later_empty.status.ok());
  const std::vector<std::string> stages = StageNames(normal);
  ASSERT_GE(stages.size(), 2u);
  EXPECT_EQ(StageNames(first_empty), stages);
  EXPECT_EQ(StageNames(later_empty), stages);
}

// Frame i of a straight flight along x, 0.4 m per frame (a keyframe each: the selection's
// min_translation_m is 0.3), looking straight down. A horizontal shift leaves the depth of the
// infinite plane unchanged, so frame 0's images hold for every pose.
Frame TranslatedPlaneFrame(const Frame& frame0, int i) {
  Frame f = frame0;
  f.index = std::size_t(i);
  f.stamp = 0.1 * i;
  f.T_W_C.translation().x() += 0.4 * i;
  return f;
}

TEST_P(MapperPropertyTest, KeyframeTrajectoryThroughTheBaseClass) {
  auto mapper = Make();
  const Frame frame0 = Input(PlaneFrame(PlaneCamera(), 0));
  ASSERT_TRUE(frame0.T_W_C.rotation().col(2).isApprox(-Eigen::Vector3d::UnitZ()));  // no tilt
  std::vector<Frame> frames;
  for (int i = 0; i < 4; ++i) {
    frames.push_back(TranslatedPlaneFrame(frame0, i));
    ASSERT_TRUE(mapper->Integrate(frames.back()).status.ok()) << "frame " << i;
  }
  mapper->Finish();
  const std::vector<KeyframePose> trajectory = mapper->KeyframeTrajectory();
  EXPECT_EQ(mapper->Stats().keyframes, trajectory.size());
  if (!GetParam().has_pose_graph) {
    EXPECT_TRUE(trajectory.empty()) << GetParam().name << " maps with the input poses";
    return;
  }
  ASSERT_EQ(trajectory.size(), frames.size());
  for (std::size_t k = 0; k < frames.size(); ++k) {
    EXPECT_EQ(trajectory[k].frame_index, frames[k].index);
    EXPECT_EQ(trajectory[k].stamp, frames[k].stamp);
    // No loop: the optimised poses are the input poses.
    EXPECT_TRUE(trajectory[k].T_W_K.matrix().isApprox(frames[k].T_W_C.matrix(), 1e-9))
        << "keyframe " << k;
    ASSERT_TRUE(trajectory[k].T_W_K_gt.has_value());
    EXPECT_TRUE(trajectory[k].T_W_K_gt->matrix().isApprox(frames[k].T_W_C.matrix(), 1e-12));
  }
}

// Collects what a mapper hands to VisitNativeOutputs.
struct RecordedNativeOutputs : NativeOutputVisitor {
  std::vector<std::size_t> occupied_leaves;  // per octree
  std::vector<MapCloud> labelled_voxels;
  std::size_t labelled_voxels_occupied = 0;  // elements whose position is an occupied leaf

  void OccupancyOctree(const octomap::OcTree& tree, const MapCloud& labelled) override {
    std::size_t occupied = 0;
    for (auto it = tree.begin_leafs(); it != tree.end_leafs(); ++it) {
      occupied += tree.isNodeOccupied(*it) ? 1 : 0;
    }
    occupied_leaves.push_back(occupied);
    for (const MapElement& e : labelled.elements) {
      const octomap::OcTreeNode* node = tree.search(e.p_W.x(), e.p_W.y(), e.p_W.z());
      labelled_voxels_occupied += node != nullptr && tree.isNodeOccupied(node) ? 1 : 0;
    }
    labelled_voxels.push_back(labelled);
  }
};

TEST_P(MapperPropertyTest, NativeOutputIsTheOccupancyOctreeOfOctoMapOnly) {
  auto mapper = Make();
  IntegratePlane(mapper.get());
  RecordedNativeOutputs recorded;
  mapper->VisitNativeOutputs(recorded);
  if (!GetParam().native_octree) {
    EXPECT_TRUE(recorded.labelled_voxels.empty()) << GetParam().name << " has no native map";
    return;
  }
  ASSERT_EQ(recorded.labelled_voxels.size(), 1u);
  EXPECT_GT(recorded.occupied_leaves[0], 0u);
  ExpectSameCloud(mapper->ExportCloud(), recorded.labelled_voxels[0]);
  EXPECT_EQ(recorded.labelled_voxels_occupied, recorded.labelled_voxels[0].elements.size());
}

TEST_P(MapperPropertyTest, BriefReportGivesTheCounts) {
  auto mapper = Make();
  IntegratePlane(mapper.get());
  Frame bad = Input(PlaneFrame(PlaneCamera(), 1));
  bad.has_pose = false;
  ASSERT_FALSE(mapper->Integrate(bad).status.ok());
  const MapperStats stats = mapper->Stats();
  const std::string report = stats.BriefReport();
  EXPECT_EQ(report.rfind(std::to_string(kFrames) + " frames integrated, 1 rejected; " +
                             std::to_string(stats.num_elements) + " elements, ",
                         0),
            0u)
      << report;
  EXPECT_NE(report.find("(" + std::to_string(stats.bytes_per_element) + " bytes each)"),
            std::string::npos)
      << report;
  const bool lists_keyframes = report.find(" keyframes") != std::string::npos;
  EXPECT_EQ(lists_keyframes, stats.keyframes > 0) << report;
  EXPECT_EQ(stats.keyframes > 0, GetParam().has_pose_graph) << report;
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
