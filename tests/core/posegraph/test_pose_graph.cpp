#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "reefmap/core/posegraph/ground_truth_loop_detector.h"
#include "reefmap/core/posegraph/keyframe_graph.h"
#include "reefmap/core/posegraph/pose_graph_optimizer.h"
#include "reefmap/core/posegraph/surfel_deformation.h"
#include "reefmap/core/surfel/surfel_map.h"

namespace reefmap {
namespace {

// Ground truth: 1.25 laps of a circle of radius 4 m, camera looking outwards-down, 48 keyframes
// per lap. Odometry: ground-truth steps with a yaw bias and seeded Gaussian noise.
struct DriftedLoop {
  std::vector<SE3d> gt, odom;
};

DriftedLoop MakeDriftedLoop(std::uint64_t seed) {
  DriftedLoop loop;
  const int per_lap = 48, n = 60;
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * M_PI * i / per_lap;
    const Eigen::Matrix3d R = (Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(-M_PI / 2 - 0.3, Eigen::Vector3d::UnitX()))
                                  .toRotationMatrix();
    loop.gt.push_back(MakeSE3(R, Eigen::Vector3d(4 * std::cos(a), 4 * std::sin(a), 1.0)));
  }
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  loop.odom.push_back(loop.gt[0]);
  for (int i = 1; i < n; ++i) {
    SE3d step = Inverse(loop.gt[i - 1]) * loop.gt[i];
    const Eigen::Vector3d rot_noise(0.002 * noise(rng), 0.002 * noise(rng),
                                    0.01 + 0.002 * noise(rng));
    step.linear() = step.linear() *
                    Eigen::AngleAxisd(rot_noise.norm(), rot_noise.normalized()).toRotationMatrix();
    step.translation() += Eigen::Vector3d(noise(rng), noise(rng), noise(rng)) * 0.01;
    loop.odom.push_back(Orthonormalized(loop.odom.back() * step));
  }
  return loop;
}

double Ate(const KeyframeGraph& graph, const std::vector<SE3d>& gt) {
  // RMSE of keyframe positions; both trajectories start at the same fixed pose, so no alignment.
  double sum = 0.0;
  for (KeyframeId k = 0; k < graph.size(); ++k) {
    sum += (graph[k].T_W_K.translation() - gt[k].translation()).squaredNorm();
  }
  return std::sqrt(sum / graph.size());
}

KeyframeGraph BuildGraph(const DriftedLoop& loop, std::mt19937_64* rng,
                         const LoopClosureOptions& loop_options, int local_hops) {
  KeyframeGraph graph;
  for (std::size_t i = 0; i < loop.gt.size(); ++i) {
    Keyframe k;
    k.frame_index = i;
    k.T_W_K = k.T_W_K_odom = loop.odom[i];
    k.T_W_K_gt = loop.gt[i];
    const KeyframeId id = graph.AddKeyframe(k);
    if (id > 0) {
      PoseGraphEdge e;
      e.from = id - 1;
      e.to = id;
      e.T_from_to = Inverse(loop.odom[i - 1]) * loop.odom[i];
      e.translation_sigma_m = 0.01;
      e.rotation_sigma_rad = 0.01;
      graph.AddEdge(e);
    }
    if (auto edge =
            DetectGroundTruthLoop(graph, id, graph.LocalMap(id, local_hops), loop_options, rng)) {
      graph.AddEdge(*edge);
    }
  }
  return graph;
}

TEST(PoseGraph, OptimisationOnDriftedLoopCutsAteFiveFoldAndSurfelsFollow) {
  const DriftedLoop loop = MakeDriftedLoop(7);
  std::mt19937_64 rng(1);
  LoopClosureOptions lc;
  lc.max_distance_m = 0.6;
  KeyframeGraph graph = BuildGraph(loop, &rng, lc, 3);
  ASSERT_GE(graph.num_loop_edges(), 8u) << "the revisited quarter lap must produce loops";
  for (const PoseGraphEdge& e : graph.edges()) {
    if (e.type == EdgeType::kLoop) {
      EXPECT_GE(e.to - e.from, 40u) << "loop between neighbours";
    }
  }

  // Surfels attached to every keyframe, placed from the drifted poses.
  SurfelMap map;
  std::vector<Eigen::Vector3d> p_K, n_K;
  std::vector<SurfelSlot> slots;
  std::vector<SE3d> before;
  for (KeyframeId k = 0; k < graph.size(); ++k) before.push_back(graph[k].T_W_K);
  for (KeyframeId k = 0; k < graph.size(); ++k) {
    for (int j = 0; j < 3; ++j) {
      p_K.emplace_back(0.1 * j, -0.2, 2.0 + j);
      n_K.push_back(Eigen::Vector3d(0.1 * j, 0.3, -1.0).normalized());
      Surfel s;
      s.p_W = (before[k] * p_K.back()).cast<float>();
      s.n_W = (before[k].linear() * n_K.back()).cast<float>();
      s.keyframe = k;
      slots.push_back(map.Allocate(s));
    }
  }
  map.UpdateActiveKeyframes({static_cast<KeyframeId>(graph.size() - 1)});  // most inactive

  const double ate_before = Ate(graph, loop.gt);
  const PoseGraphSummary summary = OptimizePoseGraph(PoseGraphOptimizerOptions(), &graph);
  ASSERT_TRUE(summary.solved) << summary.brief_report;
  EXPECT_LT(summary.final_cost, summary.initial_cost);
  const double ate_after = Ate(graph, loop.gt);
  EXPECT_GT(ate_before, 0.2) << "the test loop must drift noticeably";
  EXPECT_LT(ate_after * 5.0, ate_before)
      << "ATE before " << ate_before << " m, after " << ate_after;
  EXPECT_TRUE(graph[0].T_W_K.isApprox(before[0], 1e-12)) << "the first keyframe is the anchor";

  std::vector<SE3d> after;
  for (KeyframeId k = 0; k < graph.size(); ++k) after.push_back(graph[k].T_W_K);
  EXPECT_EQ(DeformSurfels(before, after, &map), map.size() - 3) << "all but keyframe 0's move";
  for (std::size_t i = 0; i < slots.size(); ++i) {
    const Surfel& s = map[slots[i]];
    const Eigen::Vector3d expected_p = after[s.keyframe] * p_K[i];
    const Eigen::Vector3d expected_n = after[s.keyframe].linear() * n_K[i];
    EXPECT_LT((s.p_W.cast<double>() - expected_p).norm(), 2e-5) << "surfel " << i;
    EXPECT_LT((s.n_W.cast<double>() - expected_n).norm(), 1e-5) << "surfel " << i;
  }
}

TEST(PoseGraph, LoopDetectorIsSeededAndHonoursMissRateAndNoise) {
  const DriftedLoop loop = MakeDriftedLoop(3);
  LoopClosureOptions lc;
  lc.max_distance_m = 0.6;
  std::mt19937_64 rng_a(5), rng_b(5);
  const KeyframeGraph all = BuildGraph(loop, &rng_a, lc, 3);
  lc.miss_rate = 0.5;
  lc.translation_noise_m = 0.05;
  std::mt19937_64 rng_c(11), rng_d(11);
  const KeyframeGraph some = BuildGraph(loop, &rng_c, lc, 3);
  const KeyframeGraph same = BuildGraph(loop, &rng_d, lc, 3);
  EXPECT_LT(some.num_loop_edges(), all.num_loop_edges());
  EXPECT_GT(some.num_loop_edges(), 0u);
  ASSERT_EQ(some.edges().size(), same.edges().size());
  double max_error = 0.0;
  for (std::size_t i = 0; i < some.edges().size(); ++i) {
    const PoseGraphEdge& e = some.edges()[i];
    EXPECT_EQ(e.from, same.edges()[i].from);
    EXPECT_TRUE(e.T_from_to.isApprox(same.edges()[i].T_from_to)) << "same seed, same noise";
    if (e.type != EdgeType::kLoop) continue;
    const SE3d truth = Inverse(loop.gt[e.from]) * loop.gt[e.to];
    max_error = std::max(max_error, (e.T_from_to.translation() - truth.translation()).norm());
  }
  EXPECT_GT(max_error, 0.01) << "translation noise must reach the constraints";
  EXPECT_LT(max_error, 0.05 * 6) << "noise beyond 6σ·√3 is implausible";
  lc.miss_rate = 1.0;
  EXPECT_NE(lc.Validate().message().find("miss_rate"), std::string::npos);
}

}  // namespace
}  // namespace reefmap
