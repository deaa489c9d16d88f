// PixelSurfelMapper: one surfel per pixel block. The shared property suite runs it
// too (mapper_cases.h); these tests pin the block geometry.

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/baselines/plane_scene.h"
#include "reefmap/core/baselines/pixel_surfel_mapper.h"
#include "support/expect_error.h"
#include "support/fixtures.h"

namespace reefmap::testing {
namespace {

constexpr float kRadToDeg = float(180.0 / M_PI);

float AngleDeg(const Eigen::Vector3f& a, const Eigen::Vector3f& b) {
  return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0f, 1.0f)) * kRadToDeg;
}

// Camera-frame plane N·p = N·p0 seen by `camera` at the identity pose: exact depth per pixel.
Frame PlaneInCamera(const PinholeCamera& camera, const Eigen::Vector3d& n_C, double z0,
                    std::size_t index = 0) {
  Frame f;
  f.index = index;
  f.has_pose = true;
  f.depth_m = cv::Mat(camera.height, camera.width, CV_32FC1, cv::Scalar(0.0f));
  f.labels = cv::Mat(camera.height, camera.width, CV_16UC1, cv::Scalar(0));
  const Eigen::Vector3d n = n_C.normalized();
  const double d = n.dot(Eigen::Vector3d(0.0, 0.0, z0));
  for (int v = 0; v < camera.height; ++v) {
    for (int u = 0; u < camera.width; ++u) {
      const double t = d / n.dot(camera.RayZ1(u, v));  // z-depth along the ray
      if (t > 0.0) f.depth_m.at<float>(v, u) = float(t);
      f.labels.at<std::uint16_t>(v, u) = u < camera.width / 2 ? 0 : 1;
    }
  }
  return f;
}

Frame FrontoPlane(const PinholeCamera& camera, double z, std::size_t index = 0) {
  return PlaneInCamera(camera, Eigen::Vector3d(0.0, 0.0, -1.0), z, index);
}

PixelSurfelMapperOptions WithStride(int stride,
                                    PixelSurfelPosition position = PixelSurfelPosition::kCentrePixel) {
  PixelSurfelMapperOptions o;
  o.pixel_stride = stride;
  o.position = position;
  return o;
}

float FrontoRadius(const PinholeCamera& camera, int stride, float z) {
  const float focal = 0.5f * float(std::abs(camera.fx) + std::abs(camera.fy));
  return std::sqrt(2.0f) * z * float(stride) / (2.0f * focal);
}

// Reference for the assignment image: the block of every pixel, and which blocks hold a
// superpixel, in row-major block order.
void ExpectAssignmentMatchesBlocks(const SuperpixelImage& image, int stride) {
  const int blocks_x = (image.width + stride - 1) / stride;
  std::vector<int> index_of_block(std::size_t(blocks_x) * ((image.height + stride - 1) / stride), -2);
  int last_block = -1;
  for (int v = 0; v < image.height; ++v) {
    for (int u = 0; u < image.width; ++u) {
      const int block = (v / stride) * blocks_x + u / stride;
      const std::int32_t a = image.assignment[std::size_t(v) * image.width + u];
      ASSERT_GE(a, -1);
      ASSERT_LT(a, std::int32_t(image.superpixels.size()));
      if (index_of_block[block] == -2) index_of_block[block] = a;
      ASSERT_EQ(a, index_of_block[block]) << "pixel (" << u << ", " << v << ") of block " << block;
      if (a >= 0) {
        const Superpixel& sp = image.superpixels[a];
        ASSERT_LE(std::abs(sp.centre_px.x() - float(u)), 0.5f * float(stride)) << u << ", " << v;
        ASSERT_LE(std::abs(sp.centre_px.y() - float(v)), 0.5f * float(stride)) << u << ", " << v;
      }
    }
  }
  // Superpixels appear in block order, each for exactly one block.
  std::vector<int> blocks_of_index(image.superpixels.size(), 0);
  for (int block = 0; block < int(index_of_block.size()); ++block) {
    const int a = index_of_block[block];
    if (a < 0) continue;
    ++blocks_of_index[a];
    EXPECT_GT(a, last_block) << "block " << block;
    last_block = a;
  }
  for (std::size_t i = 0; i < blocks_of_index.size(); ++i) {
    EXPECT_EQ(blocks_of_index[i], 1) << "superpixel " << i;
  }
}

