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
