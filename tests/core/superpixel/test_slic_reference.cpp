// The fast SLIC stages against simple, obvious reference implementations written here.

#include <gtest/gtest.h>

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "reefmap/core/superpixel/internal/slic_steps.h"
#include "slic_reference.h"
#include "synthetic_views.h"

namespace reefmap {
namespace {

using testing::PlainMean;
using testing::ReferenceHuberMean;
using testing::SmallCamera;

// Centre of grid cell `cell` along an axis of `extent` pixels.
double CellCentre(int cell, int s, int extent) {
  return 0.5 * (cell * s + std::min((cell + 1) * s, extent) - 1);
}

// Pixel-major reference of the assignment: try every seed, keep those whose window covers the
// pixel (|Δ| < S to the cell centre on both axes), D on the features as slic_steps.h states it.
std::vector<std::int32_t> ReferenceAssign(const SlicPlanes& planes, int s,
                                          const std::vector<SlicSeed>& seeds) {
  const SlicFeatureScales& w = planes.scales;
  const int cells_x = (planes.width + s - 1) / s;
  const int cells_y = (planes.height + s - 1) / s;
  std::vector<std::int32_t> out(planes.width * planes.height, -1);
  for (int y = 0; y < planes.height; ++y) {
    for (int x = 0; x < planes.width; ++x) {
      const int p = y * planes.width + x;
      float best = std::numeric_limits<float>::infinity();
      for (int k = 0; k < cells_x * cells_y; ++k) {
        if (std::abs(x - CellCentre(k % cells_x, s, planes.width)) >= s) continue;
        if (std::abs(y - CellCentre(k / cells_x, s, planes.height)) >= s) continue;
        const SlicSeed& seed = seeds[k];
        const float du = static_cast<float>(x) * w.spatial - seed.u_px * w.spatial;
        const float dv = static_cast<float>(y) * w.spatial - seed.v_px * w.spatial;
        const float di = planes.intensity_feature[p] - seed.intensity * w.intensity;
        const float seed_inv = seed.has_depth ? seed.inv_depth_per_m * w.inverse_depth : 0.0f;
        const float dz = planes.inv_depth_feature[p] - seed_inv;
        const bool pixel_has_depth = planes.depth_m[p] > 0.0f;
        const float d = ((du * du + dv * dv) + di * di) + (pixel_has_depth ? dz * dz : 0.0f);
        if (d < best) {
          best = d;
          out[p] = k;
        }
      }
    }
  }
  return out;
}

struct ReferenceFit {
  int num_pixels = 0, num_valid = 0;
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  double intensity = 0.0, mean_depth = 0.0;
  Eigen::Vector3d rgb = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::Zero(), p_C = Eigen::Vector3d::Zero();
  double view_cos = 0.0, radius = 0.0, inlier_ratio = 0.0;
  bool valid = false;
};

// Reference statistics and IRLS plane fit of superpixel k: members found by scanning the whole
// image, the weighted least squares solved on the full design matrix.
ReferenceFit ReferenceFitOne(int k, const SlicPlanes& planes, const cv::Mat& rgb,
                             const std::vector<std::int32_t>& assignment, const SlicSeed& seed,
                             const PinholeCamera& camera, const SlicOptions& o) {
  ReferenceFit f;
  std::vector<Eigen::Vector2d> pixels, valid_pixels;
  std::vector<Eigen::Vector3d> points;
  std::vector<float> depths;
  for (int y = 0; y < planes.height; ++y) {
    for (int x = 0; x < planes.width; ++x) {
      const int p = y * planes.width + x;
      if (assignment[p] != k) continue;
      pixels.emplace_back(x, y);
      f.intensity += planes.intensity_feature[p] / planes.scales.intensity;
      const cv::Vec3b c = rgb.at<cv::Vec3b>(y, x);
      f.rgb += Eigen::Vector3d(c[0], c[1], c[2]);
      if (planes.depth_m[p] > 0.0f) {
        depths.push_back(planes.depth_m[p]);
        valid_pixels.emplace_back(x, y);
        points.push_back(camera.BackProject(x, y, planes.depth_m[p]));
      }
    }
  }
  f.num_pixels = static_cast<int>(pixels.size());
  f.num_valid = static_cast<int>(points.size());
  if (pixels.empty()) return f;
  for (const auto& px : pixels) f.centre += px;
  f.centre /= f.num_pixels;
  f.intensity /= f.num_pixels;
  f.rgb /= f.num_pixels;
  if (depths.empty()) return f;
  f.mean_depth = ReferenceHuberMean(depths, seed.has_depth ? seed.depth_m : PlainMean(depths), o);
  if (f.num_valid < o.min_valid_depth_pixels) return f;

  // Inverse depth as an affine function of the pixel, 1/z = a·u + b·v + c, fitted by Huber IRLS on
  // the inverse-depth residual with threshold τ(z)/z²; the first round weighted by the distance
  // to the robust mean depth.
  auto threshold = [&](double z) {
    return o.plane_inlier_base_m + o.plane_inlier_quadratic_per_m * z * z;
  };
  auto huber = [](double residual, double t) {
    return std::abs(residual) <= t ? 1.0 : t / std::abs(residual);
  };
  const int n = f.num_valid;
  Eigen::MatrixXd A(n, 3);
  Eigen::VectorXd inv_z(n), t_inv(n), w(n);
  const double inv_mean = 1.0 / static_cast<float>(f.mean_depth);
  for (int i = 0; i < n; ++i) {
    A.row(i) << valid_pixels[i].x(), valid_pixels[i].y(), 1.0;
    inv_z(i) = 1.0 / depths[i];
    t_inv(i) = threshold(depths[i]) / (double(depths[i]) * depths[i]);
    w(i) = huber(inv_z(i) - inv_mean, t_inv(i));
  }
  Eigen::Vector3d abc = Eigen::Vector3d::Zero();
  for (int round = 0; round <= o.robust_iterations; ++round) {
    if (round > 0) {
      const Eigen::VectorXd residual = A * abc - inv_z;
      for (int i = 0; i < n; ++i) w(i) = huber(residual(i), t_inv(i));
    }
    const Eigen::Matrix3d AtWA = A.transpose() * w.asDiagonal() * A;
    abc = AtWA.ldlt().solve(A.transpose() * w.asDiagonal() * inv_z);
  }
  // 1/z = a·u + b·v + c  ⇔  N·p = 1 with N = (a·fx, b·fy, a·cx + b·cy + c).
  auto plane_of = [&](const Eigen::Vector3d& c) {
    return Eigen::Vector3d(c.x() * camera.fx, c.y() * camera.fy,
                           c.x() * camera.cx + c.y() * camera.cy + c.z());
  };
  auto is_inlier = [&](const Eigen::Vector3d& N, const Eigen::Vector3d& p) {
    return std::abs(N.dot(p) - 1.0) / N.norm() <= threshold(p.z());
  };
  // Final least-squares refit on the inliers of the IRLS plane.
  int refit_count = 0;
  for (int i = 0; i < n; ++i) {
    w(i) = is_inlier(plane_of(abc), points[i]) ? 1.0 : 0.0;
    refit_count += w(i) > 0.0;
  }
  if (refit_count >= 3)
    abc = (A.transpose() * w.asDiagonal() * A).ldlt().solve(A.transpose() * w.asDiagonal() * inv_z);
  const Eigen::Vector3d N = plane_of(abc);
  f.normal = -N.normalized();
  int inliers = 0;
  for (const auto& p : points) inliers += is_inlier(N, p);
  f.inlier_ratio = static_cast<double>(inliers) / points.size();
  const Eigen::Vector3d ray = camera.RayZ1(f.centre.x(), f.centre.y());
  f.view_cos = -f.normal.dot(ray) / ray.norm();
  if (f.view_cos < o.min_view_cos) return f;
  f.p_C = ray / N.dot(ray);
  for (const auto& px : pixels) {
    const Eigen::Vector3d r = camera.RayZ1(px.x(), px.y());
    if (-f.normal.dot(r) / r.norm() < o.min_view_cos) continue;
    f.radius = std::max(f.radius, (r / N.dot(r) - f.p_C).norm());
  }
  f.valid = f.inlier_ratio >= o.min_inlier_ratio && f.radius > 0.0;
  return f;
}

// Random colours on a tilted noisy plane with outliers and a hole of missing depth.
struct HardScene {
  PinholeCamera camera;
  cv::Mat rgb, depth;
};

HardScene MakeHardScene(int width, int height, std::uint64_t seed) {
  HardScene s;
  s.camera = SmallCamera(width, height, 120.0);
  s.rgb = testing::RandomTexture(width, height, seed);
  s.depth =
      testing::RenderPlaneDepth(s.camera, Eigen::Vector3d(0.2, -0.1, -1.0).normalized(), -1.5);
  testing::AddDepthNoise(&s.depth, 0.003, 0.05, 0.2, seed + 1);
  s.depth(cv::Rect(width / 4, height / 3, width / 5, height / 4)).setTo(0.0f);
  s.depth.at<float>(2, 3) = std::numeric_limits<float>::quiet_NaN();
  s.depth.at<float>(height - 2, width - 3) = std::numeric_limits<float>::infinity();
  return s;
}

// Seeds scattered around their cell centres with random intensity and depth, some without depth.
std::vector<SlicSeed> RandomSeeds(const SlicPlanes& planes, const SlicGrid& grid,
                                  std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> jitter(-3.0f, 3.0f), grey(0.0f, 255.0f), z(1.0f, 2.5f);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  std::vector<SlicSeed> seeds = InitSlicSeeds(planes, grid, SlicOptions());
  for (SlicSeed& s : seeds) {
    s.u_px += jitter(rng);
    s.v_px += jitter(rng);
    s.intensity = grey(rng);
    s.has_depth = unit(rng) > 0.2f;
    s.depth_m = s.has_depth ? z(rng) : 0.0f;
    s.inv_depth_per_m = s.has_depth ? 1.0f / s.depth_m : 0.0f;
  }
  return seeds;
}

int CountMismatches(const std::vector<std::int32_t>& expected,
                    const std::vector<std::int32_t>& actual, int width) {
  int mismatches = 0;
  for (std::size_t p = 0; p < expected.size(); ++p) {
    if (expected[p] == actual[p]) continue;
    if (mismatches++ == 0) {
      ADD_FAILURE() << "first mismatch at (x=" << p % width << ", y=" << p / width
                    << "): expected seed " << expected[p] << ", actual " << actual[p];
    }
  }
  return mismatches;
}

class SlicAssignmentVsReference : public ::testing::TestWithParam<int> {};

TEST_P(SlicAssignmentVsReference, RandomSeedsGiveIdenticalAssignment) {
  SlicOptions options;
  options.grid_size_px = GetParam();
  for (std::uint64_t trial = 0; trial < 3; ++trial) {
    const HardScene scene = MakeHardScene(101, 77, 10 + trial);
    SlicPlanes planes;
    PrepareSlicPlanes(scene.rgb, scene.depth, scene.camera, options, &planes);
    const SlicGrid grid = MakeSlicGrid(planes.width, planes.height, options.grid_size_px);
    const std::vector<SlicSeed> seeds = RandomSeeds(planes, grid, 100 + trial);
    std::vector<std::int32_t> fast;
    AssignSlicPixels(planes, grid, seeds, options, &fast);
    const auto expected = ReferenceAssign(planes, options.grid_size_px, seeds);
    EXPECT_EQ(CountMismatches(expected, fast, planes.width), 0) << "trial " << trial;
  }
}

TEST_P(SlicAssignmentVsReference, TiesGoToTheLowestSeedIndex) {
  // Uniform image and depth with seeds at the cell centres: pixels halfway between two centres
  // are exact ties.
  SlicOptions options;
  options.grid_size_px = GetParam();
  const PinholeCamera camera = SmallCamera(48, 40);
  const cv::Mat rgb(camera.height, camera.width, CV_8UC3, cv::Scalar(100, 100, 100));
  const cv::Mat depth(camera.height, camera.width, CV_32FC1, cv::Scalar(2.0f));
  SlicPlanes planes;
  PrepareSlicPlanes(rgb, depth, camera, options, &planes);
  const SlicGrid grid = MakeSlicGrid(planes.width, planes.height, options.grid_size_px);
  std::vector<SlicSeed> seeds(grid.num_cells());
  for (int k = 0; k < grid.num_cells(); ++k) {
    SlicSeed& s = seeds[k];
    s.u_px = static_cast<float>(CellCentre(k % grid.cells_x, options.grid_size_px, grid.width));
    s.v_px = static_cast<float>(CellCentre(k / grid.cells_x, options.grid_size_px, grid.height));
    s.intensity = planes.intensity_feature[0] / planes.scales.intensity;
    s.depth_m = 2.0f;
    s.inv_depth_per_m = 0.5f;
    s.has_depth = true;
  }
  std::vector<std::int32_t> fast;
  AssignSlicPixels(planes, grid, seeds, options, &fast);
  const auto expected = ReferenceAssign(planes, options.grid_size_px, seeds);
  EXPECT_EQ(CountMismatches(expected, fast, planes.width), 0);
}

INSTANTIATE_TEST_SUITE_P(GridSizes, SlicAssignmentVsReference, ::testing::Values(8, 5, 4));

// The state FitSuperpixels sees inside Compute: final assignment, seeds before the last round.
struct SlicRun {
  std::vector<std::int32_t> assignment;
  std::vector<SlicSeed> seeds;
};

SlicRun RunSlic(const SlicPlanes& planes, const SlicGrid& grid, const SlicOptions& options) {
  SlicRun run;
  run.seeds = InitSlicSeeds(planes, grid, options);
  for (int it = 0; it < options.num_iterations; ++it) {
    AssignSlicPixels(planes, grid, run.seeds, options, &run.assignment);
    if (it + 1 < options.num_iterations) {
      UpdateSlicSeeds(planes, grid, run.assignment, options, &run.seeds);
    }
  }
  return run;
}

TEST(SlicSeedUpdate, MatchesReferenceMeansAndHuberDepth) {
  SlicOptions options;
  const HardScene scene = MakeHardScene(101, 77, 3);
  SlicPlanes planes;
  PrepareSlicPlanes(scene.rgb, scene.depth, scene.camera, options, &planes);
  const SlicGrid grid = MakeSlicGrid(planes.width, planes.height, options.grid_size_px);
  const SlicRun run = RunSlic(planes, grid, options);
  std::vector<SlicSeed> seeds = run.seeds;
  // Some seeds start without depth, so both the warm start and the plain-mean start are used.
  for (std::size_t k = 0; k < seeds.size(); k += 3) seeds[k].has_depth = false;
  const std::vector<SlicSeed> before = seeds;
  UpdateSlicSeeds(planes, grid, run.assignment, options, &seeds);
  int with_depth = 0;
  for (int k = 0; k < grid.num_cells(); ++k) {
    double su = 0, sv = 0, si = 0;
    int n = 0;
    std::vector<float> depths;
    for (int p = 0; p < planes.width * planes.height; ++p) {
      if (run.assignment[p] != k) continue;
      su += p % planes.width;
      sv += p / planes.width;
      si += planes.intensity_feature[p] / planes.scales.intensity;
      ++n;
      if (planes.depth_m[p] > 0.0f) depths.push_back(planes.depth_m[p]);
    }
    if (n == 0) continue;
    EXPECT_NEAR(seeds[k].u_px, su / n, 1e-4) << "seed " << k;
    EXPECT_NEAR(seeds[k].v_px, sv / n, 1e-4) << "seed " << k;
    EXPECT_NEAR(seeds[k].intensity, si / n, 1e-3) << "seed " << k;
    ASSERT_EQ(seeds[k].has_depth, !depths.empty()) << "seed " << k;
    if (depths.empty()) continue;
    ++with_depth;
    const double start = before[k].has_depth ? before[k].depth_m : PlainMean(depths);
    EXPECT_NEAR(seeds[k].depth_m, ReferenceHuberMean(depths, start, options), 1e-5) << "seed " << k;
    EXPECT_FLOAT_EQ(seeds[k].inv_depth_per_m, 1.0f / seeds[k].depth_m);
  }
  EXPECT_GT(with_depth, grid.num_cells() / 2);
}

TEST(SlicHuberDepth, IgnoresOutliersThatMoveThePlainMean) {
  // 20 pixels at 2 m and 4 at 3 m: the plain mean is 2.17 m, the Huber mean stays near 2 m.
  SlicOptions options;
  const PinholeCamera camera = SmallCamera(8, 8);
  const cv::Mat rgb(8, 8, CV_8UC3, cv::Scalar(50, 50, 50));
  cv::Mat depth(8, 8, CV_32FC1, cv::Scalar(0.0f));
  for (int i = 0; i < 24; ++i) depth.at<float>(i / 8, i % 8) = i < 20 ? 2.0f : 3.0f;
  SlicPlanes planes;
  PrepareSlicPlanes(rgb, depth, camera, options, &planes);
  const SlicGrid grid = MakeSlicGrid(8, 8, 8);
  const std::vector<std::int32_t> assignment(64, 0);  // the single cell takes every pixel
  std::vector<SlicSeed> seeds(1);                     // no previous depth: starts at the mean
  UpdateSlicSeeds(planes, grid, assignment, options, &seeds);
  ASSERT_TRUE(seeds[0].has_depth);
  EXPECT_NEAR(seeds[0].depth_m, 2.0, 0.015);  // the plain mean would be 2.17
  EXPECT_NEAR(seeds[0].u_px, 3.5, 1e-6);
}

TEST(SlicPlaneFit, MatchesReferenceStatisticsAndPlane) {
  SlicOptions options;
  const HardScene scene = MakeHardScene(101, 77, 5);
  SlicPlanes planes;
  PrepareSlicPlanes(scene.rgb, scene.depth, scene.camera, options, &planes);
  const SlicGrid grid = MakeSlicGrid(planes.width, planes.height, options.grid_size_px);
  const SlicRun run = RunSlic(planes, grid, options);
  const std::vector<std::int32_t>& assignment = run.assignment;
  SlicMembers members;
  GroupSlicMembers(planes, grid, assignment, options, &members);
  const std::vector<Superpixel> fast = FitSuperpixels(members, run.seeds, scene.camera, options);
  ASSERT_EQ(static_cast<int>(fast.size()), grid.num_cells());
  int valid = 0;
  for (int k = 0; k < grid.num_cells(); ++k) {
    const ReferenceFit ref =
        ReferenceFitOne(k, planes, scene.rgb, assignment, run.seeds[k], scene.camera, options);
    const Superpixel& sp = fast[k];
    SCOPED_TRACE("superpixel " + std::to_string(k));
    ASSERT_EQ(static_cast<int>(sp.num_pixels), ref.num_pixels);
    ASSERT_EQ(static_cast<int>(sp.num_valid_depth), ref.num_valid);
    ASSERT_EQ(sp.valid, ref.valid);
    if (ref.num_pixels == 0) continue;
    EXPECT_NEAR(sp.centre_px.x(), ref.centre.x(), 1e-4);
    EXPECT_NEAR(sp.centre_px.y(), ref.centre.y(), 1e-4);
    EXPECT_NEAR(sp.mean_intensity, ref.intensity, 1e-3);
    EXPECT_EQ(sp.r, std::lround(ref.rgb.x()));
    EXPECT_EQ(sp.g, std::lround(ref.rgb.y()));
    EXPECT_EQ(sp.b, std::lround(ref.rgb.z()));
    if (ref.num_valid > 0) {
      EXPECT_NEAR(sp.mean_depth_m, ref.mean_depth, 1e-5);
    }
    if (!ref.valid) continue;
    ++valid;
    EXPECT_NEAR(sp.inlier_ratio, ref.inlier_ratio, 1e-6);
    EXPECT_LT((sp.n_C.cast<double>() - ref.normal).norm(), 1e-5);
    EXPECT_LT((sp.p_C.cast<double>() - ref.p_C).norm(), 1e-5);
    EXPECT_NEAR(sp.view_cos, ref.view_cos, 1e-5);
    EXPECT_NEAR(sp.radius_m, ref.radius, 1e-5);
  }
  EXPECT_GT(valid, grid.num_cells() / 2);
}

}  // namespace
}  // namespace reefmap
