#include <gtest/gtest.h>

#include "reefmap/core/geometry/pinhole_camera.h"

namespace reefmap {
namespace {

PinholeCamera Tum() { return PinholeCamera{517.3, 516.5, 318.6, 255.3, 640, 480}; }
PinholeCamera Icl() { return PinholeCamera{481.2, -480.0, 319.5, 239.5, 640, 480}; }

TEST(PinholeCamera, ProjectMatchesHandComputedPixel) {
  Eigen::Vector2d uv;
  ASSERT_TRUE(Tum().Project(Eigen::Vector3d(0.2, -0.1, 2.0), &uv));
  EXPECT_NEAR(uv.x(), 517.3 * 0.1 + 318.6, 1e-12);
  EXPECT_NEAR(uv.y(), 516.5 * -0.05 + 255.3, 1e-12);
}

TEST(PinholeCamera, NegativeFyFlipsTheVerticalAxis) {
  // ICL-NUIM: y up in the camera frame, so a point above the axis lands above the centre row.
  Eigen::Vector2d uv;
  ASSERT_TRUE(Icl().Project(Eigen::Vector3d(0.0, 0.5, 1.0), &uv));
  EXPECT_NEAR(uv.y(), 239.5 - 240.0, 1e-12);
}

TEST(PinholeCamera, RoundTripForBothSignsOfFy) {
  for (const PinholeCamera& cam : {Tum(), Icl()}) {
    for (double u : {0.0, 100.25, 639.0}) {
      for (double v : {0.0, 250.5, 479.0}) {
        for (double z : {0.3, 2.0, 17.5}) {
          const Eigen::Vector3d p = cam.BackProject(u, v, z);
          EXPECT_NEAR(p.z(), z, 1e-12);
          Eigen::Vector2d uv;
          ASSERT_TRUE(cam.Project(p, &uv));
          EXPECT_NEAR(uv.x(), u, 1e-9) << "fy=" << cam.fy;
          EXPECT_NEAR(uv.y(), v, 1e-9) << "fy=" << cam.fy;
        }
      }
    }
  }
}

TEST(PinholeCamera, RejectsPointsBehindTheCamera) {
  Eigen::Vector2d uv(-1, -1);
  EXPECT_FALSE(Tum().Project(Eigen::Vector3d(0, 0, 0), &uv));
  EXPECT_FALSE(Tum().Project(Eigen::Vector3d(0, 0, -1), &uv));
  EXPECT_EQ(uv, Eigen::Vector2d(-1, -1));
}

TEST(PinholeCamera, RangeToDepthUndoesTheRayLength) {
  const PinholeCamera cam = Icl();
  const Eigen::Vector3d p = cam.BackProject(12.0, 400.0, 3.0);
  EXPECT_NEAR(cam.RangeToDepth(12.0, 400.0, p.norm()), 3.0, 1e-12);
  EXPECT_NEAR(cam.RangeToDepth(cam.cx, cam.cy, 2.5), 2.5, 1e-12);  // on the axis: equal
}

TEST(PinholeCamera, InImageUsesPixelCentres) {
  const PinholeCamera cam = Tum();
  EXPECT_TRUE(cam.InImage({0.0, 0.0}));
  EXPECT_TRUE(cam.InImage({639.49, 479.49}));
  EXPECT_FALSE(cam.InImage({639.5, 0.0}));
  EXPECT_FALSE(cam.InImage({-0.5, 0.0}));
}

TEST(PinholeCamera, ScaledKeepsTheSameRays) {
  const PinholeCamera cam = Tum();
  const PinholeCamera half = cam.Scaled(0.5);
  EXPECT_EQ(half.width, 320);
  EXPECT_EQ(half.height, 240);
  // Pixel centre (u, v) at full resolution is (u + 0.5)/2 − 0.5 at half resolution.
  const Eigen::Vector3d ray = cam.RayZ1(101.0, 51.0);
  const Eigen::Vector3d ray_half = half.RayZ1((101.0 + 0.5) / 2 - 0.5, (51.0 + 0.5) / 2 - 0.5);
  EXPECT_NEAR((ray - ray_half).norm(), 0.0, 1e-12);
}

TEST(PinholeCamera, ValidateNamesTheBadField) {
  PinholeCamera cam = Tum();
  EXPECT_TRUE(cam.Validate().ok());
  cam.fy = 0.0;
  EXPECT_NE(cam.Validate().message().find("fy"), std::string::npos);
  cam = Tum();
  cam.width = 0;
  EXPECT_NE(cam.Validate().message().find("width"), std::string::npos);
  cam = Icl();
  EXPECT_TRUE(cam.Validate().ok()) << "negative fy must be valid";
}

}  // namespace
}  // namespace reefmap