TEST(PixelSurfelMapper, FrontoParallelPlaneGivesSurfelsOnThePlaneWithNormalsWithinOneDegree) {
  const PinholeCamera camera = PlaneCamera();
  for (int stride : {1, 2, 3, 4, 5, 8}) {
    for (auto position : {PixelSurfelPosition::kCentrePixel, PixelSurfelPosition::kValidMean}) {
      SCOPED_TRACE("stride " + std::to_string(stride) + " " + ToString(position));
      PixelSurfelMapper mapper(camera, TwoClasses(), WithStride(stride, position));
      for (int i = 0; i < 3; ++i) {
        const IntegrateResult r = mapper.Integrate(FrontoPlane(camera, 1.25, std::size_t(i)));
        ASSERT_TRUE(r.status.ok()) << r.status.message();
      }
      const MapCloud cloud = mapper.ExportCloud();
      ASSERT_FALSE(cloud.elements.empty());
      float worst_angle = 0.0f, worst_distance = 0.0f;
      for (const MapElement& e : cloud.elements) {
        worst_angle = std::max(worst_angle, AngleDeg(e.n_W, Eigen::Vector3f(0.0f, 0.0f, -1.0f)));
        worst_distance = std::max(worst_distance, std::abs(e.p_W.z() - 1.25f));
      }
      EXPECT_LT(worst_angle, 1.0f);
      EXPECT_LT(worst_distance, 1e-5f);
      ExpectAssignmentMatchesBlocks(mapper.last_blocks(), stride);
    }
  }
}

TEST(PixelSurfelMapper, TiltedPlaneNormalsAndRadiiFollowTheViewAngle) {
  PinholeCamera camera = PlaneCamera();
  camera.fy = -50.0;  // ICL-NUIM style: negative fy and fx ≠ |fy|
  for (double tilt_deg : {0.0, 35.0, 60.0, 78.0}) {
    SCOPED_TRACE("tilt " + std::to_string(tilt_deg));
    const double tilt = tilt_deg * M_PI / 180.0;
    const Eigen::Vector3d n_true(std::sin(tilt), 0.0, -std::cos(tilt));
    const Frame frame = PlaneInCamera(camera, n_true, 1.5);
    PixelSurfelMapperOptions o = WithStride(4);
    o.min_view_cos = 0.05f;
    // At f = 60 px a pixel step of a 78° plane changes depth by ~8 %; no discontinuity here.
    o.max_depth_step_ratio = 0.5f;
    SuperpixelImage blocks;
    ExtractPixelBlocks(frame, camera, o, &blocks);
    ASSERT_GT(blocks.superpixels.size(), 50u);
    for (const Superpixel& sp : blocks.superpixels) {
      ASSERT_LT(AngleDeg(sp.n_C, n_true.cast<float>()), 1.0f) << "at " << sp.p_C.transpose();
      const float view_cos = float(std::abs(n_true.cast<float>().dot(sp.p_C)) / sp.p_C.norm());
      const float expected =
          FrontoRadius(camera, 4, sp.p_C.z()) * std::min(1.0f / view_cos, o.max_radius_view_factor);
      ASSERT_NEAR(sp.radius_m, expected, 1e-3f * expected) << "view cos " << view_cos;
      ASSERT_NEAR(sp.view_cos, view_cos, 1e-3f);
    }
  }
}

TEST(PixelSurfelMapper, RadiusIsTheBlockFootprintHalfDiagonal) {
  const PinholeCamera camera = PlaneCamera();  // f = 60 px
  for (int stride : {1, 2, 4, 8}) {
    for (float z : {0.5f, 2.0f}) {
      SuperpixelImage blocks;
      ExtractPixelBlocks(FrontoPlane(camera, z), camera, WithStride(stride), &blocks);
      ASSERT_FALSE(blocks.superpixels.empty());
      // √2·z·s/(2f), e.g. 4-px blocks at 2 m: 1.4142·2·4/120 = 9.43 cm.
      const float expected = 1.41421356f * z * float(stride) / 120.0f;
      float worst = 0.0f;
      for (const Superpixel& sp : blocks.superpixels) {
        // Off-axis blocks see the plane at a slight angle: r grows by 1/cos.
        const float view = float(sp.p_C.norm() / sp.p_C.z());
        worst = std::max(worst, std::abs(sp.radius_m - expected * view));
      }
      EXPECT_LT(worst, 1e-5f * expected * 10.0f) << "stride " << stride << " z " << z;
    }
  }
  // The centre block of an odd stride sits on the optical axis: exactly the fronto radius.
  PinholeCamera centred = camera;
  centred.cx = 32.0;
  centred.cy = 22.0;
  SuperpixelImage blocks;
  ExtractPixelBlocks(FrontoPlane(centred, 1.0), centred, WithStride(5), &blocks);
  bool found = false;
  for (const Superpixel& sp : blocks.superpixels) {
    if (std::abs(sp.p_C.x()) < 1e-6f && std::abs(sp.p_C.y()) < 1e-6f) {
      EXPECT_FLOAT_EQ(sp.radius_m, 1.41421356f * 1.0f * 5.0f / 120.0f);
      found = true;
    }
  }
  EXPECT_TRUE(found);
}

