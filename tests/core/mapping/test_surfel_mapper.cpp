#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "core/surfel/synthetic_superpixels.h"
#include "reefmap/core/mapping/surfel_mapper.h"
#include "reefmap/core/superpixel/slic.h"
#include "support/fixtures.h"

namespace reefmap {
namespace {

using testing::MakePlaneSuperpixels;
using testing::PosedFrame;
using testing::SmallCamera;

// Fronto-parallel plane at z = depth_m with vertical colour stripes (so SLIC has some texture).
Frame PlaneFrame(const PinholeCamera& camera, float depth_m) {
  return testing::StripedPlaneFrame(camera, depth_m, 20);
}

TEST(SurfelMapper, SameStaticViewFusedNTimesKeepsCountAndCountsN) {
  const PinholeCamera camera = SmallCamera();
  SurfelMapper mapper(camera, ClassList(), SurfelMapperOptions());
  const SE3d T_W_C = MakeSE3(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.3, -0.2, 0.0));
  const SuperpixelImage sp =
      MakePlaneSuperpixels(camera, T_W_C, Eigen::Vector3d(0.2, 0.0, -1.0), -2.0, 8);
  const int n = 6;
  std::size_t first_count = 0;
  for (int i = 0; i < n; ++i) {
    const IntegrateResult r = mapper.IntegrateSuperpixels(PosedFrame(i, T_W_C, camera), sp);
    ASSERT_TRUE(r.status.ok()) << r.status.message();
    if (i == 0) first_count = mapper.Stats().num_elements;
    EXPECT_EQ(mapper.Stats().num_elements, first_count) << "frame " << i;
  }
  EXPECT_EQ(first_count, sp.superpixels.size());
  mapper.surfel_map().ForEachLive([&](SurfelSlot slot, const Surfel& s) {
    EXPECT_EQ(s.count, static_cast<std::uint32_t>(n)) << "slot " << slot;
  });
  EXPECT_EQ(mapper.summary().keyframes, 1u);
  mapper.Finish();
  EXPECT_EQ(mapper.Stats().num_elements, first_count) << "stable surfels survive Finish()";
}

TEST(SurfelMapper, FrontoParallelPlaneWithSlicGivesSurfelsOnThePlane) {
  const PinholeCamera camera = SmallCamera();
  SurfelMapperOptions options;
  options.superpixels.num_threads = 1;
  SurfelMapper mapper(camera, ClassList(), options);
  const float z = 1.5f;
  const Frame frame = PlaneFrame(camera, z);
  const IntegrateResult r = mapper.Integrate(frame);
  ASSERT_TRUE(r.status.ok()) << r.status.message();
  const MapCloud cloud = mapper.ExportCloud();
  ASSERT_GT(cloud.elements.size(), 150u) << "a 160×120 view with S = 8 has ~300 superpixels";

  // Radii are those of the superpixels (one view: eq. 4.3 never ran), and match the grid extent.
  SlicSuperpixels slic(options.superpixels);
  const SuperpixelImage sp = slic.Compute(frame.rgb, frame.depth_m, camera);
  std::vector<float> expected_radii, radii;
  for (const Superpixel& s : sp.superpixels) {
    if (IsUsableSuperpixel(s, options.fusion)) expected_radii.push_back(s.radius_m);
  }
  const double cell_half_width_m = 0.5 * options.superpixels.grid_size_px * z / camera.fx;
  for (const MapElement& e : cloud.elements) {
    EXPECT_NEAR(e.p_W.z(), z, 1e-3) << "surfel off the plane";
    const double angle_deg =
        std::acos(std::min(1.0f, e.n_W.normalized().dot(Eigen::Vector3f(0, 0, -1)))) * 180 / M_PI;
    EXPECT_LT(angle_deg, 1.0) << "normal must face the camera";
    EXPECT_GT(e.radius_m, 0.7 * cell_half_width_m);
    EXPECT_LT(e.radius_m, 3.0 * cell_half_width_m);
    radii.push_back(e.radius_m);
  }
  std::sort(radii.begin(), radii.end());
  std::sort(expected_radii.begin(), expected_radii.end());
  EXPECT_EQ(radii, expected_radii);
}

TEST(SurfelMapper, NanPoseIsRejectedNamingTheFrameAndLeavesTheMapUnchanged) {
  const PinholeCamera camera = SmallCamera();
  SurfelMapper mapper(camera, ClassList(), SurfelMapperOptions());
  const SuperpixelImage sp =
      MakePlaneSuperpixels(camera, SE3d::Identity(), Eigen::Vector3d(0, 0, -1), -2.0, 8);
  ASSERT_TRUE(mapper.IntegrateSuperpixels(PosedFrame(0, SE3d::Identity(), camera), sp).status.ok());
  const MapperStats before = mapper.Stats();

  SE3d bad = SE3d::Identity();
  bad.translation().x() = std::numeric_limits<double>::quiet_NaN();
  Frame frame = PlaneFrame(camera, 2.0f);
  frame.index = 17;
  frame.T_W_C = bad;
  for (int variant = 0; variant < 2; ++variant) {
    const IntegrateResult r =
        variant == 0 ? mapper.Integrate(frame) : mapper.IntegrateSuperpixels(frame, sp);
    ASSERT_FALSE(r.status.ok());
    EXPECT_NE(r.status.message().find("frame 17"), std::string::npos) << r.status.message();
    EXPECT_NE(r.status.message().find("pose"), std::string::npos) << r.status.message();
  }
  frame.T_W_C = SE3d::Identity();
  frame.has_pose = false;
  EXPECT_FALSE(mapper.Integrate(frame).status.ok()) << "a frame without pose cannot be mapped";
  EXPECT_EQ(mapper.Stats().num_elements, before.num_elements);
  EXPECT_EQ(mapper.Stats().frames_integrated, before.frames_integrated);
  EXPECT_EQ(mapper.Stats().frames_rejected, 3u);
  EXPECT_EQ(mapper.summary().keyframes, 1u);
}

TEST(SurfelMapper, FrameOfTheWrongSizeIsRejected) {
  const PinholeCamera camera = SmallCamera();
  SurfelMapper mapper(camera, ClassList(), SurfelMapperOptions());
  const Frame frame = PlaneFrame(SmallCamera(80, 60), 2.0f);
  const IntegrateResult r = mapper.Integrate(frame);
  ASSERT_FALSE(r.status.ok());
  EXPECT_NE(r.status.message().find("80x60"), std::string::npos) << r.status.message();
  const SuperpixelImage sp =
      MakePlaneSuperpixels(SmallCamera(80, 60), SE3d::Identity(), Eigen::Vector3d(0, 0, -1), -2.0);
  EXPECT_FALSE(
      mapper.IntegrateSuperpixels(PosedFrame(0, SE3d::Identity(), camera), sp).status.ok());
  EXPECT_EQ(mapper.Stats().num_elements, 0u);
}

TEST(SurfelMapper, InvalidOrOutOfRangeDepthChangesNothing) {
  const PinholeCamera camera = SmallCamera();
  SurfelMapperOptions options;
  options.fusion.max_depth_m = 5.0f;
  options.superpixels.num_threads = 1;
  SurfelMapper mapper(camera, ClassList(), options);
  const float inf = std::numeric_limits<float>::infinity();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (float value : {0.0f, -1.0f, nan, inf, 8.0f}) {  // 8 m: beyond fusion.max_depth_m
    Frame frame = PlaneFrame(camera, value);
    const IntegrateResult r = mapper.Integrate(frame);
    EXPECT_TRUE(r.status.ok()) << r.status.message();
    EXPECT_EQ(mapper.Stats().num_elements, 0u) << "depth " << value;
    EXPECT_EQ(mapper.summary().keyframes, 0u) << "depth " << value;
  }
  // Mixed: NaN / inf speckle over a valid plane never produces non-finite surfels.
  Frame frame = PlaneFrame(camera, 2.0f);
  std::mt19937_64 rng(3);
  std::uniform_int_distribution<int> px(0, camera.width * camera.height - 1);
  for (int i = 0; i < 2000; ++i) frame.depth_m.at<float>(px(rng)) = i % 2 ? nan : inf;
  ASSERT_TRUE(mapper.Integrate(frame).status.ok());
  const MapCloud cloud = mapper.ExportCloud();
  EXPECT_GT(cloud.elements.size(), 0u);
  for (const MapElement& e : cloud.elements) {
    EXPECT_TRUE(e.p_W.allFinite() && e.n_W.allFinite() && std::isfinite(e.radius_m));
  }
}

TEST(SurfelMapper, EmptyFrameChangesNothing) {
  const PinholeCamera camera = SmallCamera();
  SurfelMapper mapper(camera, ClassList(), SurfelMapperOptions());
  Frame empty;
  empty.has_pose = true;
  const IntegrateResult r = mapper.Integrate(empty);
  EXPECT_FALSE(r.status.ok());
  EXPECT_NE(r.status.message().find("frame 0"), std::string::npos) << r.status.message();
  SuperpixelImage no_superpixels;
  no_superpixels.width = camera.width;
  no_superpixels.height = camera.height;
  no_superpixels.assignment.assign(camera.width * camera.height, -1);
  EXPECT_TRUE(mapper.IntegrateSuperpixels(PosedFrame(1, SE3d::Identity(), camera), no_superpixels)
                  .status.ok());
  EXPECT_EQ(mapper.Stats().num_elements, 0u);
  EXPECT_EQ(mapper.summary().keyframes, 0u);
  mapper.Finish();
  EXPECT_TRUE(mapper.ExportCloud().elements.empty());
  EXPECT_TRUE(mapper.ExportMesh().triangles.empty());
}

TEST(SurfelMapper, InvalidOptionsThrowNamingTheNestedField) {
  SurfelMapperOptions options;
  options.fusion.max_normal_angle_deg = -3.0f;
  try {
    SurfelMapper mapper(SmallCamera(), ClassList(), options);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("fusion.max_normal_angle_deg"), std::string::npos)
        << e.what();
  }
  options = SurfelMapperOptions();
  options.loop_closure.max_distance_m = 0.0;
  EXPECT_NE(options.Validate().message().find("loop_closure.max_distance_m"), std::string::npos);
  for (double radius : {-1.0, std::nan("")}) {
    options = SurfelMapperOptions();
    options.local_map_radius_m = radius;
    EXPECT_NE(options.Validate().message().find("local_map_radius_m"), std::string::npos) << radius;
  }
}

