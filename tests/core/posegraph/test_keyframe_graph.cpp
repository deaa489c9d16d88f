#include <algorithm>
#include <set>
#include <vector>

#include <gtest/gtest.h>

#include "reefmap/core/posegraph/keyframe_graph.h"
#include "reefmap/core/posegraph/keyframe_selection.h"

namespace reefmap {
namespace {

// Chain 0–1–…–9 plus loop edges 9–2 and 6–0:
//   hop distances from 9: 9:0, 8:1, 2:1, 7:2, 1:2, 3:2, 6:3, 0:3, 4:3, 5:4.
KeyframeGraph HandBuiltGraph() {
  KeyframeGraph graph;
  for (int i = 0; i < 10; ++i) graph.AddKeyframe(Keyframe());
  for (KeyframeId i = 0; i + 1 < 10; ++i) {
    PoseGraphEdge e;
    e.from = i;
    e.to = i + 1;
    graph.AddEdge(e);
  }
  for (auto [a, b] : {std::pair<KeyframeId, KeyframeId>{2, 9}, {0, 6}}) {
    PoseGraphEdge e;
    e.from = a;
    e.to = b;
    e.type = EdgeType::kLoop;
    graph.AddEdge(e);
  }
  return graph;
}

std::set<KeyframeId> AsSet(const std::vector<KeyframeId>& v) { return {v.begin(), v.end()}; }

TEST(KeyframeGraph, LocalMapReturnsExactlyTheKeyframesWithinTheHopLimit) {
  const KeyframeGraph graph = HandBuiltGraph();
  EXPECT_EQ(graph.num_loop_edges(), 2u);
  EXPECT_EQ(AsSet(graph.LocalMap(9, 0)), (std::set<KeyframeId>{9}));
  EXPECT_EQ(AsSet(graph.LocalMap(9, 1)), (std::set<KeyframeId>{9, 8, 2}));
  EXPECT_EQ(AsSet(graph.LocalMap(9, 2)), (std::set<KeyframeId>{9, 8, 2, 7, 1, 3}));
  EXPECT_EQ(AsSet(graph.LocalMap(9, 3)), (std::set<KeyframeId>{9, 8, 2, 7, 1, 3, 6, 0, 4}));
  EXPECT_EQ(graph.LocalMap(9, 4).size(), 10u);
  EXPECT_EQ(graph.LocalMap(9, 100).size(), 10u);
  EXPECT_EQ(AsSet(graph.LocalMap(4, 1)), (std::set<KeyframeId>{3, 4, 5}));
}

TEST(KeyframeGraph, LocalMapIsInBfsOrderWithoutDuplicates) {
  const KeyframeGraph graph = HandBuiltGraph();
  const std::vector<KeyframeId> order = graph.LocalMap(9, 3);
  ASSERT_FALSE(order.empty());
  EXPECT_EQ(order.front(), 9u);
  const std::vector<int> hops = {3, 2, 1, 2, 3, 4, 3, 2, 1, 0};  // hop distance from 9, by id
  for (std::size_t i = 1; i < order.size(); ++i) {
    EXPECT_LE(hops[order[i - 1]], hops[order[i]]) << "position " << i;
  }
  EXPECT_EQ(AsSet(order).size(), order.size());
  // Repeated searches give the same answer (the visited marks are reset correctly).
  for (int i = 0; i < 5; ++i) EXPECT_EQ(graph.LocalMap(9, 3), order);
}

// A lawnmower survey: two lanes of five keyframes, 1 m apart along x, the second lane 2.5 m from
// the first in y and flown back (keyframe 5 lies beside 4, keyframe 9 beside 0). Only the chain
// links them: 0 and 9 are nine hops apart.
KeyframeGraph TwoLaneSurvey() {
  KeyframeGraph graph;
  for (int i = 0; i < 10; ++i) {
    Keyframe k;
    const double x = i < 5 ? i : 9 - i;
    k.T_W_K.translation() = Eigen::Vector3d(x, i < 5 ? 0.0 : 2.5, 6.0);
    graph.AddKeyframe(k);
  }
  for (KeyframeId i = 0; i + 1 < 10; ++i) {
    PoseGraphEdge e;
    e.from = i;
    e.to = i + 1;
    graph.AddEdge(e);
  }
  return graph;
}

TEST(KeyframeGraph, LocalMapWithARadiusAddsTheNeighbouringLane) {
  const KeyframeGraph graph = TwoLaneSurvey();
  // From keyframe 9 (x 0, lane 2): two hops give 7, 8, 9; within 3 m lie the keyframes of lane 1
  // with x ≤ sqrt(9 − 6.25) = 1.66 (0 and 1) and of lane 2 with x ≤ 3 (6–9).
  const std::vector<KeyframeId> local = graph.LocalMap(9, 2, 3.0);
  EXPECT_EQ(AsSet(local), (std::set<KeyframeId>{0, 1, 6, 7, 8, 9}));
  EXPECT_EQ(AsSet(local).size(), local.size()) << "no duplicates";
  // The graph's part comes first, in BFS order, then the rest in id order.
  ASSERT_EQ(local.size(), 6u);
  EXPECT_EQ(std::vector<KeyframeId>(local.begin(), local.begin() + 3),
            graph.LocalMap(9, 2));
  EXPECT_EQ(std::vector<KeyframeId>(local.begin() + 3, local.end()),
            (std::vector<KeyframeId>{0, 1, 6}));
  // A radius short of the lane spacing adds only the lane's own keyframes; 0 adds nothing.
  EXPECT_EQ(AsSet(graph.LocalMap(9, 0, 2.4)), (std::set<KeyframeId>{7, 8, 9}));
  EXPECT_EQ(graph.LocalMap(9, 2, 0.0), graph.LocalMap(9, 2));
  // The radius is measured on the current estimate: moving keyframe 0 away drops it.
  KeyframeGraph moved = TwoLaneSurvey();
  moved[0].T_W_K.translation().z() = 10.0;
  EXPECT_EQ(AsSet(moved.LocalMap(9, 2, 3.0)), (std::set<KeyframeId>{1, 6, 7, 8, 9}));
}

TEST(KeyframeGraph, DuplicateEdgesDoNotDuplicateNeighbours) {
  KeyframeGraph graph;
  graph.AddKeyframe(Keyframe());
  graph.AddKeyframe(Keyframe());
  PoseGraphEdge e;
  e.from = 0;
  e.to = 1;
  graph.AddEdge(e);
  std::swap(e.from, e.to);
  graph.AddEdge(e);
  EXPECT_EQ(graph.edges().size(), 2u);
  EXPECT_EQ(graph.neighbours(0).size(), 1u);
  EXPECT_EQ(graph.LocalMap(0, 1).size(), 2u);
}

TEST(KeyframeSelection, TriggersOnTranslationRotationAndOverlap) {
  KeyframeSelectionOptions o;
  o.min_translation_m = 0.3;
  o.min_rotation_deg = 15.0;
  o.min_overlap_ratio = 0.6;
  const SE3d T_W_K = MakeSE3(Eigen::Matrix3d::Identity(), Eigen::Vector3d(1, 2, 3));
  SE3d T = T_W_K;
  EXPECT_FALSE(IsNewKeyframe(T_W_K, T, 1.0, o));
  T.translation() += Eigen::Vector3d(0.2, 0.0, 0.0);
  EXPECT_FALSE(IsNewKeyframe(T_W_K, T, 0.9, o));
  T.translation() += Eigen::Vector3d(0.0, 0.25, 0.0);  // 0.32 m in total
  EXPECT_TRUE(IsNewKeyframe(T_W_K, T, 0.9, o));
  T = T_W_K;
  T.linear() = Eigen::AngleAxisd(14.0 * M_PI / 180, Eigen::Vector3d::UnitY()).toRotationMatrix();
  EXPECT_FALSE(IsNewKeyframe(T_W_K, T, 0.9, o));
  T.linear() = Eigen::AngleAxisd(16.0 * M_PI / 180, Eigen::Vector3d::UnitY()).toRotationMatrix();
  EXPECT_TRUE(IsNewKeyframe(T_W_K, T, 0.9, o));
  EXPECT_TRUE(IsNewKeyframe(T_W_K, T_W_K, 0.5, o)) << "low overlap alone must trigger";
  o.min_overlap_ratio = 1.5;
  EXPECT_NE(o.Validate().message().find("min_overlap_ratio"), std::string::npos);
}

}  // namespace
}  // namespace reefmap