TEST(PixelSurfelMapper, FirstFrameGivesOneSurfelPerValidBlock) {
  const PinholeCamera camera = PlaneCamera();  // 64x48 → 16x12 blocks of 4 px
  Frame frame = FrontoPlane(camera, 1.0);
  // No depth in the first two block columns.
  frame.depth_m(cv::Rect(0, 0, 8, camera.height)).setTo(0.0f);
  // Block (5, 5): its centre pixel (22, 22) has no depth → rejected.
  frame.depth_m.at<float>(22, 22) = std::numeric_limits<float>::quiet_NaN();
  // Block (7, 3): 9 of 16 pixels missing → below half valid → rejected.
  frame.depth_m(cv::Rect(28, 12, 4, 2)).setTo(0.0f);
  frame.depth_m.at<float>(14, 28) = std::numeric_limits<float>::infinity();
  // Block (10, 8): 7 of 16 missing but the centre valid → kept.
  frame.depth_m(cv::Rect(40, 32, 4, 1)).setTo(0.0f);
  frame.depth_m(cv::Rect(40, 33, 3, 1)).setTo(0.0f);
  // Block (12, 2): beyond fusion.max_depth_m (10 m) counts as missing → rejected.
  frame.depth_m(cv::Rect(48, 8, 4, 4)).setTo(12.0f);

  // Reference: centre pixel valid and at least half the block valid.
  std::size_t expected = 0;
  for (int by = 0; by < 12; ++by) {
    for (int bx = 0; bx < 16; ++bx) {
      int valid = 0;
      for (int v = 4 * by; v < 4 * by + 4; ++v) {
        for (int u = 4 * bx; u < 4 * bx + 4; ++u) {
          const float z = frame.depth_m.at<float>(v, u);
          valid += IsValidDepth(z) && z <= 10.0f;
        }
      }
      const float zc = frame.depth_m.at<float>(4 * by + 2, 4 * bx + 2);
      expected += IsValidDepth(zc) && zc <= 10.0f && valid >= 8;
    }
  }
  EXPECT_EQ(expected, 192u - 24u - 3u);

  PixelSurfelMapper mapper(camera, TwoClasses(), WithStride(4));
  const IntegrateResult r = mapper.Integrate(frame);
  ASSERT_TRUE(r.status.ok()) << r.status.message();
  EXPECT_EQ(mapper.last_blocks().superpixels.size(), expected);
  EXPECT_EQ(mapper.Stats().num_elements, expected);
  ExpectAssignmentMatchesBlocks(mapper.last_blocks(), 4);
  // Pixels of rejected blocks are unassigned.
  EXPECT_EQ(mapper.last_blocks().assignment[std::size_t(22) * 64 + 21], -1);
  EXPECT_EQ(mapper.last_blocks().assignment[std::size_t(5) * 64 + 3], -1);
  EXPECT_GE(mapper.last_blocks().assignment[std::size_t(33) * 64 + 41], 0);
}

TEST(PixelSurfelMapper, DepthStepInsideABlockRejectsItAndBlocksBesideItStayFlat) {
  const PinholeCamera camera = PlaneCamera();
  Frame frame = FrontoPlane(camera, 1.0);
  frame.depth_m(cv::Rect(34, 0, 30, camera.height)).setTo(1.5f);  // step inside block column 8
  SuperpixelImage blocks;
  ExtractPixelBlocks(frame, camera, WithStride(4), &blocks);
  EXPECT_EQ(blocks.superpixels.size(), 192u - 12u);
  for (int v = 0; v < camera.height; ++v) {
    EXPECT_EQ(blocks.assignment[std::size_t(v) * 64 + 33], -1) << v;
  }
  for (const Superpixel& sp : blocks.superpixels) {
    EXPECT_LT(AngleDeg(sp.n_C, Eigen::Vector3f(0.0f, 0.0f, -1.0f)), 1.0f) << sp.p_C.transpose();
  }

  // A step on a block border: no block straddles it, but the right normal neighbour of block
  // column 8 (centre u = 34, neighbour u = 36) lies across it and is replaced by the centre.
  frame = FrontoPlane(camera, 1.0);
  frame.depth_m(cv::Rect(36, 0, 28, camera.height)).setTo(1.5f);
  ExtractPixelBlocks(frame, camera, WithStride(4), &blocks);
  EXPECT_EQ(blocks.superpixels.size(), 192u);
  for (const Superpixel& sp : blocks.superpixels) {
    EXPECT_LT(AngleDeg(sp.n_C, Eigen::Vector3f(0.0f, 0.0f, -1.0f)), 1.0f) << sp.p_C.transpose();
    EXPECT_FLOAT_EQ(sp.p_C.z(), sp.centre_px.x() < 36.0f ? 1.0f : 1.5f);
  }
}