TEST(SurfelMapper, StageTimingsAndMemoryStatsAreReported) {
  const PinholeCamera camera = SmallCamera();
  SurfelMapperOptions options;
  options.superpixels.num_threads = 1;
  SurfelMapper mapper(camera, ClassList(), options);
  const IntegrateResult r = mapper.Integrate(PlaneFrame(camera, 2.0f));
  ASSERT_TRUE(r.status.ok());
  std::vector<std::string> names;
  ASSERT_EQ(r.timings.cpu_ms.size(), r.timings.stages_ms.size());
  for (std::size_t i = 0; i < r.timings.stages_ms.size(); ++i) {
    const auto& [name, ms] = r.timings.stages_ms[i];
    names.push_back(name);
    EXPECT_GE(ms, 0.0) << name;
    // Every stage has a CPU time; on one thread it cannot exceed the wall time (plus the
    // clocks' granularity).
    EXPECT_GE(r.timings.cpu_ms[i], 0.0) << name;
    EXPECT_LE(r.timings.cpu_ms[i], ms + 0.05) << name;
  }
  EXPECT_EQ(names, (std::vector<std::string>{"superpixels", "keyframe", "association", "fusion",
                                             "initialisation", "semantics", "pruning", "deformation"}));
  // SLIC takes measurable CPU time (the thread clock counts nanoseconds).
  EXPECT_GT(r.timings.cpu_ms[0], 0.0);
  EXPECT_FALSE(std::isnan(r.timings.TotalCpuMs()));
  const MapperStats stats = mapper.Stats();
  EXPECT_GE(stats.bytes_per_element, sizeof(Surfel));
  EXPECT_GE(stats.map_bytes, stats.num_elements * sizeof(Surfel));
}

