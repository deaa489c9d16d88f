// The pixel-surfel ablation in the mapper registry: YAML options bind to PixelSurfelMapperOptions,
// with the surfel pipeline's fields at the same level and no superpixels block.

#include <algorithm>

#include <gtest/gtest.h>

#include "reefmap/core/baselines/pixel_surfel_mapper.h"
#include "reefmap/experiments/mapper_registry.h"
#include "support/expect_error.h"
#include "support/fixtures.h"

namespace reefmap {
namespace {

using testing::ExpectInputError;

CreatedMapper Make(const std::string& options, const std::string& semantics = "{}") {
  PinholeCamera camera;
  camera.width = 64;
  camera.height = 48;
  return CreateMapper("pixel_surfel", YAML::Load(options), YAML::Load(semantics),
                      {"exp.yaml", "methods[0]."}, MapperContext{camera, testing::TwoClasses(), 1});
}

TEST(PixelSurfelRegistry, IsListedAndBindsBlockAndPipelineOptions) {
  const auto names = MapperNames();
  EXPECT_NE(std::find(names.begin(), names.end(), "pixel_surfel"), names.end());
  const CreatedMapper created =
      Make("{pixel_stride: 2, position: valid_mean, fusion: {max_depth_m: 7.5}}",
           "{model: multiclass_logodds}");
  const auto* mapper = dynamic_cast<const PixelSurfelMapper*>(created.mapper.get());
  ASSERT_NE(mapper, nullptr);
  EXPECT_EQ(mapper->Name(), "pixel_surfel");
  EXPECT_EQ(mapper->options().pixel_stride, 2);
  EXPECT_EQ(mapper->options().position, PixelSurfelPosition::kValidMean);
  EXPECT_EQ(mapper->options().surfel.fusion.max_depth_m, 7.5f);
  EXPECT_EQ(mapper->options().surfel.semantics.model, FusionModel::kMulticlassLogOdds);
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
