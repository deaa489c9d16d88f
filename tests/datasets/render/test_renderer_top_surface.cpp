// Renderer::TopSurfaceHeight, the terrain query of the rendered mission sensors
// (tests/experiments/simulate/test_rendered_mission_sensors.cpp tests the sensors themselves).
#include <cmath>

#include <gtest/gtest.h>

#include "reefmap/datasets/render/renderer.h"
#include "reefmap/datasets/scenes/fault_scarp.h"
#include "reefmap/datasets/scenes/seabed.h"

namespace reefmap {
namespace {

TEST(RendererTopSurface, IsTheVertexHeightAlsoThroughGridEdgesAndNaNOutside) {
  SinusoidalSeabedOptions o;
  o.size_x_m = 20.0;
  o.size_y_m = 20.0;
  o.cell_m = 0.05;
  const Scene scene = BuildSinusoidalSeabed(o, 1);
  const Renderer renderer(scene.mesh, RenderOptions{});
  // Grid lines (x or y multiples of the cell): vertical rays through shared edges still hit.
  for (double x : {-9.0, -4.05, -0.0, 0.0, 1.234, 7.5}) {
    for (double y : {-5.0, -1e-20, 0.0, 2.2, 9.9}) {
      ASSERT_TRUE(std::isfinite(renderer.TopSurfaceHeight(x, y))) << x << ", " << y;
    }
  }
  // At every mesh vertex the top surface is the vertex height.
  for (std::size_t i = 0; i < scene.mesh.vertices.size(); i += 97) {
    const Eigen::Vector3f& v = scene.mesh.vertices[i];
    if (std::abs(v.x()) > 9.9 || std::abs(v.y()) > 9.9) continue;
    ASSERT_NEAR(renderer.TopSurfaceHeight(v.x(), v.y()), v.z(), 1e-4);
  }
  EXPECT_TRUE(std::isnan(renderer.TopSurfaceHeight(50.0, 0.0)));
}

TEST(RendererTopSurface, FaultScarpHasTerrainEverywhereInside) {
  FaultScarpOptions o;
  o.size_x_m = 90.0;
  o.size_y_m = 30.0;
  const Scene scene = BuildFaultScarp(o, 1);
  const Renderer renderer(scene.mesh, RenderOptions{});
  int missing = 0;
  for (double x = -44.0; x <= 44.0; x += 0.0973) {
    for (double y : {-1e-20, 0.0, 0.125, 3.0}) {
      if (!std::isfinite(renderer.TopSurfaceHeight(x, y))) ++missing;
    }
  }
  EXPECT_EQ(missing, 0);
}

}  // namespace
}  // namespace reefmap