// Camera circling 1.4 times at 2 m height over the ground plane z = 0, looking down and slightly
// forward; odometry drifts in yaw and height. Ground truth rides along in T_W_C_gt.
struct CircleRun {
  std::vector<SE3d> gt, odom;
};

CircleRun MakeCircleRun(int frames_per_lap, int num_frames) {
  CircleRun run;
  SE3d odom = SE3d::Identity();
  for (int i = 0; i < num_frames; ++i) {
    const double a = 2.0 * M_PI * i / frames_per_lap;
    const Eigen::Matrix3d R = (Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(M_PI - 0.2, Eigen::Vector3d::UnitX()))
                                  .toRotationMatrix();
    run.gt.push_back(MakeSE3(R, Eigen::Vector3d(1.5 * std::cos(a), 1.5 * std::sin(a), 2.0)));
    if (i == 0) {
      odom = run.gt[0];
    } else {
      SE3d step = Inverse(run.gt[i - 1]) * run.gt[i];
      step.linear() =
          step.linear() * Eigen::AngleAxisd(0.002, Eigen::Vector3d::UnitY()).toRotationMatrix();
      step.translation() += Eigen::Vector3d(0.0, 0.002, 0.001);
      odom = Orthonormalized(odom * step);
    }
    run.odom.push_back(odom);
  }
  return run;
}

