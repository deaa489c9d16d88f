// VoxelMapper against a dense reference TSDF, and its surface extraction on a plane.

#include <cmath>
#include <map>
#include <set>
#include <tuple>

#include <gtest/gtest.h>

#include "core/baselines/plane_scene.h"
#include "reefmap/core/baselines/voxel_mapper.h"
#include "support/expect_error.h"
#include "support/fixtures.h"

namespace reefmap::testing {
namespace {

constexpr float kVoxel = 0.05f;

VoxelMapperOptions PlaneOptions() {
  VoxelMapperOptions o;
  o.voxel_size_m = kVoxel;
  o.truncation_distance_m = 3 * kVoxel;
  return o;
}

struct RefVoxel {
  double tsdf = 0.0, weight = 0.0;
  bool ambiguous = false;  // a decision (pixel rounding, truncation) within float error of its edge
};

// The obvious dense version: every voxel of a box, every frame, projected into the depth image
// with the same projective distance, truncation and weighting rules, in double precision.
std::map<std::tuple<int, int, int>, RefVoxel> ReferenceTsdf(const std::vector<Frame>& frames,
                                                            const PinholeCamera& camera,
                                                            const VoxelMapperOptions& o) {
  std::map<std::tuple<int, int, int>, RefVoxel> grid;
  for (int k = -5; k < 5; ++k) {
    for (int j = -14; j < 14; ++j) {
      for (int i = -16; i < 16; ++i) {
        RefVoxel ref;
        const Eigen::Vector3d p_W = (Eigen::Vector3d(i, j, k) + Eigen::Vector3d::Constant(0.5)) *
                                    double(o.voxel_size_m);
        for (const Frame& f : frames) {
          const Eigen::Vector3d p_C = f.T_W_C.inverse() * p_W;
          Eigen::Vector2d uv;
          if (!camera.Project(p_C, &uv) || !camera.InImage(uv)) continue;
          const auto near_half = [](double x) { return std::abs(x - std::floor(x) - 0.5) < 1e-3; };
          if (near_half(uv.x()) || near_half(uv.y())) ref.ambiguous = true;
          const int u = int(std::floor(uv.x() + 0.5)), v = int(std::floor(uv.y() + 0.5));
          const double d = f.depth_m.at<float>(v, u);
          if (!(d >= o.min_depth_m && d <= o.max_depth_m)) continue;
          const double sdf = (d - p_C.z()) * camera.RayZ1(u, v).norm();
          if (std::abs(sdf + o.truncation_distance_m) < 1e-4) ref.ambiguous = true;
          if (sdf < -o.truncation_distance_m) continue;
          const double w =
              o.weighting == TsdfWeighting::kInverseSquareDepth ? 1.0 / (d * d) : 1.0;
          const double tsdf = std::min(sdf, double(o.truncation_distance_m));
          ref.tsdf = (ref.tsdf * ref.weight + tsdf * w) / (ref.weight + w);
          ref.weight = std::min(ref.weight + w, double(o.max_weight));
        }
        grid[{i, j, k}] = ref;
      }
    }
  }
  return grid;
}

TEST(VoxelMapper, MatchesDenseReferenceTsdfForBothWeightings) {
  const PinholeCamera camera = PlaneCamera();
  std::vector<Frame> frames;
  for (int i = 0; i < 3; ++i) frames.push_back(PlaneFrame(camera, i));
  for (TsdfWeighting weighting : {TsdfWeighting::kConstant, TsdfWeighting::kInverseSquareDepth}) {
    SCOPED_TRACE(EnumName(weighting));
    VoxelMapperOptions o = PlaneOptions();
    o.weighting = weighting;
    o.max_weight = 2.5f;  // reached after three constant-weight frames: saturation is tested too
    o.allocation_pixel_stride = 1;
    VoxelMapper mapper(camera, TwoClasses(), o);
    for (const Frame& f : frames) ASSERT_TRUE(mapper.Integrate(f).status.ok());
    const auto reference = ReferenceTsdf(frames, camera, o);
    std::size_t compared = 0, near_surface = 0;
    for (const auto& [index, ref] : reference) {
      const auto [i, j, k] = index;
      const std::optional<VoxelSample> s = mapper.VoxelAt(Eigen::Vector3i(i, j, k));
      const bool near = ref.weight > 0.0 && std::abs(ref.tsdf) < 0.5 * kVoxel;
      near_surface += near ? 1 : 0;
      if (ref.ambiguous) continue;
      if (!s) {
        ASSERT_FALSE(near) << "voxel (" << i << ", " << j << ", " << k
                           << ") next to the surface was never allocated";
        continue;
      }
      ++compared;
      ASSERT_NEAR(s->weight, ref.weight, 1e-4) << "voxel (" << i << ", " << j << ", " << k << ")";
      ASSERT_NEAR(s->tsdf_m, ref.tsdf, 1e-4) << "voxel (" << i << ", " << j << ", " << k << ")";
    }
    EXPECT_GT(near_surface, 300u);  // the footprint holds about 21 × 16 voxel columns
    EXPECT_GT(compared, near_surface);
  }
}

TEST(VoxelMapper, ZeroCrossingsHaveUpwardNormalsAndAreasSummingToThePlaneArea) {
  const PinholeCamera camera = PlaneCamera();
  VoxelMapper mapper(camera, TwoClasses(), PlaneOptions());
  for (int i = 0; i < 4; ++i) ASSERT_TRUE(mapper.Integrate(PlaneFrame(camera, i)).status.ok());
  double area = 0.0;
  std::size_t inside = 0;
  for (const MapElement& e : mapper.ExportCloud().elements) {
    if (!InObservedRegion(e.p_W)) continue;
    ++inside;
    area += e.area_m2;
    EXPECT_GT(e.n_W.z(), 0.99f) << "normal " << e.n_W.transpose() << " at " << e.p_W.transpose();
    EXPECT_NEAR(e.p_W.z(), kPlaneZ, 0.1 * kVoxel);
  }
  ASSERT_GT(inside, 0u);
  EXPECT_NEAR(area, 0.6 * 0.4, 0.02 * 0.24) << inside << " points";
}

TEST(VoxelMapper, MarchingCubesMeshIsCrackFreeAcrossBlocksAndFacesTheCamera) {
  const PinholeCamera camera = PlaneCamera();
  VoxelMapper mapper(camera, TwoClasses(), PlaneOptions());
  for (int i = 0; i < 4; ++i) ASSERT_TRUE(mapper.Integrate(PlaneFrame(camera, i)).status.ok());
  const MapMesh mesh = mapper.ExportMesh();
  ASSERT_GT(mesh.triangles.size(), 100u);
  ASSERT_EQ(mesh.vertex_labels.size(), mesh.vertices_W.size());
  ASSERT_EQ(mesh.vertex_colours.size(), mesh.vertices_W.size());
  ASSERT_GT(mapper.num_blocks(), 4u);  // the observed region spans block borders at x = 0, y = 0

  std::set<std::tuple<float, float, float>> unique_positions;
  for (const Eigen::Vector3f& p : mesh.vertices_W) {
    EXPECT_NEAR(p.z(), kPlaneZ, 0.1 * kVoxel);
    unique_positions.emplace(p.x(), p.y(), p.z());
  }
  EXPECT_EQ(unique_positions.size(), mesh.vertices_W.size()) << "duplicated vertices";

  // Every interior edge belongs to exactly two triangles: no crack at block borders.
  std::map<std::pair<int, int>, int> edge_use;
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const Eigen::Vector3f n = (mesh.vertices_W[t[1]] - mesh.vertices_W[t[0]])
                                  .cross(mesh.vertices_W[t[2]] - mesh.vertices_W[t[0]]);
    EXPECT_GT(n.z(), 0.0f) << "triangle faces away from the camera";
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3];
      ++edge_use[{std::min(a, b), std::max(a, b)}];
    }
  }
  std::size_t interior_open_edges = 0, non_manifold = 0;
  for (const auto& [edge, uses] : edge_use) {
    non_manifold += uses > 2 ? 1 : 0;
    const Eigen::Vector3f mid = 0.5f * (mesh.vertices_W[edge.first] + mesh.vertices_W[edge.second]);
    if (uses == 1 && InObservedRegion(mid)) ++interior_open_edges;
  }
  EXPECT_EQ(non_manifold, 0u);
  EXPECT_EQ(interior_open_edges, 0u);

  std::size_t judged = 0, correct = 0;
  for (std::size_t i = 0; i < mesh.vertices_W.size(); ++i) {
    const float x = mesh.vertices_W[i].x();
    if (std::abs(x) < 2 * kVoxel) continue;
    ++judged;
    correct += mesh.vertex_labels[i] == (x > 0.0f ? 1 : 0) ? 1 : 0;
  }
  EXPECT_GT(double(correct) / double(judged), 0.95);
}

