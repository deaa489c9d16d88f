#include <algorithm>
#include <cmath>
#include <functional>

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

// A 20 m floor slab whose top face is z = 0, of the given albedo.
TriangleMesh FloorSlab(const Rgb8& albedo) {
  TriangleMesh floor = MakeBox({10.0f, 10.0f, 0.1f}, {0, kNoInstanceId, albedo});
  floor.Transform(SE3d(Eigen::Translation3d(0, 0, -0.1)));
  return floor;
}

// The shading equation of render_options.h, written out for the floor's top face (normal +z)
// and a lamp, in double precision: albedo·(ambient + E·cos) + k_s·E·(n·h)^s per channel, 8-bit.
double ExpectedFloorByte(const RenderOptions& o, double albedo, const Eigen::Vector3d& p,
                         const Eigen::Vector3d& camera) {
  const Eigen::Vector3d n = Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d to_lamp = o.point_light_W - p;
  const double d2 = to_lamp.squaredNorm();
  const double irradiance = o.point_light_intensity * o.point_light_reference_m *
                            o.point_light_reference_m / (d2 + 0.1 * 0.1);
  const Eigen::Vector3d w = to_lamp / std::sqrt(d2);
  const Eigen::Vector3d h = (w + (camera - p).normalized()).normalized();
  const double cos_in = std::max(0.0, n.dot(w));
  double value = albedo / 255.0 * (o.ambient + irradiance * cos_in);
  if (cos_in > 0.0) value += o.specular_weight * irradiance * std::pow(std::max(0.0, n.dot(h)), o.specular_exponent);
  return std::min(1.0, value) * 255.0;
}

TEST(Renderer, LampLightFallsOffWithTheInverseSquareOfItsDistance) {
  RenderOptions options;
  options.ambient = 0.05;
  options.light_intensity = 0.0;
  options.point_light_intensity = 0.6;
  options.point_light_reference_m = 1.5;
  options.point_light_W = {0.3, -0.2, 2.0};
  Renderer renderer(FloorSlab({200, 120, 40}), options);
  const PinholeCamera cam = SmallCamera(64, 48);
  const SE3d T_W_C = LookAt({-1.0, 0.5, 3.0}, {0.5, 0.0, 0.0}, Eigen::Vector3d::UnitX());
  const RenderedFrame f = renderer.Render(cam, T_W_C);
  const double albedo[3] = {200, 120, 40};
  int checked = 0;
  double darkest = 255.0, brightest = 0.0;
  for (int v = 0; v < cam.height; v += 3) {
    for (int u = 0; u < cam.width; u += 3) {
      const float z = f.depth_m.at<float>(v, u);
      ASSERT_GT(z, 0.0f);
      const Eigen::Vector3d p = T_W_C * cam.BackProject(u, v, z);
      for (int c = 0; c < 3; ++c) {
        ASSERT_NEAR(f.rgb.at<cv::Vec3b>(v, u)[c], ExpectedFloorByte(options, albedo[c], p, T_W_C.translation()),
                    0.6) << "pixel " << u << ", " << v << " channel " << c;
      }
      darkest = std::min(darkest, double(f.rgb.at<cv::Vec3b>(v, u)[0]));
      brightest = std::max(brightest, double(f.rgb.at<cv::Vec3b>(v, u)[0]));
      ++checked;
    }
  }
  EXPECT_GT(checked, 300);
  EXPECT_GT(brightest, 1.5 * darkest);  // the fall-off is visible across the view
}

TEST(Renderer, HighlightsAreWhiteAndSitWhereTheLampMirrorsIntoTheCamera) {
  RenderOptions options;
  options.ambient = 0.1;
  options.light_intensity = 0.0;
  options.point_light_intensity = 0.5;
  options.point_light_W = {0.0, 0.0, 2.0};
  options.specular_weight = 1.0;
  options.specular_exponent = 30.0;
  Renderer renderer(FloorSlab({30, 60, 230}), options);
  const PinholeCamera cam = SmallCamera(65, 49);  // odd: pixel (32, 24) looks straight down
  const SE3d T_W_C = LookAt({0.0, 0.0, 3.0}, {0.0, 0.0, 0.0}, Eigen::Vector3d::UnitX());
  const RenderedFrame f = renderer.Render(cam, T_W_C);
  const double albedo[3] = {30, 60, 230};
  for (int v = 0; v < cam.height; v += 4) {
    for (int u = 0; u < cam.width; u += 4) {
      const Eigen::Vector3d p = T_W_C * cam.BackProject(u, v, f.depth_m.at<float>(v, u));
      for (int c = 0; c < 3; ++c) {
        ASSERT_NEAR(f.rgb.at<cv::Vec3b>(v, u)[c], ExpectedFloorByte(options, albedo[c], p, T_W_C.translation()),
                    0.6) << "pixel " << u << ", " << v << " channel " << c;
      }
    }
  }
  // The highlight adds the same amount to every channel: the blue floor desaturates there.
  const auto saturation = [&](int u, int v) {
    const cv::Vec3b p = f.rgb.at<cv::Vec3b>(v, u);
    const double hi = std::max({p[0], p[1], p[2]}), lo = std::min({p[0], p[1], p[2]});
    return (hi - lo) / hi;
  };
  EXPECT_LT(saturation(32, 24), 0.6);
  EXPECT_GT(saturation(0, 0), 0.75);
  EXPECT_GT(f.rgb.at<cv::Vec3b>(24, 32)[0], 3 * f.rgb.at<cv::Vec3b>(0, 0)[0]);
}