struct RunResult {
  double keyframe_ate_m = 0.0;         // RMSE of optimised keyframe positions vs ground truth
  double odom_ate_m = 0.0;             // same for the odometry poses of the keyframes
  double mean_plane_distance_m = 0.0;  // mean |z| of the surfels (ground plane z = 0)
  std::size_t max_active = 0, total = 0, inactive_seen = 0;
  SurfelMapperSummary summary;
};

RunResult MapCircle(bool loop_closure, std::uint64_t seed = 99, double noise_m = 0.0) {
  const PinholeCamera camera = SmallCamera();
  SurfelMapperOptions options;
  options.loop_closure.enabled = loop_closure;
  options.loop_closure.translation_noise_m = noise_m;
  options.loop_closure.miss_rate = noise_m > 0.0 ? 0.3 : 0.0;
  options.loop_closure.max_distance_m = 0.4;
  options.keyframes.min_translation_m = 0.25;
  SurfelMapper mapper(camera, ClassList(), options, seed);
  const CircleRun run = MakeCircleRun(100, 140);
  RunResult result;
  for (std::size_t i = 0; i < run.gt.size(); ++i) {
    Frame frame = PosedFrame(i, run.odom[i], camera);
    frame.T_W_C_gt = run.gt[i];
    // The sensor sees the true plane from the true pose; the mapper only knows the odometry.
    const SuperpixelImage sp =
        MakePlaneSuperpixels(camera, run.gt[i], Eigen::Vector3d(0, 0, 1), 0.0, 8);
    EXPECT_TRUE(mapper.IntegrateSuperpixels(frame, sp).status.ok());
    result.max_active = std::max(result.max_active, mapper.surfel_map().active_slots().size());
    result.inactive_seen = std::max(result.inactive_seen, mapper.surfel_map().num_inactive());
  }
  mapper.Finish();
  const KeyframeGraph& graph = mapper.keyframe_graph();
  for (KeyframeId k = 0; k < graph.size(); ++k) {
    const Eigen::Vector3d gt = graph[k].T_W_K_gt->translation();
    result.keyframe_ate_m += (graph[k].T_W_K.translation() - gt).squaredNorm();
    result.odom_ate_m += (graph[k].T_W_K_odom.translation() - gt).squaredNorm();
  }
  result.keyframe_ate_m = std::sqrt(result.keyframe_ate_m / graph.size());
  result.odom_ate_m = std::sqrt(result.odom_ate_m / graph.size());
  const MapCloud cloud = mapper.ExportCloud();
  for (const MapElement& e : cloud.elements) result.mean_plane_distance_m += std::abs(e.p_W.z());
  result.mean_plane_distance_m /= std::max<std::size_t>(1, cloud.elements.size());
  result.total = cloud.elements.size();
  result.summary = mapper.summary();
  return result;
}