TEST(VoxelMapper, EveryFusionModelLabelsTheHalvesOfThePlane) {
  const PinholeCamera camera = PlaneCamera();
  for (FusionModel model : {FusionModel::kBinaryLogOdds, FusionModel::kMulticlassLogOdds,
                            FusionModel::kBayesian, FusionModel::kMajority}) {
    SCOPED_TRACE(EnumName(model));
    VoxelMapperOptions o = PlaneOptions();
    o.semantics.model = model;
    VoxelMapper mapper(camera, TwoClasses(), o);
    for (int i = 0; i < 3; ++i) ASSERT_TRUE(mapper.Integrate(PlaneFrame(camera, i)).status.ok());
    std::size_t judged = 0, correct = 0;
    for (const MapElement& e : mapper.ExportCloud().elements) {
      if (std::abs(e.p_W.x()) < 2 * kVoxel) continue;
      ++judged;
      correct += e.label == (e.p_W.x() > 0.0f ? 1 : 0) ? 1 : 0;
      ASSERT_GT(e.confidence, 0.5f);
    }
    ASSERT_GT(judged, 100u);
    EXPECT_GT(double(correct) / double(judged), 0.95) << correct << " of " << judged;
  }
}

// A plane nearly halfway between two layers of voxel centres (they lie at ±2.5 cm), as a floor
// often is: its nearest voxels are 0.46 voxel from it.
constexpr double kGrazingPlaneZ = 0.002;

