// SurfaceVisibility: the sub-triangle grid, the recorder against an analytic reference (frustum,
// depth range, incidence and occlusion), and the file round trip and its errors.

#include <cmath>
#include <fstream>
#include <random>
#include <set>

#include <gtest/gtest.h>

#include "reefmap/datasets/mesh_io/surface_visibility_io.h"
#include "reefmap/datasets/render/renderer.h"
#include "reefmap/datasets/render/surface_visibility.h"
#include "reefmap/datasets/trajectory/trajectory.h"
#include "support/expect_error.h"
#include "support/temp_dir.h"

namespace reefmap {
namespace {

// Axis-aligned rectangle [x0, x1] × [y0, y1] at height z facing +z, two triangles.
void AddRectangle(TriangleMesh* mesh, double x0, double y0, double x1, double y1, double z) {
  const int base = static_cast<int>(mesh->vertices.size());
  mesh->vertices.emplace_back(x0, y0, z);
  mesh->vertices.emplace_back(x1, y0, z);
  mesh->vertices.emplace_back(x1, y1, z);
  mesh->vertices.emplace_back(x0, y1, z);
  mesh->AddTriangle({base, base + 1, base + 2}, 0, kNoInstanceId, {100, 100, 100});
  mesh->AddTriangle({base, base + 2, base + 3}, 0, kNoInstanceId, {100, 100, 100});
}

double VisibleArea(const SurfaceVisibility& v, const TriangleMesh& mesh, std::size_t first,
                   std::size_t count) {
  double area = 0.0;
  for (std::size_t t = first; t < first + count; ++t) area += mesh.TriangleArea(t) * v.VisibleFraction(t);
  return area;
}

PinholeCamera Camera(int width, int height, double f) {
  PinholeCamera c;
  c.width = width;
  c.height = height;
  c.fx = c.fy = f;
  c.cx = 0.5 * width - 0.5;
  c.cy = 0.5 * height - 0.5;
  return c;
}

TEST(SubTriangleGrid, CentroidsMapToDistinctIndicesAndPointsSpreadEvenly) {
  for (std::uint32_t n : {1u, 2u, 3u, 7u}) {
    // The test's own enumeration: corners (i, j), (i+1, j), (i, j+1) and the flipped cell.
    std::set<std::uint64_t> seen;
    for (std::uint32_t i = 0; i < n; ++i) {
      for (std::uint32_t j = 0; i + j < n; ++j) {
        seen.insert(SubTriangleIndex((i + 1.0 / 3) / n, (j + 1.0 / 3) / n, n));
        if (i + j + 1 < n) seen.insert(SubTriangleIndex((i + 2.0 / 3) / n, (j + 2.0 / 3) / n, n));
      }
    }
    EXPECT_EQ(seen.size(), std::size_t{n} * n) << "level " << n;
    EXPECT_EQ(*seen.rbegin(), std::uint64_t{n} * n - 1);
  }
  // Congruent sub-triangles: uniform points fall into each equally often.
  const std::uint32_t n = 3;
  std::vector<int> counts(9, 0);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const int draws = 90000;
  for (int k = 0; k < draws; ++k) {
    double s = uniform(rng), t = uniform(rng);
    if (s + t > 1.0) {
      s = 1.0 - s;
      t = 1.0 - t;
    }
    ++counts[SubTriangleIndex(s, t, n)];
  }
  for (int c : counts) EXPECT_NEAR(c, draws / 9, 400);  // σ ≈ 94
  // Level: the longest edge over the cell, rounded up.
  EXPECT_EQ(SubdivisionLevel({0, 0, 0}, {1, 0, 0}, {0, 0.5, 0}, 0.1), 12u);  // √1.25 = 1.118
  EXPECT_EQ(SubdivisionLevel({0, 0, 0}, {0.001, 0, 0}, {0, 0.001, 0}, 0.1), 1u);
}

// What one frame from above (2, 0, 2), looking straight down with an image spanning x ∈ [0, 4]
// at z = 0, sees of `mesh`.
SurfaceVisibility SeenFromAboveTheEnd(const TriangleMesh& mesh) {
  const PinholeCamera camera = Camera(64, 48, 32.0);
  const SE3d T_W_C = LookAt({2.0, 0.0, 2.0}, {2.0, 0.0, 0.0}, Eigen::Vector3d::UnitY());
  Renderer renderer(mesh, RenderOptions{});
  SurfaceVisibilityRecorder recorder(mesh, SurfaceVisibilityOptions{});
  recorder.AddFrame(camera, T_W_C, renderer.Render(camera, T_W_C).depth_m);
  EXPECT_EQ(recorder.num_frames(), 1u);
  return recorder.Result();
}

// A 4 m × 2 m floor of two triangles seen straight down from 2 m, the camera above one end:
// exactly the half x ∈ [0, 2] is seen.
TEST(SurfaceVisibilityRecorder, LargeTrianglesSeenHalfCountHalf) {
  TriangleMesh mesh;
  AddRectangle(&mesh, -2.0, -1.0, 2.0, 1.0, 0.0);
  const SurfaceVisibility v = SeenFromAboveTheEnd(mesh);
  EXPECT_TRUE(v.AnyVisible(0) && v.AnyVisible(1));
  EXPECT_FALSE(v.AllVisible(0) || v.AllVisible(1));
  EXPECT_NEAR(VisibleArea(v, mesh, 0, 2), 4.0, 0.02 * 4.0);
  EXPECT_EQ(v.level(0), SubdivisionLevel({-2, -1, 0}, {2, -1, 0}, {2, 1, 0}, 0.01));
}

// A tilted view over a floor with a plate hovering in front of it: what the recorder calls
// visible must match an independent reference — point in the image and depth range, incidence
// below the limit, and the segment to the camera not crossing the plate — on both surfaces.
TEST(SurfaceVisibilityRecorder, HonoursTheFrustumDepthRangeIncidenceAndOcclusion) {
  TriangleMesh mesh;
  AddRectangle(&mesh, -4.0, -4.0, 4.0, 4.0, 0.0);  // floor: triangles 0, 1
  const double px0 = -0.3, px1 = 0.4, py0 = 0.2, py1 = 0.8, pz = 0.5;
  AddRectangle(&mesh, px0, py0, px1, py1, pz);      // plate: triangles 2, 3
  const PinholeCamera camera = Camera(80, 60, 50.0);
  const SE3d T_W_C = LookAt({0.0, -1.5, 2.0}, {0.0, 1.5, 0.0}, Eigen::Vector3d::UnitZ());
  SurfaceVisibilityOptions options;
  options.min_depth_m = 2.2;       // cuts the near part
  options.max_depth_m = 3.6;       // and the far part of the floor
  options.max_incidence_deg = 60;
  Renderer renderer(mesh, RenderOptions{});
  SurfaceVisibilityRecorder recorder(mesh, options);
  recorder.AddFrame(camera, T_W_C, renderer.Render(camera, T_W_C).depth_m);
  const SurfaceVisibility v = recorder.Result();

  const SE3d T_C_W = T_W_C.inverse();
  const Eigen::Vector3d o = T_W_C.translation();
  const double cos_limit = std::cos(60 * M_PI / 180.0);
  struct Rules {
    bool range = true, incidence = true, occlusion = true;
  };
  const auto seen = [&](const Eigen::Vector3d& p, bool on_plate, Rules rules) {
    const Eigen::Vector3d p_C = T_C_W * p;
    if (!(p_C.z() > 0.0)) return false;
    if (rules.range && (p_C.z() < options.min_depth_m || p_C.z() > options.max_depth_m)) return false;
    const double u = camera.fx * p_C.x() / p_C.z() + camera.cx;
    const double w = camera.fy * p_C.y() / p_C.z() + camera.cy;
    if (u <= -0.5 || w <= -0.5 || u >= camera.width - 0.5 || w >= camera.height - 0.5) return false;
    const Eigen::Vector3d ray = (p - o).normalized();
    if (rules.incidence && std::abs(ray.z()) < cos_limit) return false;  // both surfaces face +z
    if (on_plate || !rules.occlusion) return true;
    const double t = (pz - o.z()) / (p.z() - o.z());   // where the segment crosses the plate's height
    const Eigen::Vector3d q = o + t * (p - o);
    return !(t > 0.0 && t < 1.0 && q.x() > px0 && q.x() < px1 && q.y() > py0 && q.y() < py1);
  };
  const auto reference = [&](double x0, double y0, double x1, double y1, double z, bool on_plate,
                             Rules rules) {
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> uniform(0.0, 1.0);
    const int n = 200000;
    int hits = 0;
    for (int k = 0; k < n; ++k) {
      hits += seen({x0 + (x1 - x0) * uniform(rng), y0 + (y1 - y0) * uniform(rng), z}, on_plate, rules);
    }
    return (x1 - x0) * (y1 - y0) * hits / n;
  };
  const double floor_ref = reference(-4, -4, 4, 4, 0.0, false, {});
  const double plate_ref = reference(px0, py0, px1, py1, pz, true, {});
  // Each rule must cut something for the comparison to test it.
  EXPECT_GT(reference(-4, -4, 4, 4, 0.0, false, {false, true, true}), floor_ref + 1.0);
  EXPECT_GT(reference(-4, -4, 4, 4, 0.0, false, {true, false, true}), floor_ref + 0.3);
  EXPECT_GT(reference(-4, -4, 4, 4, 0.0, false, {true, true, false}), floor_ref + 0.3);
  ASSERT_GT(floor_ref, 1.0);
  EXPECT_NEAR(VisibleArea(v, mesh, 0, 2), floor_ref, 0.015 * floor_ref);
  EXPECT_NEAR(VisibleArea(v, mesh, 2, 2), plate_ref, 0.015 * plate_ref);
  // Without the occluder the floor gains the plate's shadow.
  TriangleMesh floor_only;
  AddRectangle(&floor_only, -4.0, -4.0, 4.0, 4.0, 0.0);
  Renderer open_renderer(floor_only, RenderOptions{});
  SurfaceVisibilityRecorder open(floor_only, options);
  open.AddFrame(camera, T_W_C, open_renderer.Render(camera, T_W_C).depth_m);
  EXPECT_GT(VisibleArea(open.Result(), floor_only, 0, 2), floor_ref + 0.1);
}

TEST(SurfaceVisibilityRecorder, RejectsBadInput) {
  TriangleMesh mesh;
  AddRectangle(&mesh, 0.0, 0.0, 1.0, 1.0, 0.0);
  SurfaceVisibilityOptions options;
  options.max_depth_m = 0.0;
  testing::ExpectInputError([&] { SurfaceVisibilityRecorder(mesh, options); }, {"max_depth_m"});
  SurfaceVisibilityRecorder recorder(mesh, SurfaceVisibilityOptions{});
  const PinholeCamera camera = Camera(8, 6, 5.0);
  testing::ExpectInputError(
      [&] { recorder.AddFrame(camera, SE3d::Identity(), cv::Mat(5, 8, CV_32FC1, cv::Scalar(1))); },
      {"8x6"});
}

TEST(SurfaceVisibilityFile, RoundTripsAndRejectsCorruptOrForeignFiles) {
  testing::TempDir dir;
  TriangleMesh mesh;
  AddRectangle(&mesh, -2.0, -1.0, 2.0, 1.0, 0.0);
  AddRectangle(&mesh, 5.0, 5.0, 5.001, 5.001, 0.0);  // never seen, level 1
  const SurfaceVisibility v = SeenFromAboveTheEnd(mesh);
  const auto file = dir / "scene_visible.bin";
  WriteSurfaceVisibility(v, mesh, file);
  const SurfaceVisibility back = ReadSurfaceVisibility(file, mesh);
  ASSERT_EQ(back.num_triangles(), v.num_triangles());
  EXPECT_EQ(back.cell_m(), v.cell_m());
  for (std::size_t t = 0; t < v.num_triangles(); ++t) {
    EXPECT_EQ(back.level(t), v.level(t));
    EXPECT_EQ(back.num_visible(t), v.num_visible(t));
    for (std::uint64_t k = 0; k < v.num_sub_triangles(t); k += 97) {
      ASSERT_EQ(back.IsVisible(t, k), v.IsVisible(t, k)) << t << " " << k;
    }
  }

  const std::string bytes = testing::ReadTextFile(file);
  testing::WriteTextFile(dir / "short.bin", bytes.substr(0, bytes.size() - 3));
  testing::ExpectInputError([&] { ReadSurfaceVisibility(dir / "short.bin", mesh); },
                            {"short.bin", "words"});
  testing::WriteTextFile(dir / "magic.bin", "PLY" + bytes.substr(3));
  testing::ExpectInputError([&] { ReadSurfaceVisibility(dir / "magic.bin", mesh); },
                            {"magic.bin", "magic"});
  TriangleMesh moved = mesh;
  moved.vertices[0].x() += 0.01f;
  testing::ExpectInputError([&] { ReadSurfaceVisibility(file, moved); },
                            {"scene_visible.bin", "different scene mesh"});
  TriangleMesh fewer;
  AddRectangle(&fewer, -2.0, -1.0, 2.0, 1.0, 0.0);
  testing::ExpectInputError([&] { ReadSurfaceVisibility(file, fewer); },
                            {"4 triangles", "has 2"});
  std::string bad_level = bytes;
  for (int k = 0; k < 4; ++k) bad_level[32 + k] = 0;  // triangle 0's level (after magic, 3 × 8 bytes)
  testing::WriteTextFile(dir / "level.bin", bad_level);
  testing::ExpectInputError([&] { ReadSurfaceVisibility(dir / "level.bin", mesh); },
                            {"level.bin", "triangle 0 has level 0"});
  testing::ExpectInputError([&] { ReadSurfaceVisibility(dir / "missing.bin", mesh); },
                            {"missing.bin"});
}

}  // namespace
}  // namespace reefmap