TEST(PixelSurfelMapper, SameViewFusedNTimesKeepsTheCountAndCountsN) {
  const PinholeCamera camera = PlaneCamera();
  for (auto position : {PixelSurfelPosition::kCentrePixel, PixelSurfelPosition::kValidMean}) {
    SCOPED_TRACE(ToString(position));
    PixelSurfelMapper mapper(camera, TwoClasses(), WithStride(4, position));
    const Frame frame = PlaneFrame(camera, 1);  // a posed frame of the shared plane scene
    const int n = 8;
    std::size_t first = 0;
    for (int i = 0; i < n; ++i) {
      Frame f = frame;
      f.index = std::size_t(i);
      ASSERT_TRUE(mapper.Integrate(f).status.ok());
      if (i == 0) first = mapper.Stats().num_elements;
      EXPECT_EQ(mapper.Stats().num_elements, first) << "frame " << i;
    }
    EXPECT_EQ(first, 192u);
    mapper.surfel_mapper().surfel_map().ForEachLive([&](SurfelSlot slot, const Surfel& s) {
      EXPECT_EQ(s.count, std::uint32_t(n)) << "slot " << slot;
    });
  }
}

TEST(PixelSurfelMapper, BlockLabelsComeFromTheBlockPixels) {
  const PinholeCamera camera = PlaneCamera();
  PixelSurfelMapper mapper(camera, TwoClasses(), WithStride(8));
  Frame frame = FrontoPlane(camera, 1.0);  // class 0 for u < 32, class 1 from u = 32
  // Block column 1 (u 8..15): 56 of 64 pixels class 1 → label 1, although its centre pixel
  // (u = 12) is class 0.
  frame.labels(cv::Rect(8, 0, 4, camera.height)).setTo(1);
  frame.labels(cv::Rect(13, 0, 3, camera.height)).setTo(1);
  ASSERT_TRUE(mapper.Integrate(frame).status.ok());
  const float f = 60.0f;
  for (const MapElement& e : mapper.ExportCloud().elements) {
    const float u = f * e.p_W.x() / e.p_W.z() + 31.5f;
    const int column = int(u) / 8;
    const std::uint16_t expected = column == 1 || u >= 32.0f ? 1 : 0;
    EXPECT_EQ(e.label, expected) << "block column " << column;
  }
}

TEST(PixelSurfelMapper, StagesAreTheSurfelMappersAndNameTheBlockStageSuperpixels) {
  const PinholeCamera camera = PlaneCamera();
  PixelSurfelMapper pixel(camera, TwoClasses(), WithStride(4));
  SurfelMapperOptions so;
  so.superpixels.grid_size_px = 4;
  SurfelMapper surfel(camera, TwoClasses(), so);
  const IntegrateResult a = pixel.Integrate(PlaneFrame(camera, 0));
  const IntegrateResult b = surfel.Integrate(PlaneFrame(camera, 0));
  ASSERT_EQ(a.timings.stages_ms.size(), b.timings.stages_ms.size());
  for (std::size_t i = 0; i < a.timings.stages_ms.size(); ++i) {
    EXPECT_EQ(a.timings.stages_ms[i].first, b.timings.stages_ms[i].first);
  }
  EXPECT_EQ(pixel.Name(), "pixel_surfel");
}

TEST(PixelSurfelMapper, InvalidOptionsNameTheField) {
  const PinholeCamera camera = PlaneCamera();
  auto make = [&](const PixelSurfelMapperOptions& o) { PixelSurfelMapper m(camera, TwoClasses(), o); };
  PixelSurfelMapperOptions o;
  o.pixel_stride = 0;
  ExpectInputError([&] { make(o); }, {"pixel surfel mapper options", "pixel_stride", "0"});
  o = {};
  o.min_valid_fraction = 1.5f;
  ExpectInputError([&] { make(o); }, {"min_valid_fraction"});
  o = {};
  o.max_depth_step_ratio = 0.0f;
  ExpectInputError([&] { make(o); }, {"max_depth_step_ratio"});
  o = {};
  o.max_radius_view_factor = 0.5f;
  ExpectInputError([&] { make(o); }, {"max_radius_view_factor"});
  o = {};
  o.surfel.fusion.max_depth_m = -1.0f;
  ExpectInputError([&] { make(o); }, {"fusion."});
  EXPECT_EQ(ParsePixelSurfelPosition("valid_mean"), PixelSurfelPosition::kValidMean);
  EXPECT_EQ(ParsePixelSurfelPosition(ToString(PixelSurfelPosition::kCentrePixel)),
            PixelSurfelPosition::kCentrePixel);
  EXPECT_FALSE(ParsePixelSurfelPosition("centre").has_value());
}

}  // namespace
}  // namespace reefmap::testing
