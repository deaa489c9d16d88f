#include <cmath>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "reefmap/datasets/render/renderer.h"
#include "reefmap/datasets/scenes/primitives.h"
#include "reefmap/datasets/scenes/scene_classes.h"
#include "reefmap/datasets/scenes/seabed.h"
#include "reefmap/datasets/trajectory/trajectory.h"
#include "support/expect_error.h"

namespace reefmap {
namespace {

PinholeCamera SmallCamera(int width = 160, int height = 120) {
  PinholeCamera c;
  c.width = width;
  c.height = height;
  c.fx = c.fy = 140.0;
  c.cx = 0.5 * width - 0.5;
  c.cy = 0.5 * height - 0.5;
  return c;
}

// The world-frame ray through pixel (u, v) scaled so that its camera-frame z is 1: the hit
// distance along it is the z-depth.
Eigen::Vector3d RayW(const PinholeCamera& cam, const SE3d& T_W_C, int u, int v) {
  return T_W_C.rotation() * cam.RayZ1(u, v);
}

TEST(Renderer, PlaneDepthEqualsAnalyticDepth) {
  FlatSeabedOptions seabed;
  seabed.cell_m = 2.0;
  seabed.depth_z_m = -1.0;
  const Scene scene = BuildFlatSeabed(seabed, 1);
  Renderer renderer(scene.mesh, RenderOptions{});
  const PinholeCamera cam = SmallCamera();
  const SE3d T_W_C = LookAt({0.4, -0.3, 2.2}, {1.5, 0.8, -1.0}, Eigen::Vector3d::UnitZ());
  const RenderedFrame f = renderer.Render(cam, T_W_C);
  const Eigen::Vector3d o = T_W_C.translation();
  int checked = 0;
  for (int v = 0; v < cam.height; ++v) {
    for (int u = 0; u < cam.width; ++u) {
      const Eigen::Vector3d d = RayW(cam, T_W_C, u, v);
      const double t = (seabed.depth_z_m - o.z()) / d.z();  // ray–plane intersection
      const Eigen::Vector3d p = o + t * d;
      if (!(t > 0) || std::abs(p.x()) > 19.9 || std::abs(p.y()) > 19.9) continue;
      ASSERT_NEAR(f.depth_m.at<float>(v, u), t, 1e-4) << "pixel " << u << ", " << v;
      ++checked;
    }
  }
  EXPECT_GT(checked, cam.width * cam.height / 2);
  // Normals face the camera: the world +z normal expressed in the camera frame.
  const Eigen::Vector3d n_C = T_W_C.rotation().transpose() * Eigen::Vector3d::UnitZ();
  const cv::Vec3f n = f.normals_C.at<cv::Vec3f>(cam.height - 1, cam.width / 2);
  EXPECT_NEAR(n[0], n_C.x(), 1e-5);
  EXPECT_NEAR(n[1], n_C.y(), 1e-5);
  EXPECT_NEAR(n[2], n_C.z(), 1e-5);
}

TEST(Renderer, SphereDepthEqualsAnalyticDepth) {
  const double r = 1.0;
  const Eigen::Vector3d centre(0.2, -0.1, 0.3);
  TriangleMesh sphere = MakeEllipsoid(Eigen::Vector3f::Constant(static_cast<float>(r)), 512, {});
  sphere.Transform(SE3d(Eigen::Translation3d(centre)));
  Renderer renderer(sphere, RenderOptions{});
  const PinholeCamera cam = SmallCamera();
  const SE3d T_W_C = LookAt({3.0, 1.0, 1.5}, centre, Eigen::Vector3d::UnitZ());
  const RenderedFrame f = renderer.Render(cam, T_W_C);
  const Eigen::Vector3d o = T_W_C.translation() - centre;
  int checked = 0;
  for (int v = 0; v < cam.height; ++v) {
    for (int u = 0; u < cam.width; ++u) {
      const Eigen::Vector3d d = RayW(cam, T_W_C, u, v);
      // |o + t d|² = r²: a t² + 2 b t + c = 0, nearest root.
      const double a = d.squaredNorm(), b = o.dot(d), c = o.squaredNorm() - r * r;
      const double disc = b * b - a * c;
      if (disc <= 0) {
        EXPECT_EQ(f.depth_m.at<float>(v, u), 0.0f);
        continue;
      }
      const double t = (-b - std::sqrt(disc)) / a;
      const Eigen::Vector3d normal = (o + t * d).normalized();
      // Beyond 60° incidence the tessellation's chord error grows; the silhouette is skipped.
      if (-normal.dot(d.normalized()) < 0.5) continue;
      ASSERT_NEAR(f.depth_m.at<float>(v, u), t, 1e-4) << "pixel " << u << ", " << v;
      ++checked;
    }
  }
  EXPECT_GT(checked, 1000);
}

TEST(Renderer, LabelsInstancesAndMissesCarryTriangleAttributes) {
  // Two boxes of different classes side by side, seen from above; everything else misses.
  TriangleMesh mesh = MakeBox({1.0f, 1.0f, 0.5f}, {7, 3, {255, 0, 0}});
  mesh.Append(MakeBox({1.0f, 1.0f, 0.5f}, {9, 4, {0, 0, 255}}), SE3d(Eigen::Translation3d(2.5, 0, 0)));
  Renderer renderer(mesh, RenderOptions{});
  const PinholeCamera cam = SmallCamera();
  const SE3d T_W_C = LookAt({1.25, 0.0, 6.0}, {1.25, 0.0, 0.0}, Eigen::Vector3d::UnitX());
  const RenderedFrame f = renderer.Render(cam, T_W_C);
  int left = 0, right = 0, misses = 0;
  for (int v = 0; v < cam.height; ++v) {
    for (int u = 0; u < cam.width; ++u) {
      const float z = f.depth_m.at<float>(v, u);
      const std::uint16_t label = f.labels.at<std::uint16_t>(v, u);
      const std::uint16_t instance = f.instances.at<std::uint16_t>(v, u);
      if (z == 0.0f) {
        EXPECT_EQ(label, kUnknownClassId);
        EXPECT_EQ(instance, kNoInstanceId);
        ++misses;
        continue;
      }
      const Eigen::Vector3d p = T_W_C * cam.BackProject(u, v, z);
      // Box tops, and the inner side walls seen through the gap between the boxes.
      ASSERT_LE(std::abs(p.z()), 0.5 + 1e-4);
      if (p.x() < 1.25) {
        EXPECT_EQ(label, 7);
        EXPECT_EQ(instance, 3);
        EXPECT_EQ(f.rgb.at<cv::Vec3b>(v, u)[2], 0);
        ++left;
      } else {
        EXPECT_EQ(label, 9);
        EXPECT_EQ(instance, 4);
        EXPECT_EQ(f.rgb.at<cv::Vec3b>(v, u)[0], 0);
        ++right;
      }
    }
  }
  EXPECT_GT(left, 100);
  EXPECT_GT(right, 100);
  EXPECT_GT(misses, 100);
  EXPECT_EQ(f.stats.hits, left + right);
  EXPECT_EQ(f.stats.rays, cam.width * cam.height);
}

TEST(Renderer, DynamicObjectFollowsItsPose) {
  FlatSeabedOptions seabed;
  seabed.cell_m = 4.0;
  Renderer renderer(BuildFlatSeabed(seabed, 1).mesh, RenderOptions{});
  const TriangleMesh cube = MakeBox({0.5f, 0.5f, 0.5f}, {scene_classes::kDiver, 1, {255, 255, 0}});
  const SE3d T_W_O = SE3d(Eigen::Translation3d(0.3, 0.2, 1.0)) *
                     SE3d(Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()));
  renderer.SetDynamicObject(cube, T_W_O);
  const PinholeCamera cam = SmallCamera();
  const SE3d T_W_C = LookAt({0.0, 0.0, 5.0}, {0.0, 0.0, 0.0}, Eigen::Vector3d::UnitX());
  const RenderedFrame f = renderer.Render(cam, T_W_C);
  ASSERT_GT(f.stats.dynamic_hits, 100);
  for (int v = 0; v < cam.height; ++v) {
    for (int u = 0; u < cam.width; ++u) {
      const float z = f.depth_m.at<float>(v, u);
      const Eigen::Vector3d p_O = T_W_O.inverse() * (T_W_C * cam.BackProject(u, v, z));
      if (f.labels.at<std::uint16_t>(v, u) == scene_classes::kDiver) {
        ASSERT_NEAR(p_O.z(), 0.5, 1e-4);  // the cube's top face, wherever the pose put it
        EXPECT_LE(p_O.head<2>().cwiseAbs().maxCoeff(), 0.5 + 1e-4);
      } else {
        ASSERT_NEAR(z, 5.0, 1e-4);  // the seabed
      }
    }
  }
  renderer.SetDynamicObjectPose(SE3d(Eigen::Translation3d(30.0, 0.0, 1.0)));  // out of view
  const RenderedFrame g = renderer.Render(cam, T_W_C);
  EXPECT_EQ(g.stats.dynamic_hits, 0);
  EXPECT_NEAR(g.depth_m.at<float>(cam.height / 2, cam.width / 2), 5.0, 1e-4);
}

TEST(Renderer, RecordsSeenTrianglesOfTheFootprint) {
  FlatSeabedOptions seabed;
  seabed.cell_m = 1.0;
  const Scene scene = BuildFlatSeabed(seabed, 1);
  RenderOptions options;
  options.record_seen = true;
  Renderer renderer(scene.mesh, options);
  const PinholeCamera cam = SmallCamera();
  const SE3d T_W_C = LookAt({0.0, 0.0, 4.0}, {0.0, 0.0, 0.0}, Eigen::Vector3d::UnitX());
  renderer.Render(cam, T_W_C);
  const std::vector<std::uint8_t> seen = renderer.SeenTriangles();
  ASSERT_EQ(seen.size(), scene.mesh.num_triangles());
  // Footprint half extents on the ground: (W/2)/fx · 4 m along the image axes.
  const double half_u = 0.5 * cam.width / cam.fx * 4.0, half_v = 0.5 * cam.height / cam.fy * 4.0;
  int seen_count = 0;
  for (std::size_t i = 0; i < seen.size(); ++i) {
    Eigen::Vector3f lo = Eigen::Vector3f::Constant(1e9f), hi = -lo;
    for (int k = 0; k < 3; ++k) {
      lo = lo.cwiseMin(scene.mesh.vertices[scene.mesh.triangles[i][k]]);
      hi = hi.cwiseMax(scene.mesh.vertices[scene.mesh.triangles[i][k]]);
    }
    // Image u runs along world −y and v along −x for this pose (image up = +x).
    const bool inside = hi.y() < half_u - 0.1 && lo.y() > -half_u + 0.1 &&
                        hi.x() < half_v - 0.1 && lo.x() > -half_v + 0.1;
    const bool outside = lo.y() > half_u + 0.1 || hi.y() < -half_u - 0.1 ||
                         lo.x() > half_v + 0.1 || hi.x() < -half_v - 0.1;
    if (inside) {
      EXPECT_EQ(seen[i], 1) << "triangle " << i;
    }
    if (outside) {
      EXPECT_EQ(seen[i], 0) << "triangle " << i;
    }
    seen_count += seen[i];
  }
  EXPECT_GT(seen_count, 30);
  renderer.ResetSeen();
  const std::vector<std::uint8_t> cleared = renderer.SeenTriangles();
  EXPECT_EQ(std::count(cleared.begin(), cleared.end(), 1), 0);
}

TEST(Renderer, UnderwaterColourFollowsBeerLambertAndBackscatter) {
  TriangleMesh wall = MakeBox({10.0f, 10.0f, 0.1f}, {0, kNoInstanceId, {200, 150, 100}});
  RenderOptions options;
  options.underwater = true;
  options.ambient = 1.0;
  options.light_intensity = 0.0;
  Renderer renderer(wall, options);
  const PinholeCamera cam = SmallCamera(32, 24);
  const double height = 4.0;
  const SE3d T_W_C = LookAt({0, 0, 0.1 + height}, {0, 0, 0}, Eigen::Vector3d::UnitX());
  const RenderedFrame f = renderer.Render(cam, T_W_C);
  const int u = 3, v = 20;
  const double range = f.depth_m.at<float>(v, u) * cam.RayZ1(u, v).norm();
  const double albedo[3] = {200, 150, 100};
  for (int c = 0; c < 3; ++c) {
    const double expected =
        albedo[c] / 255.0 * std::exp(-options.attenuation_rgb_per_m[c] * range) +
        options.veiling_light_rgb[c] * (1.0 - std::exp(-options.backscatter_rgb_per_m[c] * range));
    EXPECT_NEAR(f.rgb.at<cv::Vec3b>(v, u)[c], expected * 255.0, 0.51) << "channel " << c;
  }
  // Red is absorbed fastest: relative to air, red loses more than blue.
  EXPECT_LT(f.rgb.at<cv::Vec3b>(v, u)[0], 200 * 0.3);
}

TEST(Renderer, RepeatedRendersAreByteIdentical) {
  const Scene scene = BuildSinusoidalSeabed(SinusoidalSeabedOptions{}, 3);
  Renderer renderer(scene.mesh, RenderOptions{});
  const PinholeCamera cam = SmallCamera();
  const SE3d T_W_C = LookAt({1.0, 2.0, 4.0}, {3.0, 1.0, 0.0}, Eigen::Vector3d::UnitZ());
  const RenderedFrame a = renderer.Render(cam, T_W_C), b = renderer.Render(cam, T_W_C);
  EXPECT_EQ(cv::norm(a.rgb, b.rgb, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(a.depth_m, b.depth_m, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(a.labels, b.labels, cv::NORM_INF), 0.0);
}

TEST(Renderer, RejectsBadInputWithClearMessages) {
  using testing::ExpectInputError;
  ExpectInputError([] { Renderer r(TriangleMesh{}, RenderOptions{}); }, {"no triangles"});
  TriangleMesh broken = MakeBox({1, 1, 1}, {});
  broken.triangles[0] = Eigen::Vector3i(0, 1, 99);
  ExpectInputError([&] { Renderer r(broken, RenderOptions{}); }, {"triangle 0", "out of range"});
  RenderOptions bad;
  bad.far_clip_m = -1.0;
  ExpectInputError([&] { Renderer r(MakeBox({1, 1, 1}, {}), bad); }, {"render.far_clip_m"});

  Renderer renderer(MakeBox({1.0f, 1.0f, 1.0f}, {}), RenderOptions{});
  PinholeCamera cam = SmallCamera();
  cam.width = 0;
  ExpectInputError([&] { renderer.Render(cam, SE3d::Identity()); }, {"camera", "width"});
  // From the box's centre every ray sees the inside of a face.
  ExpectInputError([&] { renderer.Render(SmallCamera(), SE3d::Identity()); }, {"inside geometry"});
}

}  // namespace
}  // namespace reefmap
