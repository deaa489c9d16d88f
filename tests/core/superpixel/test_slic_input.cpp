// Bad input, options validation, coverage of odd image sizes and thread-count independence.

#include <gtest/gtest.h>

#include <limits>
#include <numeric>
#include <utility>

#include "reefmap/core/status.h"
#include "reefmap/core/superpixel/slic.h"
#include "reefmap/core/superpixel/slic_options.h"
#include "reefmap/core/superpixel/internal/slic_steps.h"
#include "synthetic_views.h"

namespace reefmap {
namespace {

using testing::SmallCamera;

std::string ComputeError(const cv::Mat& rgb, const cv::Mat& depth, const PinholeCamera& camera) {
  try {
    SlicSuperpixels(SlicOptions()).Compute(rgb, depth, camera);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(SlicInput, WrongImageSizesAndTypesAreClearErrors) {
  const PinholeCamera camera = SmallCamera(160, 120);
  const cv::Mat rgb(120, 160, CV_8UC3, cv::Scalar(1, 2, 3));
  const cv::Mat depth(120, 160, CV_32FC1, cv::Scalar(1.0f));
  const std::string small_rgb = ComputeError(cv::Mat(80, 100, CV_8UC3), depth, camera);
  EXPECT_NE(small_rgb.find("rgb"), std::string::npos) << small_rgb;
  EXPECT_NE(small_rgb.find("100x80"), std::string::npos) << small_rgb;
  EXPECT_NE(small_rgb.find("160x120"), std::string::npos) << small_rgb;
  const std::string small_depth = ComputeError(rgb, cv::Mat(120, 161, CV_32FC1), camera);
  EXPECT_NE(small_depth.find("depth_m"), std::string::npos) << small_depth;
  EXPECT_NE(small_depth.find("161x120"), std::string::npos) << small_depth;
  const std::string wrong_type = ComputeError(rgb, cv::Mat(120, 160, CV_16UC1), camera);
  EXPECT_NE(wrong_type.find("CV_32FC1"), std::string::npos) << wrong_type;
  EXPECT_NE(wrong_type.find("CV_16UC1"), std::string::npos) << wrong_type;
  const std::string empty = ComputeError(cv::Mat(), depth, camera);
  EXPECT_NE(empty.find("rgb image is empty"), std::string::npos) << empty;
  PinholeCamera bad_camera = camera;
  bad_camera.fx = 0.0;
  const std::string camera_error = ComputeError(rgb, depth, bad_camera);
  EXPECT_NE(camera_error.find("camera.fx"), std::string::npos) << camera_error;
}

TEST(SlicInput, InvalidOptionsNameTheField) {
  struct Case {
    void (*mutate)(SlicOptions*);
    const char* field;
  };
  const Case cases[] = {
      {[](SlicOptions* o) { o->grid_size_px = 1; }, "grid_size_px"},
      {[](SlicOptions* o) { o->num_iterations = 0; }, "num_iterations"},
      {[](SlicOptions* o) { o->spatial_scale_grid = 0.0f; }, "spatial_scale_grid"},
      {[](SlicOptions* o) { o->intensity_scale = -1.0f; }, "intensity_scale"},
      {[](SlicOptions* o) {
         o->inverse_depth_scale_per_m = std::numeric_limits<float>::quiet_NaN();
       },
       "inverse_depth_scale_per_m"},
      {[](SlicOptions* o) { o->min_depth_m = 0.0f; }, "min_depth_m"},
      {[](SlicOptions* o) { o->max_depth_m = 0.05f; }, "max_depth_m"},
      {[](SlicOptions* o) { o->depth_huber_m = 0.0f; }, "depth_huber_m"},
      {[](SlicOptions* o) { o->robust_iterations = -1; }, "robust_iterations"},
      {[](SlicOptions* o) { o->plane_inlier_base_m = 0.0f; }, "plane_inlier_base_m"},
      {[](SlicOptions* o) { o->plane_inlier_quadratic_per_m = -0.1f; },
       "plane_inlier_quadratic_per_m"},
      {[](SlicOptions* o) { o->min_valid_depth_pixels = 2; }, "min_valid_depth_pixels"},
      {[](SlicOptions* o) { o->min_inlier_ratio = 1.5f; }, "min_inlier_ratio"},
      {[](SlicOptions* o) { o->min_view_cos = 0.0f; }, "min_view_cos"},
      {[](SlicOptions* o) { o->num_threads = -2; }, "num_threads"},
  };
  EXPECT_TRUE(SlicOptions().Validate().ok());
  for (const Case& c : cases) {
    SlicOptions options;
    c.mutate(&options);
    const Status status = options.Validate();
    ASSERT_FALSE(status.ok()) << c.field;
    EXPECT_EQ(status.message().rfind(c.field, 0), 0u) << status.message();
    try {
      SlicSuperpixels slic(options);
      ADD_FAILURE() << "constructor accepted invalid " << c.field;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(std::string("SlicOptions.") + c.field),
                std::string::npos)
          << e.what();
    }
  }
}

TEST(SlicInput, MissingDepthGivesNoValidSuperpixelsAndCrashesNothing) {
  const PinholeCamera camera = SmallCamera(96, 72, 100.0);
  const cv::Mat rgb = testing::RandomTexture(camera.width, camera.height, 4);
  cv::Mat depth =
      testing::RenderPlaneDepth(camera, Eigen::Vector3d(0.1, 0.2, -1).normalized(), -1.2);
  // Left half: zero, negative, NaN, +inf and −inf in bands; right half valid.
  const float bad[] = {0.0f, -1.0f, std::numeric_limits<float>::quiet_NaN(),
                       std::numeric_limits<float>::infinity(),
                       -std::numeric_limits<float>::infinity()};
  for (int y = 0; y < camera.height; ++y) {
    for (int x = 0; x < 40; ++x) depth.at<float>(y, x) = bad[(y / 5) % 5];
  }
  // Beyond max_depth_m counts as missing too.
  depth(cv::Rect(40, 0, 8, camera.height)).setTo(50.0f);
  const SuperpixelImage image = SlicSuperpixels(SlicOptions()).Compute(rgb, depth, camera);
  std::vector<int> valid_depth_members(image.superpixels.size(), 0);
  for (int i = 0; i < image.width * image.height; ++i) {
    ASSERT_GE(image.assignment[i], 0);
    ASSERT_LT(image.assignment[i], static_cast<int>(image.superpixels.size()));
    if (i % image.width >= 48) ++valid_depth_members[image.assignment[i]];
  }
  int valid = 0;
  for (std::size_t k = 0; k < image.superpixels.size(); ++k) {
    const Superpixel& sp = image.superpixels[k];
    EXPECT_EQ(static_cast<int>(sp.num_valid_depth), valid_depth_members[k]) << "superpixel " << k;
    if (valid_depth_members[k] == 0) {
      EXPECT_FALSE(sp.valid) << "superpixel " << k << " has no valid depth";
      EXPECT_EQ(sp.mean_depth_m, 0.0f);
    }
    if (!sp.valid) continue;
    ++valid;
    EXPECT_GE(static_cast<int>(sp.num_valid_depth), SlicOptions().min_valid_depth_pixels);
    EXPECT_TRUE(sp.p_C.allFinite() && sp.n_C.allFinite() && std::isfinite(sp.radius_m));
    EXPECT_GT(sp.p_C.z(), 0.5f);
  }
  EXPECT_GT(valid, 40);  // the valid right half still yields superpixels
}

TEST(SlicInput, AllInvalidDepthAssignsEveryPixelButNoSuperpixelIsValid) {
  const PinholeCamera camera = SmallCamera(64, 48);
  const cv::Mat rgb = testing::StripeTexture(camera.width, camera.height, 6, 2);
  const cv::Mat depth(camera.height, camera.width, CV_32FC1,
                      cv::Scalar(std::numeric_limits<float>::quiet_NaN()));
  const SuperpixelImage image = SlicSuperpixels(SlicOptions()).Compute(rgb, depth, camera);
  std::uint32_t pixels = 0;
  for (const Superpixel& sp : image.superpixels) {
    EXPECT_FALSE(sp.valid);
    EXPECT_EQ(sp.num_valid_depth, 0u);
    pixels += sp.num_pixels;
  }
  EXPECT_EQ(pixels, static_cast<std::uint32_t>(camera.width * camera.height));
}

TEST(SlicInput, OddImageSizesAssignEveryPixelInsideItsSeedWindow) {
  for (const int s : {8, 5, 3}) {
    const PinholeCamera camera = SmallCamera(37, 29);
    SlicOptions options;
    options.grid_size_px = s;
    const cv::Mat rgb = testing::RandomTexture(camera.width, camera.height, s);
    const cv::Mat depth = testing::RenderPlaneDepth(camera, Eigen::Vector3d(0, 0, -1), -2.0);
    const SuperpixelImage image = SlicSuperpixels(options).Compute(rgb, depth, camera);
    const int cells_x = (37 + s - 1) / s, cells_y = (29 + s - 1) / s;
    ASSERT_EQ(static_cast<int>(image.superpixels.size()), cells_x * cells_y);
    for (int i = 0; i < 37 * 29; ++i) {
      const int k = image.assignment[i];
      ASSERT_GE(k, 0);
      ASSERT_LT(k, cells_x * cells_y);
      const double centre_x = 0.5 * ((k % cells_x) * s + std::min((k % cells_x + 1) * s, 37) - 1);
      const double centre_y = 0.5 * ((k / cells_x) * s + std::min((k / cells_x + 1) * s, 29) - 1);
      EXPECT_LT(std::abs(i % 37 - centre_x), s) << "S=" << s << " pixel " << i;
      EXPECT_LT(std::abs(i / 37 - centre_y), s) << "S=" << s << " pixel " << i;
    }
  }
}

void ExpectSameSuperpixels(const SuperpixelImage& a, const SuperpixelImage& b) {
  ASSERT_EQ(a.assignment, b.assignment);
  ASSERT_EQ(a.superpixels.size(), b.superpixels.size());
  for (std::size_t k = 0; k < a.superpixels.size(); ++k) {
    const Superpixel& x = a.superpixels[k];
    const Superpixel& y = b.superpixels[k];
    SCOPED_TRACE("superpixel " + std::to_string(k));
    // Bitwise equality: every stage is deterministic whatever the thread count.
    EXPECT_EQ(x.centre_px, y.centre_px);
    EXPECT_EQ(x.mean_intensity, y.mean_intensity);
    EXPECT_EQ(x.mean_depth_m, y.mean_depth_m);
    EXPECT_EQ(x.p_C, y.p_C);
    EXPECT_EQ(x.n_C, y.n_C);
    EXPECT_EQ(x.view_cos, y.view_cos);
    EXPECT_EQ(x.radius_m, y.radius_m);
    EXPECT_EQ(x.inlier_ratio, y.inlier_ratio);
    EXPECT_EQ(x.num_pixels, y.num_pixels);
    EXPECT_EQ(x.num_valid_depth, y.num_valid_depth);
    EXPECT_EQ(x.r, y.r);
    EXPECT_EQ(x.g, y.g);
    EXPECT_EQ(x.b, y.b);
    EXPECT_EQ(x.valid, y.valid);
  }
}

TEST(SlicThreads, MultiThreadedEqualsSingleThreaded) {
  const PinholeCamera camera = SmallCamera(200, 150, 180.0);
  const cv::Mat rgb = testing::RandomTexture(camera.width, camera.height, 21);
  cv::Mat depth =
      testing::RenderPlaneDepth(camera, Eigen::Vector3d(0.3, 0.1, -1).normalized(), -1.8);
  cv::Mat on_sphere;
  testing::RenderSphere(camera, Eigen::Vector3d(0.1, 0.0, 1.5), 0.3, &depth, &on_sphere);
  testing::AddDepthNoise(&depth, 0.004, 0.03, 0.5, 22);
  depth(cv::Rect(10, 10, 30, 20)).setTo(0.0f);
  SlicOptions options;
  options.num_threads = 1;
  const SuperpixelImage single = SlicSuperpixels(options).Compute(rgb, depth, camera);
  for (const int threads : {2, 3, 0}) {
    options.num_threads = threads;
    SCOPED_TRACE("threads " + std::to_string(threads));
    ExpectSameSuperpixels(single, SlicSuperpixels(options).Compute(rgb, depth, camera));
  }
}

// A view that exercises every branch of the kernels: random colours, a tilted plane and a sphere
// with noise and gross outliers, a hole and stray NaN / inf depth.
struct MixedView {
  PinholeCamera camera;
  cv::Mat rgb, depth;
};

MixedView MakeMixedView(int width, int height, std::uint64_t seed) {
  MixedView v;
  v.camera = SmallCamera(width, height, 0.9 * width);
  v.rgb = testing::RandomTexture(width, height, seed);
  v.depth = testing::RenderPlaneDepth(v.camera, Eigen::Vector3d(0.3, 0.1, -1).normalized(), -1.8);
  cv::Mat on_sphere;
  testing::RenderSphere(v.camera, Eigen::Vector3d(0.1, 0.0, 1.5), 0.3, &v.depth, &on_sphere);
  testing::AddDepthNoise(&v.depth, 0.004, 0.03, 0.5, seed + 1);
  v.depth(cv::Rect(width / 8, height / 6, width / 5, height / 4)).setTo(0.0f);
  v.depth.at<float>(1, 2) = std::numeric_limits<float>::quiet_NaN();
  v.depth.at<float>(height - 1, width - 1) = std::numeric_limits<float>::infinity();
  return v;
}

TEST(SlicSimd, BaselineAndAvx2KernelsGiveBitIdenticalResults) {
  // On a CPU without AVX2 both runs take the baseline and the test only checks determinism.
  for (const int s : {8, 5, 3}) {
    for (const auto& size : {std::pair<int, int>{200, 150}, std::pair<int, int>{77, 53}}) {
      SCOPED_TRACE("S=" + std::to_string(s) + ", " + std::to_string(size.first) + "x" +
                   std::to_string(size.second));
      const MixedView v = MakeMixedView(size.first, size.second, 31 + s);
      SlicOptions options;
      options.grid_size_px = s;
      options.num_threads = 1;
      options.use_avx2 = false;
      const SuperpixelImage baseline = SlicSuperpixels(options).Compute(v.rgb, v.depth, v.camera);
      options.use_avx2 = true;
      ExpectSameSuperpixels(baseline, SlicSuperpixels(options).Compute(v.rgb, v.depth, v.camera));
    }
  }
}

TEST(SlicInput, ComputeIntoAReusedResultEqualsAFreshOne) {
  const MixedView big = MakeMixedView(200, 150, 5);
  const MixedView small = MakeMixedView(64, 48, 6);
  SlicOptions options;
  const SlicSuperpixels slic(options);
  SuperpixelImage reused;
  // Alternating sizes leaves stale, larger buffers behind; each result must still be exact.
  for (const MixedView* v : {&big, &small, &big, &small}) {
    slic.Compute(v->rgb, v->depth, v->camera, &reused);
    EXPECT_EQ(reused.width, v->camera.width);
    EXPECT_EQ(reused.height, v->camera.height);
    ExpectSameSuperpixels(SlicSuperpixels(options).Compute(v->rgb, v->depth, v->camera), reused);
  }
  // Bad input throws and leaves the previous result alone.
  const SuperpixelImage before = reused;
  EXPECT_THROW(slic.Compute(big.rgb, small.depth, big.camera, &reused), InputError);
  ExpectSameSuperpixels(before, reused);
}

TEST(SlicInput, NonContiguousImagesGiveTheSameResultAsContiguousCopies) {
  const PinholeCamera camera = SmallCamera(64, 48);
  const cv::Mat rgb_big = testing::RandomTexture(80, 60, 9);
  cv::Mat depth_big(60, 80, CV_32FC1);
  cv::RNG rng(17);
  rng.fill(depth_big, cv::RNG::UNIFORM, 0.5, 3.0);
  const cv::Rect roi(5, 7, 64, 48);
  const SlicSuperpixels slic{SlicOptions()};
  ExpectSameSuperpixels(slic.Compute(rgb_big(roi), depth_big(roi), camera),
                        slic.Compute(rgb_big(roi).clone(), depth_big(roi).clone(), camera));
}

}  // namespace
}  // namespace reefmap