TEST(Renderer, SmoothShadingRemovesFacetStepsButKeepsBoxEdges) {
  RenderOptions flat;
  flat.ambient = 0.2;
  flat.light_intensity = 0.8;
  flat.light_direction_W = {0.4, 0.3, -1.0};
  RenderOptions smooth = flat;
  smooth.smooth_shading_crease_deg = 40.0;
  const TriangleMesh sphere = MakeEllipsoid(Eigen::Vector3f::Constant(1.0f), 16, {0, 1, {200, 200, 200}});
  const PinholeCamera cam = SmallCamera(120, 120);
  const SE3d T_W_C = LookAt({0.0, 0.0, 3.5}, {0.0, 0.0, 0.0}, Eigen::Vector3d::UnitX());
  const auto largest_step = [&](const RenderOptions& o) {
    Renderer renderer(sphere, o);
    const RenderedFrame f = renderer.Render(cam, T_W_C);
    int step = 0;
    for (int v = 0; v < cam.height; ++v) {
      for (int u = 0; u + 1 < cam.width; ++u) {
        const float z0 = f.depth_m.at<float>(v, u), z1 = f.depth_m.at<float>(v, u + 1);
        if (z0 == 0.0f || z1 == 0.0f || std::abs(z0 - z1) > 0.02f) continue;  // silhouettes
        step = std::max(step, std::abs(int(f.rgb.at<cv::Vec3b>(v, u)[1]) - int(f.rgb.at<cv::Vec3b>(v, u + 1)[1])));
      }
    }
    return step;
  };
  const int flat_step = largest_step(flat), smooth_step = largest_step(smooth);
  EXPECT_GT(flat_step, 10);  // 16 facets around: ~22° between neighbouring faces
  EXPECT_LT(smooth_step, flat_step / 2);
  // A box's faces meet at 90°, beyond the crease: the smooth render equals the flat one.
  const TriangleMesh box = MakeBox({0.8f, 0.6f, 0.5f}, {0, 1, {180, 90, 60}});
  const SE3d oblique = LookAt({2.5, 1.8, 2.2}, {0.0, 0.0, 0.0}, Eigen::Vector3d::UnitZ());
  Renderer flat_box(box, flat), smooth_box(box, smooth);
  const RenderedFrame a = flat_box.Render(cam, oblique), b = smooth_box.Render(cam, oblique);
  EXPECT_LE(cv::norm(a.rgb, b.rgb, cv::NORM_INF), 1.0);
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
  const auto expect_bad = [&](const std::function<void(RenderOptions&)>& spoil, const std::string& field) {
    RenderOptions o;
    spoil(o);
    ExpectInputError([&] { Renderer r(MakeBox({1, 1, 1}, {}), o); }, {"render." + field});
  };
  expect_bad([](RenderOptions& o) { o.point_light_intensity = -0.1; }, "point_light_intensity");
  expect_bad([](RenderOptions& o) { o.point_light_W.x() = std::nan(""); }, "point_light_W");
  expect_bad([](RenderOptions& o) { o.point_light_reference_m = 0.0; }, "point_light_reference_m");
  expect_bad([](RenderOptions& o) { o.specular_weight = -1.0; }, "specular_weight");
  expect_bad([](RenderOptions& o) { o.specular_exponent = 0.5; }, "specular_exponent");
  expect_bad([](RenderOptions& o) { o.smooth_shading_crease_deg = 180.0; }, "smooth_shading_crease_deg");

  Renderer renderer(MakeBox({1.0f, 1.0f, 1.0f}, {}), RenderOptions{});
  PinholeCamera cam = SmallCamera();
  cam.width = 0;
  ExpectInputError([&] { renderer.Render(cam, SE3d::Identity()); }, {"camera", "width"});
  // From the box's centre every ray sees the inside of a face.
  ExpectInputError([&] { renderer.Render(SmallCamera(), SE3d::Identity()); }, {"inside geometry"});
}

}  // namespace
}  // namespace reefmap
