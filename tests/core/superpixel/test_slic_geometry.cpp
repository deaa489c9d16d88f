// Superpixel geometry on analytically rendered scenes: planes, a sphere, a depth step.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "reefmap/core/superpixel/slic.h"
#include "reefmap/core/superpixel/slic_options.h"
#include "synthetic_views.h"

namespace reefmap {
namespace {

using testing::SmallCamera;

double AngleDeg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0)) * 180.0 / M_PI;
}

// Largest distance from p_C to a member pixel back-projected onto the plane n·p = n·p_C.
double ExpectedRadius(const SuperpixelImage& image, int k, const PinholeCamera& camera) {
  const Superpixel& sp = image.superpixels[k];
  const Eigen::Vector3d n = sp.n_C.cast<double>();
  const Eigen::Vector3d p = sp.p_C.cast<double>();
  double radius = 0.0;
  for (int i = 0; i < image.width * image.height; ++i) {
    if (image.assignment[i] != k) continue;
    const Eigen::Vector3d ray = camera.RayZ1(i % image.width, i / image.width);
    radius = std::max(radius, (ray * (n.dot(p) / n.dot(ray)) - p).norm());
  }
  return radius;
}

struct PlaneCase {
  const char* name;
  Eigen::Vector3d normal;  // facing the camera (negative z)
  double fy_sign;          // −1: ICL-NUIM style y-up camera
};

class SlicOnPlane : public ::testing::TestWithParam<PlaneCase> {};

TEST_P(SlicOnPlane, PositionNormalViewCosAndRadiusMatchThePlane) {
  const PlaneCase& c = GetParam();
  PinholeCamera camera = SmallCamera(160, 120, 150.0);
  camera.fy *= c.fy_sign;
  const Eigen::Vector3d n = c.normal.normalized();
  const Eigen::Vector3d point_on_plane(0.0, 0.0, 2.0);
  const double offset = n.dot(point_on_plane);
  const cv::Mat depth = testing::RenderPlaneDepth(camera, n, offset);
  const cv::Mat rgb = testing::StripeTexture(camera.width, camera.height, 13, 7);

  SlicOptions options;
  const SlicSuperpixels slic(options);
  const SuperpixelImage image = slic.Compute(rgb, depth, camera);
  ASSERT_EQ(image.superpixels.size(), 20u * 15u);
  int valid = 0;
  for (int k = 0; k < static_cast<int>(image.superpixels.size()); ++k) {
    const Superpixel& sp = image.superpixels[k];
    SCOPED_TRACE("superpixel " + std::to_string(k));
    ASSERT_TRUE(sp.valid) << "every superpixel of a noiseless plane must be valid";
    ++valid;
    const Eigen::Vector3d p = sp.p_C.cast<double>();
    const Eigen::Vector3d ray = camera.RayZ1(sp.centre_px.x(), sp.centre_px.y());
    // On the plane, and on the ray through the centre pixel.
    EXPECT_LT(std::abs(n.dot(p) - offset), 1e-3);
    EXPECT_LT((p - ray * (offset / n.dot(ray))).norm(), 1e-3);
    EXPECT_LT(AngleDeg(sp.n_C.cast<double>(), n), 1.0);
    EXPECT_NEAR(sp.view_cos, -n.dot(ray) / ray.norm(), 1e-3);
    EXPECT_NEAR(sp.inlier_ratio, 1.0f, 1e-6);
    EXPECT_EQ(sp.num_valid_depth, sp.num_pixels);
    EXPECT_NEAR(sp.radius_m, ExpectedRadius(image, k, camera), 1e-4);
    // A superpixel of about S×S pixels spans about S·z/f; its radius is within the 2S window.
    const double pixel_m = p.z() / camera.fx;
    EXPECT_GT(sp.radius_m, 0.25 * options.grid_size_px * pixel_m);
    EXPECT_LT(sp.radius_m, 1.5 * options.grid_size_px * pixel_m / sp.view_cos);
  }
  EXPECT_EQ(valid, 300);
}