TEST(SurfelMapper, LoopClosureOptimisationAndDeformationCorrectDrift) {
  const RunResult drifting = MapCircle(false);
  const RunResult corrected = MapCircle(true);
  EXPECT_EQ(drifting.summary.loop_closures, 0u);
  EXPECT_GT(corrected.summary.loop_closures, 0u);
  EXPECT_GT(corrected.summary.optimisations, 0u);
  EXPECT_GT(corrected.summary.deformed, 0u);
  EXPECT_GT(corrected.odom_ate_m, 0.05) << "the odometry must drift for the test to mean anything";
  EXPECT_LT(corrected.keyframe_ate_m * 3.0, corrected.odom_ate_m)
      << "odometry ATE " << corrected.odom_ate_m << " m, optimised " << corrected.keyframe_ate_m;
  EXPECT_LT(corrected.mean_plane_distance_m, drifting.mean_plane_distance_m)
      << "deformation must bring the surfels closer to the true plane";
  // The local map keeps only part of the map active while the rest waits in inactive storage.
  EXPECT_GT(drifting.inactive_seen, 0u);
  EXPECT_GT(drifting.summary.reactivated + corrected.summary.reactivated, 0u);
}

}  // namespace
}  // namespace reefmap

namespace reefmap {
namespace {

TEST(SurfelMapper, SameSeedGivesTheSameMapWithNoisyLoopClosures) {
  const RunResult a = MapCircle(true, 5, 0.02);
  const RunResult b = MapCircle(true, 5, 0.02);
  EXPECT_GT(a.summary.loop_closures, 0u);
  EXPECT_EQ(a.summary.loop_closures, b.summary.loop_closures);
  EXPECT_EQ(a.total, b.total);
  EXPECT_EQ(a.keyframe_ate_m, b.keyframe_ate_m);
  EXPECT_EQ(a.mean_plane_distance_m, b.mean_plane_distance_m);
}

// Deformation (the pose graph moves each keyframe, every surfel moves with the keyframe it is
// attached to) together with eq. 4.3's S_i ← S_iⁿ: a surfel created in one keyframe and fused
// in a later one belongs to the later one, so an optimisation moves it by that keyframe's
// correction. Frames after an optimisation are integrated at corrected poses.
TEST(SurfelMapper, FusedSurfelsMoveWithTheirLatestKeyframeAndLaterFramesAreCorrected) {
  const PinholeCamera camera = SmallCamera();
  SurfelMapperOptions options;
  options.loop_closure.max_distance_m = 0.4;
  options.keyframes.min_translation_m = 0.25;
  SurfelMapper mapper(camera, ClassList(), options, 99);
  const CircleRun run = MakeCircleRun(100, 140);
  std::size_t checked = 0, fused_later = 0, optimising_frames = 0;
  double odom_error_sum = 0.0, used_error_sum = 0.0;
  std::size_t corrected_frames = 0;
  for (std::size_t i = 0; i < run.gt.size(); ++i) {
    // The map and the keyframe poses before this frame.
    struct Before {
      Eigen::Vector3d p_W;
      KeyframeId keyframe, created;
    };
    std::vector<std::pair<SurfelSlot, Before>> surfels;
    mapper.surfel_map().ForEachLive([&](SurfelSlot slot, const Surfel& s) {
      surfels.push_back({slot, {s.p_W.cast<double>(), s.keyframe, s.created_keyframe}});
    });
    std::vector<SE3d> T_W_K_before;
    for (const Keyframe& k : mapper.keyframe_graph().keyframes()) T_W_K_before.push_back(k.T_W_K);
    const std::size_t optimisations = mapper.summary().optimisations;

    Frame frame = PosedFrame(i, run.odom[i], camera);
    frame.T_W_C_gt = run.gt[i];
    const SuperpixelImage sp = MakePlaneSuperpixels(camera, run.gt[i], Eigen::Vector3d(0, 0, 1), 0.0, 8);
    ASSERT_TRUE(mapper.IntegrateSuperpixels(frame, sp).status.ok());
    if (optimisations > 0) {
      odom_error_sum += (run.odom[i].translation() - run.gt[i].translation()).norm();
      used_error_sum += (mapper.last_T_W_C().translation() - run.gt[i].translation()).norm();
      ++corrected_frames;
    }
    if (mapper.summary().optimisations == optimisations) continue;
    ++optimising_frames;

    // Surfels this frame fused or created moved again after the deformation: leave them out.
    std::vector<char> touched(mapper.surfel_map().capacity(), 0);
    for (const SurfelObservation& o : mapper.last_observations()) touched[o.slot] = 1;
    const KeyframeGraph& graph = mapper.keyframe_graph();
    const auto correction = [&](KeyframeId k) { return graph[k].T_W_K * Inverse(T_W_K_before[k]); };
    for (const auto& [slot, before] : surfels) {
      if (!mapper.surfel_map().IsLive(slot) || touched[slot]) continue;
      const Surfel& s = mapper.surfel_map()[slot];
      ASSERT_EQ(s.created_keyframe, before.created) << "slot " << slot << " was reused";
      const Eigen::Vector3d expected = correction(before.keyframe) * before.p_W;
      EXPECT_LT((s.p_W.cast<double>() - expected).norm(), 1e-4) << "slot " << slot;
      ++checked;
      const Eigen::Vector3d with_creator = correction(before.created) * before.p_W;
      if (before.keyframe != before.created && (with_creator - expected).norm() > 0.005) {
        ++fused_later;  // following its creation keyframe would have put it elsewhere
        EXPECT_EQ(before.keyframe, s.last_update_keyframe) << "attached to its latest fusion";
      }
    }
  }
  EXPECT_GT(optimising_frames, 0u);
  EXPECT_GT(checked, 1000u);
  EXPECT_GT(fused_later, 100u) << "surfels fused in a later keyframe must be re-attached to it";
  ASSERT_GT(corrected_frames, 10u);
  EXPECT_LT(used_error_sum, 0.5 * odom_error_sum)
      << "frames after an optimisation must be integrated at corrected poses (mean error "
      << used_error_sum / corrected_frames << " m against the odometry's "
      << odom_error_sum / corrected_frames << " m)";
}

TEST(SurfelMapper, LastObservationsNameFusedAndCreatedSurfels) {
  const PinholeCamera camera = SmallCamera();
  SurfelMapper mapper(camera, ClassList(), SurfelMapperOptions());
  const SuperpixelImage sp =
      MakePlaneSuperpixels(camera, SE3d::Identity(), Eigen::Vector3d(0, 0, -1), -2.0, 8);
  mapper.IntegrateSuperpixels(PosedFrame(0, SE3d::Identity(), camera), sp);
  ASSERT_EQ(mapper.last_observations().size(), sp.superpixels.size());
  for (const SurfelObservation& o : mapper.last_observations()) EXPECT_TRUE(o.created);
  mapper.IntegrateSuperpixels(PosedFrame(1, SE3d::Identity(), camera), sp);
  ASSERT_EQ(mapper.last_observations().size(), sp.superpixels.size());
  for (const SurfelObservation& o : mapper.last_observations()) {
    EXPECT_FALSE(o.created);
    const Surfel& s = mapper.surfel_map()[o.slot];
    EXPECT_LT((s.p_W - sp.superpixels[o.superpixel].p_C).norm(), 1e-5f)
        << "slot " << o.slot << " paired with the wrong superpixel";
  }
}

}  // namespace
}  // namespace reefmap
