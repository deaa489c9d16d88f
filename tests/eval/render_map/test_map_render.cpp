// Disc splatting: projected position and size, ellipses for oblique discs, occlusion, culling,
// paths, framing, and the empty map.

#include <cmath>

#include <gtest/gtest.h>

#include "reefmap/eval/render_map/map_render.h"
#include "support/expect_error.h"
#include "support/temp_dir.h"

namespace reefmap {
namespace {

using testing::ExpectInputError;

// 100 × 100 pixels, f = 200, looking along world +z from the origin (camera frame = world frame).
MapView StraightView() {
  MapView v;
  v.camera = {200.0, 200.0, 49.5, 49.5, 100, 100};
  return v;
}

MapRenderOptions Exact() {
  MapRenderOptions o;
  o.supersample = 1;
  o.shade = false;
  o.outline_depth_jumps = false;
  o.min_radius_px = 0.0;
  return o;
}

MapElement Disc(Eigen::Vector3f p, float radius, Eigen::Vector3f n, std::uint8_t r, std::uint8_t g,
                std::uint8_t b) {
  MapElement e;
  e.p_W = p;
  e.n_W = n;
  e.radius_m = radius;
  e.r = r;
  e.g = g;
  e.b = b;
  return e;
}

bool IsColour(const cv::Mat& image, int x, int y, Rgb c) {
  const cv::Vec3b px = image.at<cv::Vec3b>(y, x);
  return px[0] == c.b && px[1] == c.g && px[2] == c.r;
}

struct Coverage {
  int pixels = 0;
  double u_mean = 0.0, v_mean = 0.0;
  int u_min = 1 << 20, u_max = -1, v_min = 1 << 20, v_max = -1;
};

Coverage CoverageOf(const cv::Mat& image, Rgb c) {
  Coverage out;
  for (int y = 0; y < image.rows; ++y) {
    for (int x = 0; x < image.cols; ++x) {
      if (!IsColour(image, x, y, c)) continue;
      ++out.pixels;
      out.u_mean += x;
      out.v_mean += y;
      out.u_min = std::min(out.u_min, x);
      out.u_max = std::max(out.u_max, x);
      out.v_min = std::min(out.v_min, y);
      out.v_max = std::max(out.v_max, y);
    }
  }
  if (out.pixels > 0) {
    out.u_mean /= out.pixels;
    out.v_mean /= out.pixels;
  }
  return out;
}

const Rgb kRed{220, 20, 20}, kBlue{20, 20, 220};

TEST(MapRender, ADiscLandsOnItsProjectionWithTheExpectedRadius) {
  MapCloud map;
  // (0.2, −0.1, 2) projects to u = 200·0.1 + 49.5 = 69.5, v = −10 + 49.5 = 39.5; radius 0.1 m at
  // 2 m is 200·0.1/2 = 10 px.
  map.elements.push_back(Disc({0.2f, -0.1f, 2.0f}, 0.1f, {0, 0, -1}, kRed.r, kRed.g, kRed.b));
  MapRenderStats stats;
  const cv::Mat image = RenderMap(map, StraightView(), {}, Exact(), &stats);
  ASSERT_EQ(image.cols, 100);
  ASSERT_EQ(image.rows, 100);
  EXPECT_EQ(stats.elements_drawn, 1u);
  const Coverage c = CoverageOf(image, kRed);
  EXPECT_NEAR(c.u_mean, 69.5, 0.3);
  EXPECT_NEAR(c.v_mean, 39.5, 0.3);
  EXPECT_NEAR(c.u_max - c.u_min + 1, 20, 1);
  EXPECT_NEAR(c.v_max - c.v_min + 1, 20, 1);
  EXPECT_NEAR(c.pixels, M_PI * 100.0, 0.05 * M_PI * 100.0);
  EXPECT_TRUE(IsColour(image, 2, 2, MapRenderOptions{}.background));
}

TEST(MapRender, AnObliqueDiscIsAnEllipse) {
  MapCloud map;
  // Normal turned 60° about the camera's y axis: the disc spans cos 60° = half its width along u.
  const float a = static_cast<float>(M_PI / 3.0);
  map.elements.push_back(Disc({0, 0, 2}, 0.1f, {std::sin(a), 0, -std::cos(a)}, kRed.r, kRed.g, kRed.b));
  const Coverage c = CoverageOf(RenderMap(map, StraightView(), {}, Exact()), kRed);
  EXPECT_NEAR(c.u_max - c.u_min + 1, 10, 1.5);
  EXPECT_NEAR(c.v_max - c.v_min + 1, 20, 1);
  EXPECT_NEAR(c.pixels, 0.5 * M_PI * 100.0, 0.08 * M_PI * 100.0);
}

TEST(MapRender, NearerElementsOccludeFartherOnesWhateverTheOrder) {
  for (bool near_first : {true, false}) {
    MapCloud map;
    const MapElement near = Disc({0, 0, 2}, 0.05f, {0, 0, -1}, kRed.r, kRed.g, kRed.b);
    const MapElement far = Disc({0, 0, 3}, 0.3f, {0, 0, -1}, kBlue.r, kBlue.g, kBlue.b);
    map.elements = near_first ? std::vector<MapElement>{near, far} : std::vector<MapElement>{far, near};
    const cv::Mat image = RenderMap(map, StraightView(), {}, Exact());
    EXPECT_TRUE(IsColour(image, 49, 49, kRed)) << "near first: " << near_first;
    EXPECT_TRUE(IsColour(image, 49, 49 + 8, kBlue)) << "outside the near disc the far one shows";
  }
}

TEST(MapRender, IntersectingDiscsOccludePerPixel) {
  // Two discs crossing at x = 0: each is nearer on one side, so each wins one half.
  MapCloud map;
  const float s = std::sqrt(0.5f);
  map.elements.push_back(Disc({0, 0, 2}, 0.2f, {s, 0, -s}, kRed.r, kRed.g, kRed.b));
  map.elements.push_back(Disc({0, 0, 2}, 0.2f, {-s, 0, -s}, kBlue.r, kBlue.g, kBlue.b));
  const cv::Mat image = RenderMap(map, StraightView(), {}, Exact());
  // Red's plane z = 2 + x is nearer for x < 0 (left), blue's z = 2 − x for x > 0 (right).
  EXPECT_TRUE(IsColour(image, 40, 49, kRed));
  EXPECT_TRUE(IsColour(image, 59, 49, kBlue));
}

TEST(MapRender, BackFacesAreCulledOnRequest) {
  MapCloud map;
  map.elements.push_back(Disc({0, 0, 2}, 0.1f, {0, 0, 1}, kRed.r, kRed.g, kRed.b));  // faces away
  MapRenderStats stats;
  const cv::Mat culled = RenderMap(map, StraightView(), {}, Exact(), &stats);
  EXPECT_EQ(CoverageOf(culled, kRed).pixels, 0);
  EXPECT_EQ(stats.elements_culled, 1u);
  MapRenderOptions both_sides = Exact();
  both_sides.cull_back_faces = false;
  EXPECT_GT(CoverageOf(RenderMap(map, StraightView(), {}, both_sides), kRed).pixels, 250);
}

TEST(MapRender, ElementsWithoutNormalFaceTheCameraAndTinyOnesStillShow) {
  MapCloud map;
  map.elements.push_back(Disc({0, 0, 2}, 0.1f, {0, 0, 0}, kRed.r, kRed.g, kRed.b));
  map.elements.push_back(Disc({0.3f, 0.3f, 3}, 1e-5f, {0, 0, -1}, kBlue.r, kBlue.g, kBlue.b));
  MapRenderOptions o = Exact();
  o.min_radius_px = 0.75;
  const cv::Mat image = RenderMap(map, StraightView(), {}, o);
  EXPECT_NEAR(CoverageOf(image, kRed).pixels, M_PI * 100.0, 0.05 * M_PI * 100.0);
  const Coverage tiny = CoverageOf(image, kBlue);
  EXPECT_GE(tiny.pixels, 1);
  EXPECT_LE(tiny.pixels, 4);
  EXPECT_NEAR(tiny.u_mean, 200.0 * 0.1 + 49.5, 1.0);
}

TEST(MapRender, ShadingFollowsTheNormal) {
  MapCloud map;
  map.elements.push_back(Disc({-0.3f, 0, 3}, 0.1f, {0, 0, -1}, 200, 200, 200));
  const float a = static_cast<float>(M_PI / 3.0);
  map.elements.push_back(Disc({0.3f, 0, 3}, 0.1f, {std::sin(a), 0, -std::cos(a)}, 200, 200, 200));
  MapRenderOptions o = Exact();
  o.shade = true;
  o.light_direction_C = {0, 0, -1};  // a head light
  o.ambient = 0.2;
  const cv::Mat image = RenderMap(map, StraightView(), {}, o);
  const cv::Vec3b facing = image.at<cv::Vec3b>(49, 49 - 20), oblique = image.at<cv::Vec3b>(49, 49 + 20);
  EXPECT_EQ(facing[1], 200);
  EXPECT_NEAR(oblique[1], 200 * (0.2 + 0.8 * 0.5), 1.0);
}

TEST(MapRender, PathsAreDepthTestedOrDrawnOnTop) {
  MapCloud map;
  map.elements.push_back(Disc({0, 0, 2}, 0.2f, {0, 0, -1}, kBlue.r, kBlue.g, kBlue.b));
  MapPolyline3D path;
  path.points_W = {{-1, 0, 4}, {1, 0, 4}};  // behind the disc, across the image centre
  path.colour = kRed;
  path.occluded_opacity = 0.0;
  path.start_marker = false;
  const cv::Mat tested = RenderMap(map, StraightView(), {path}, Exact());
  EXPECT_TRUE(IsColour(tested, 49, 49, kBlue)) << "hidden behind the disc";
  EXPECT_TRUE(IsColour(tested, 49 - 30, 49, kRed) || IsColour(tested, 49 - 30, 50, kRed))
      << "visible beside it";
  path.depth_test = false;
  const cv::Mat on_top = RenderMap(map, StraightView(), {path}, Exact());
  EXPECT_TRUE(IsColour(on_top, 49, 49, kRed) || IsColour(on_top, 49, 50, kRed));
}

TEST(MapRender, AnEmptyMapIsTheBackgroundAndCannotBeFramed) {
  MapRenderOptions o = Exact();
  o.background = {10, 20, 30};
  const cv::Mat image = RenderMap(MapCloud{}, StraightView(), {}, o);
  ASSERT_EQ(image.size(), cv::Size(100, 100));
  for (int y = 0; y < 100; y += 9) {
    for (int x = 0; x < 100; x += 9) EXPECT_TRUE(IsColour(image, x, y, o.background)) << x << "," << y;
  }
  ExpectInputError([] { DefaultMapView(MapCloud{}, {}); }, {"nothing to frame"});
}

TEST(DefaultMapView, FramesTheBoxObliquelyFromAbove) {
  MapCloud map;
  for (int i = 0; i <= 10; ++i) {
    for (int j = 0; j <= 8; ++j) map.elements.push_back(Disc({0.6f * i - 3, 0.6f * j - 2.5f, 0}, 0.1f, {0, 0, 1}, 150, 150, 150));
  }
  map.elements.push_back(Disc({0, 0, 2.5f}, 0.1f, {0, 0, 1}, 150, 150, 150));  // a wall top
  ViewpointOptions o;
  o.width_px = 400;
  o.height_px = 300;
  o.trim_fraction = 0.0;
  const MapView view = DefaultMapView(map, {}, o);
  EXPECT_EQ(view.camera.width, 400);
  EXPECT_EQ(view.camera.height, 300);
  const Eigen::Vector3d forward = view.T_W_C.linear().col(2);
  EXPECT_NEAR(std::asin(-forward.z()) * 180.0 / M_PI, 45.0, 1e-6) << "looks down at 45°";
  const Eigen::AlignedBox3d box = FramedBounds(map, {}, 0.0);
  const SE3d T_C_W = Inverse(view.T_W_C);
  double u0 = 1e9, u1 = -1e9, v0 = 1e9, v1 = -1e9;
  for (int c = 0; c < 8; ++c) {
    Eigen::Vector2d uv;
    ASSERT_TRUE(view.camera.Project(T_C_W * box.corner(static_cast<Eigen::AlignedBox3d::CornerType>(c)), &uv));
    u0 = std::min(u0, uv.x());
    u1 = std::max(u1, uv.x());
    v0 = std::min(v0, uv.y());
    v1 = std::max(v1, uv.y());
  }
  // Inside the 4 % margins, and tight on at least one pair of sides.
  EXPECT_GE(u0, 0.04 * 400 - 0.5 - 1e-6);
  EXPECT_LE(u1, 400 - 0.5 - 0.04 * 400 + 1e-6);
  EXPECT_GE(v0, 0.04 * 300 - 0.5 - 1e-6);
  EXPECT_LE(v1, 300 - 0.5 - 0.04 * 300 + 1e-6);
  EXPECT_TRUE(std::abs(u0 - (0.04 * 400 - 0.5)) < 1.0 || std::abs(v0 - (0.04 * 300 - 0.5)) < 1.0);
  EXPECT_NEAR(0.5 * (u0 + u1), 199.5, 1.5) << "centred";
  EXPECT_NEAR(0.5 * (v0 + v1), 149.5, 1.5);
  // Every floor disc is drawn.
  MapRenderOptions r;
  r.supersample = 1;
  MapRenderStats stats;
  RenderMap(map, view, {}, r, &stats);
  EXPECT_EQ(stats.elements_drawn, map.elements.size());
}

TEST(MapRender, BadOptionsAreInputErrors) {
  MapRenderOptions o;
  o.supersample = 0;
  ExpectInputError([&] { RenderMap(MapCloud{}, StraightView(), {}, o); }, {"supersample"});
  ViewpointOptions v;
  v.elevation_deg = 95;
  ExpectInputError([&] { FrameBox(Eigen::AlignedBox3d(Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones()), v); },
                   {"elevation_deg"});
}

}  // namespace
}  // namespace reefmap
