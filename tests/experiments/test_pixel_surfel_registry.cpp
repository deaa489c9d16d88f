// The pixel-surfel ablation in the mapper registry: YAML options bind to PixelSurfelMapperOptions,
// with the surfel pipeline's fields at the same level and no superpixels block.

#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "reefmap/experiments/mapper_registry.h"
#include "support/expect_error.h"
#include "support/fixtures.h"

namespace reefmap {
namespace {

using testing::ExpectInputError;

PinholeCamera Camera() {
  PinholeCamera camera;
  camera.width = 64;
  camera.height = 48;
  camera.fx = camera.fy = 50.0;
  camera.cx = 31.5;
  camera.cy = 23.5;
  return camera;
}

CreatedMapper Make(const std::string& options, const std::string& semantics = "{}",
                   const ClassList& classes = testing::TwoClasses()) {
  return CreateMapper("pixel_surfel", YAML::Load(options), YAML::Load(semantics),
                      {"exp.yaml", "methods[0]."}, MapperContext{Camera(), classes, 1});
}

// Two fronto-parallel planes: the left half of the view at 2 m, the right half at 8 m; every
// pixel labelled `label`.
Frame TwoPlanes(std::uint16_t label) {
  const PinholeCamera camera = Camera();
  Frame f;
  f.has_pose = true;
  f.depth_m = cv::Mat(camera.height, camera.width, CV_32FC1, cv::Scalar(2.0f));
  f.depth_m.colRange(camera.width / 2, camera.width).setTo(8.0f);
  f.rgb = cv::Mat(camera.height, camera.width, CV_8UC3, cv::Scalar(90, 120, 150));
  f.labels = cv::Mat(camera.height, camera.width, CV_16UC1, cv::Scalar(label));
  return f;
}

// What the mapper makes of one view tells the options it was given (only the public Mapper
// interface): each would change the map if it were dropped on the way.
TEST(PixelSurfelRegistry, IsListedAndBindsBlockAndPipelineOptions) {
  const auto names = MapperNames();
  EXPECT_NE(std::find(names.begin(), names.end(), "pixel_surfel"), names.end());
  const ClassList three({{0, "background", 120, 120, 120}, {1, "blue_object", 20, 40, 220},
                         {2, "sand", 200, 180, 120}});
  const CreatedMapper created =
      Make("{pixel_stride: 2, position: valid_mean, fusion: {max_depth_m: 7.5}}",
           "{model: multiclass_logodds}", three);
  Mapper& mapper = *created.mapper;
  EXPECT_EQ(mapper.Name(), "pixel_surfel");
  const IntegrateResult result = mapper.Integrate(TwoPlanes(2));
  ASSERT_TRUE(result.status.ok()) << result.status.message();
  // pixel_stride 2: one surfel per 2×2 block (the default 4 gives a quarter as many), and
  // fusion.max_depth_m 7.5: of the near half only (the default 10 m keeps the far half too).
  EXPECT_EQ(mapper.Stats().num_elements, 16u * 24u);
  const MapCloud cloud = mapper.ExportCloud();
  ASSERT_EQ(cloud.elements.size(), 16u * 24u);
  const PinholeCamera camera = Camera();
  for (const MapElement& e : cloud.elements) {
    ASSERT_NEAR(e.p_W.z(), 2.0f, 1e-4f);
    // position valid_mean: the mean of the block's pixels lies halfway between two pixel
    // centres; the default centre_pixel is one of them.
    const float u = static_cast<float>(camera.fx) * e.p_W.x() / e.p_W.z() + static_cast<float>(camera.cx);
    ASSERT_NEAR(u - std::floor(u), 0.5f, 1e-3f) << "u = " << u;
    // model multiclass_logodds: the measured class itself; the default binary_logodds model
    // tells only blue_object from the rest (background).
    ASSERT_EQ(e.label, 2) << "u = " << u;
  }
  const YAML::Node resolved = created.resolved["options"];
  EXPECT_EQ(resolved["pixel_stride"].as<int>(), 2);
  EXPECT_EQ(resolved["position"].as<std::string>(), "valid_mean");
  EXPECT_EQ(resolved["min_valid_fraction"].as<float>(), 0.5f);
  EXPECT_TRUE(resolved["pruning"].IsMap());
  EXPECT_FALSE(resolved["superpixels"]) << "superpixels are not used by the pixel-surfel mapper";
}

TEST(PixelSurfelRegistry, BadOptionsNameTheKey) {
  ExpectInputError([] { Make("{superpixels: {grid_size_px: 4}}"); },
                   {"exp.yaml", "unknown key 'methods[0].options.superpixels'"});
  ExpectInputError([] { Make("{pixel_stride: 0}"); }, {"pixel_stride", "0"});
  ExpectInputError([] { Make("{position: corner}"); },
                   {"methods[0].options.position", "unknown pixel surfel position 'corner' (valid: centre_pixel, valid_mean)"});
  ExpectInputError([] { Make("{}", "{num_classes: 5}"); }, {"semantics.num_classes is 5"});
}

}  // namespace
}  // namespace reefmap