// That plane seen from 0.5 m above it, looking across it at 60–85° from its normal (a floor
// seen by a walking camera), labels by half as in PlaneFrame.
Frame GrazingPlaneFrame(const PinholeCamera& camera, int i) {
  const double a = 0.32 + 0.01 * i;  // depression of the optical axis, rad (≈ 72° from the normal)
  const Eigen::Vector3d forward(std::cos(a), 0.0, -std::sin(a));
  const Eigen::Vector3d right = forward.cross(Eigen::Vector3d::UnitZ()).normalized();
  Frame f;
  f.index = std::size_t(i);
  f.T_W_C = SE3d::Identity();
  f.T_W_C.linear().col(0) = right;
  f.T_W_C.linear().col(1) = forward.cross(right);
  f.T_W_C.linear().col(2) = forward;
  f.T_W_C.translation() = Eigen::Vector3d(-1.5 + 0.02 * i, 0.01 * i, kGrazingPlaneZ + 0.5);
  f.has_pose = true;
  f.depth_m = cv::Mat(camera.height, camera.width, CV_32FC1, cv::Scalar(0.0f));
  f.labels = cv::Mat(camera.height, camera.width, CV_16UC1, cv::Scalar(0));
  for (int v = 0; v < camera.height; ++v) {
    for (int u = 0; u < camera.width; ++u) {
      const Eigen::Vector3d r_W = f.T_W_C.linear() * camera.RayZ1(u, v);
      const double t = (kGrazingPlaneZ - f.T_W_C.translation().z()) / r_W.z();
      if (!(t > 0.0)) continue;
      f.depth_m.at<float>(v, u) = float(t);
      f.labels.at<std::uint16_t>(v, u) = (f.T_W_C.translation() + t * r_W).x() >= 0.0 ? 1 : 0;
    }
  }
  return f;
}