INSTANTIATE_TEST_SUITE_P(
    Planes, SlicOnPlane,
    ::testing::Values(PlaneCase{"FrontoParallel", Eigen::Vector3d(0, 0, -1), 1.0},
                      PlaneCase{"Tilted", Eigen::Vector3d(0.5, -0.3, -1.0), 1.0},
                      PlaneCase{"TiltedNegativeFy", Eigen::Vector3d(-0.4, 0.6, -1.0), -1.0}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(SlicOnFrontoParallelPlane, RadiusIsTheLargestPixelDistanceTimesDepthOverFocal) {
  // Checked in pixel units, independently of the plane intersection used by ExpectedRadius.
  const PinholeCamera camera = SmallCamera(64, 48, 100.0);
  const cv::Mat rgb = testing::StripeTexture(camera.width, camera.height, 5, 3);
  const cv::Mat depth(camera.height, camera.width, CV_32FC1, cv::Scalar(1.5f));
  const SuperpixelImage image = SlicSuperpixels(SlicOptions()).Compute(rgb, depth, camera);
  int valid = 0;
  for (int k = 0; k < static_cast<int>(image.superpixels.size()); ++k) {
    const Superpixel& sp = image.superpixels[k];
    if (!sp.valid) continue;
    ++valid;
    double max_px = 0.0;
    for (int i = 0; i < image.width * image.height; ++i) {
      if (image.assignment[i] != k) continue;
      max_px = std::max(max_px, (Eigen::Vector2d(i % image.width, i / image.width) -
                                 sp.centre_px.cast<double>()).norm());
    }
    EXPECT_NEAR(sp.radius_m, max_px * 1.5 / 100.0, 1e-5) << "superpixel " << k;
    EXPECT_NEAR(sp.p_C.z(), 1.5f, 1e-5);
    EXPECT_NEAR(sp.mean_depth_m, 1.5f, 1e-6);
  }
  EXPECT_GT(valid, 40);
}

TEST(SlicOnSphere, SurfacePointsAndNormalsFollowTheSphere) {
  const PinholeCamera camera = SmallCamera(200, 160, 250.0);
  const Eigen::Vector3d centre(0.05, -0.03, 2.0);
  const double radius = 0.4;
  cv::Mat depth = testing::RenderPlaneDepth(camera, Eigen::Vector3d(0, 0, -1), -3.0);
  cv::Mat on_sphere;
  testing::RenderSphere(camera, centre, radius, &depth, &on_sphere);
  const cv::Mat rgb = testing::StripeTexture(camera.width, camera.height, 9, 11);
  const SuperpixelImage image = SlicSuperpixels(SlicOptions()).Compute(rgb, depth, camera);

  int checked = 0;
  double angle_sum = 0.0;
  for (int k = 0; k < static_cast<int>(image.superpixels.size()); ++k) {
    const Superpixel& sp = image.superpixels[k];
    bool all_on_sphere = sp.num_pixels > 0;
    for (int i = 0; i < image.width * image.height && all_on_sphere; ++i) {
      if (image.assignment[i] == k && !on_sphere.at<std::uint8_t>(i / image.width, i % image.width)) {
        all_on_sphere = false;
      }
    }
    if (!all_on_sphere) continue;
    SCOPED_TRACE("superpixel " + std::to_string(k));
    ASSERT_TRUE(sp.valid);
    const Eigen::Vector3d p = sp.p_C.cast<double>();
    // A plane through a cap of radius r on a sphere of radius R departs from it by at most the
    // sagitta r²/2R.
    const double sagitta = sp.radius_m * sp.radius_m / (2.0 * radius);
    EXPECT_LT(std::abs((p - centre).norm() - radius), sagitta + 2e-4);
    // The fitted normal is the average normal of the cap, which spans asin(r/R) around p_C.
    const double angle = AngleDeg(sp.n_C.cast<double>(), p - centre);
    EXPECT_LT(angle, std::asin(sp.radius_m / radius) * 180.0 / M_PI);
    angle_sum += angle;
    ++checked;
  }
  EXPECT_GT(checked, 80);
  EXPECT_LT(angle_sum / checked, 1.0);
}

TEST(SlicDepthTerm, SuperpixelsDoNotStraddleADepthStepOfEqualColour) {
  // Same texture on both sides of a step from 1.0 m to 1.5 m at x = 101 (inside a grid cell):
  // only the inverse-depth term can separate the two sides.
  const PinholeCamera camera = SmallCamera(160, 120, 150.0);
  cv::Mat depth(camera.height, camera.width, CV_32FC1, cv::Scalar(1.0f));
  depth.colRange(101, camera.width).setTo(1.5f);
  const cv::Mat rgb(camera.height, camera.width, CV_8UC3, cv::Scalar(120, 120, 120));

  auto count_straddling = [&](const SlicOptions& options) {
    const SuperpixelImage image = SlicSuperpixels(options).Compute(rgb, depth, camera);
    int straddling = 0;
    for (int k = 0; k < static_cast<int>(image.superpixels.size()); ++k) {
      bool left = false, right = false;
      for (int i = 0; i < image.width * image.height; ++i) {
        if (image.assignment[i] != k) continue;
        (i % image.width < 101 ? left : right) = true;
      }
      straddling += left && right;
    }
    return straddling;
  };
  EXPECT_EQ(count_straddling(SlicOptions()), 0);
  // Control: without an effective depth term the cells across the step stay mixed.
  SlicOptions no_depth;
  no_depth.inverse_depth_scale_per_m = 1e6f;
  EXPECT_GT(count_straddling(no_depth), 10);
}

TEST(SlicPlaneFit, OutliersAreDownWeightedAndCounted) {
  // 10 % of the pixels 0.3 m behind a fronto-parallel plane at 2 m.
  const PinholeCamera camera = SmallCamera(96, 72, 120.0);
  cv::Mat depth(camera.height, camera.width, CV_32FC1, cv::Scalar(2.0f));
  for (int y = 0; y < camera.height; ++y) {
    for (int x = 0; x < camera.width; ++x) {
      if ((x * 7 + y * 3) % 10 == 0) depth.at<float>(y, x) = 2.3f;
    }
  }
  const cv::Mat rgb(camera.height, camera.width, CV_8UC3, cv::Scalar(60, 60, 60));
  SlicOptions options;
  const SuperpixelImage image = SlicSuperpixels(options).Compute(rgb, depth, camera);
  for (const Superpixel& sp : image.superpixels) {
    ASSERT_TRUE(sp.valid);
    EXPECT_NEAR(sp.inlier_ratio, 0.9f, 0.05f);
    EXPECT_LT(AngleDeg(sp.n_C.cast<double>(), Eigen::Vector3d(0, 0, -1)), 1.0);
    EXPECT_LT(std::abs(sp.p_C.z() - 2.0f), 3e-3f);
    EXPECT_LT(std::abs(sp.mean_depth_m - 2.0f), 1e-2f);
  }
}

}  // namespace
}  // namespace reefmap