// Every surface element of a plane seen only at grazing angles is labelled, and correctly; with
// a band of one voxel most of it stays unlabelled: its voxels lie more than one voxel of
// projective distance from the measured surface along such rays.
TEST(VoxelMapper, SurfaceSeenAtGrazingAnglesIsLabelled) {
  const PinholeCamera camera = PlaneCamera();
  const auto label_counts = [&](float band_voxels, std::size_t* judged, std::size_t* unlabelled,
                                std::size_t* correct) {
    VoxelMapperOptions o = PlaneOptions();
    o.max_depth_m = 3.0f;
    o.semantic_band_voxels = band_voxels;
    o.semantics.model = FusionModel::kMulticlassLogOdds;
    VoxelMapper mapper(camera, TwoClasses(), o);
    for (int i = 0; i < 4; ++i) {
      ASSERT_TRUE(mapper.Integrate(GrazingPlaneFrame(camera, i)).status.ok());
    }
    *judged = *unlabelled = *correct = 0;
    for (const MapElement& e : mapper.ExportCloud().elements) {
      if (std::abs(e.p_W.z() - kGrazingPlaneZ) > kVoxel || std::abs(e.p_W.x()) < 2 * kVoxel) {
        continue;
      }
      ++*judged;
      if (e.label == kUnknownClassId) {
        ++*unlabelled;
      } else {
        *correct += e.label == (e.p_W.x() > 0.0f ? 1 : 0) ? 1 : 0;
      }
    }
  };
  std::size_t judged = 0, unlabelled = 0, correct = 0;
  label_counts(0.0f, &judged, &unlabelled, &correct);
  ASSERT_GT(judged, 100u);
  EXPECT_EQ(unlabelled, 0u) << "of " << judged;
  EXPECT_GT(double(correct) / double(judged), 0.95) << correct << " of " << judged;
  label_counts(1.0f, &judged, &unlabelled, &correct);
  ASSERT_GT(judged, 100u);
  EXPECT_GT(double(unlabelled) / double(judged), 0.5) << unlabelled << " of " << judged;
}

TEST(VoxelMapper, InvalidOptionsNameTheField) {
  const PinholeCamera camera = PlaneCamera();
  const auto expect = [&](VoxelMapperOptions o, const std::string& field) {
    ExpectInputError([&] { VoxelMapper(camera, TwoClasses(), o); }, {field});
  };
  VoxelMapperOptions o = PlaneOptions();
  o.voxel_size_m = 0.0f;
  expect(o, "voxel_size_m");
  o = PlaneOptions();
  o.voxel_size_m = -0.1f;
  expect(o, "voxel_size_m");
  o = PlaneOptions();
  o.truncation_distance_m = 0.5f * kVoxel;
  expect(o, "truncation_distance_m");
  o = PlaneOptions();
  o.max_depth_m = 0.0f;
  expect(o, "max_depth_m");
  o = PlaneOptions();
  o.max_depth_m = 5000.0f;
  expect(o, "max_depth_m");
  o = PlaneOptions();
  o.allocation_pixel_stride = 0;
  expect(o, "allocation_pixel_stride");
  o = PlaneOptions();
  o.semantic_band_voxels = -1.0f;  // 0 is the truncation band; below it nothing is meant
  expect(o, "semantic_band_voxels");
  o.semantic_band_voxels = std::nanf("");
  expect(o, "semantic_band_voxels");
  o = PlaneOptions();
  o.semantics.num_classes = 3;
  ExpectInputError([&] { VoxelMapper(camera, TwoClasses(), o); },
                   {"semantics.num_classes", "3", "2 classes"});
}

TEST(VoxelMapper, LabelOutsideTheClassListIsRejectedNamingFrameAndPixel) {
  const PinholeCamera camera = PlaneCamera();
  VoxelMapper mapper(camera, TwoClasses(), PlaneOptions());
  Frame f = PlaneFrame(camera, 0);
  f.index = 5;
  f.labels.at<std::uint16_t>(3, 4) = 9;
  const IntegrateResult r = mapper.Integrate(f);
  ASSERT_FALSE(r.status.ok());
  ExpectContains(r.status.message(), "frame 5");
  ExpectContains(r.status.message(), "(4, 3)");
  ExpectContains(r.status.message(), "label id 9");
  EXPECT_EQ(mapper.num_blocks(), 0u);
}

TEST(TsdfWeighting, NamesRoundTripAndUnknownNamesAreErrors) {
  for (TsdfWeighting w : {TsdfWeighting::kConstant, TsdfWeighting::kInverseSquareDepth}) {
    TsdfWeighting parsed = TsdfWeighting::kConstant;
    ASSERT_TRUE(ParseEnum(EnumName(w), &parsed).ok());
    EXPECT_EQ(parsed, w);
  }
  TsdfWeighting parsed;
  const Status s = ParseEnum("linear", &parsed);
  ASSERT_FALSE(s.ok());
  ExpectContains(s.message(), "linear");
  ExpectContains(s.message(), "inverse_square_depth");
}

}  // namespace
}  // namespace reefmap::testing
