// The surfel mapper keeps a reef survey's rarely-seen surface: one pass of a downward camera over
// a rendered coral patch (noiseless depth, ground-truth poses), where most of the seabed enters
// only a few frames and coral re-segments differently from view to view. Completeness is measured
// here against the surface points the frames saw (every 4th pixel of each rendered depth image,
// back-projected): a point counts when a surfel disc lies within 2 cm of it.

#include <cmath>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include <gtest/gtest.h>

#include "reefmap/core/mapping/surfel_mapper.h"
#include "reefmap/datasets/render/renderer.h"
#include "reefmap/datasets/scenes/coral_reef.h"
#include "support/fixtures.h"

namespace reefmap {
namespace {

constexpr double kThresholdM = 0.02;
constexpr double kCellM = 0.3;  // hash cell, larger than any surfel radius plus the threshold

std::int64_t CellKey(int x, int y, int z) {
  return (static_cast<std::int64_t>(x) * 73856093) ^ (static_cast<std::int64_t>(y) * 19349663) ^
         (static_cast<std::int64_t>(z) * 83492791);
}

struct Survey {
  PinholeCamera camera;
  std::vector<Frame> frames;
  std::vector<Eigen::Vector3d> seen_W;  // back-projected ground-truth depth
  ClassList classes;
};

Survey RenderSurvey() {
  CoralReefOptions reef;
  reef.size_x_m = 6.0;
  reef.size_y_m = 14.0;
  reef.relief_amplitude_m = 0.5;
  reef.relief_wavelength_m = 4.0;
  reef.drop_height_m = 1.0;
  reef.drop_meander_m = 1.0;
  reef.branching_colonies = 6;
  reef.mound_colonies = 6;
  reef.table_colonies = 2;
  const Scene scene = BuildCoralReef(reef, 4);
  RenderOptions render_options;
  render_options.render_normals = false;
  render_options.render_instances = false;
  render_options.num_threads = 1;
  Renderer renderer(scene.mesh, render_options);

  Survey survey;
  survey.classes = scene.classes;
  survey.camera = testing::HalfKinectCamera();
  const PinholeCamera& camera = survey.camera;
  // Looking straight down (camera z = −world z) from 3.5 m, moving along world y (the image's
  // short side, 2.7 m of seabed at 3 m range) in 0.9 m steps: each patch enters 2–3 frames.
  const Eigen::Matrix3d R_W_C = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const int num_frames = 12;
  for (int i = 0; i < num_frames; ++i) {
    const SE3d T_W_C = MakeSE3(R_W_C, Eigen::Vector3d(0.0, -4.95 + 0.9 * i, 3.5));
    const RenderedFrame rendered = renderer.Render(camera, T_W_C);
    Frame frame;
    frame.index = i;
    frame.rgb = rendered.rgb;
    frame.depth_m = rendered.depth_m;
    frame.T_W_C = T_W_C;
    frame.has_pose = true;
    for (int v = 0; v < camera.height; v += 4) {
      for (int u = 0; u < camera.width; u += 4) {
        const float z = rendered.depth_m.at<float>(v, u);
        if (!(z > 0.1f && z < 10.0f)) continue;
        survey.seen_W.push_back(T_W_C * (camera.RayZ1(u, v) * static_cast<double>(z)));
      }
    }
    survey.frames.push_back(std::move(frame));
  }
  return survey;
}

// Fraction of the seen points within kThresholdM of some surfel disc (the disc's plane within the
// threshold, the foot point within radius + threshold of its centre).
double Completeness(const Survey& survey, const SurfelPruningOptions& pruning) {
  SurfelMapperOptions options;
  options.superpixels.num_threads = 1;
  options.pruning = pruning;
  SurfelMapper mapper(survey.camera, survey.classes, options);
  for (const Frame& frame : survey.frames) {
    const IntegrateResult r = mapper.Integrate(frame);
    EXPECT_TRUE(r.status.ok()) << r.status.message();
  }
  mapper.Finish();
  const MapCloud cloud = mapper.ExportCloud();
  std::unordered_map<std::int64_t, std::vector<std::size_t>> grid;
  for (std::size_t i = 0; i < cloud.elements.size(); ++i) {
    const Eigen::Vector3d p = cloud.elements[i].p_W.cast<double>() / kCellM;
    grid[CellKey(static_cast<int>(std::floor(p.x())), static_cast<int>(std::floor(p.y())),
                 static_cast<int>(std::floor(p.z())))]
        .push_back(i);
  }
  std::size_t covered = 0;
  for (const Eigen::Vector3d& q : survey.seen_W) {
    const Eigen::Vector3d c = q / kCellM;
    const int cx = static_cast<int>(std::floor(c.x())), cy = static_cast<int>(std::floor(c.y())),
              cz = static_cast<int>(std::floor(c.z()));
    bool hit = false;
    for (int dx = -1; dx <= 1 && !hit; ++dx) {
      for (int dy = -1; dy <= 1 && !hit; ++dy) {
        for (int dz = -1; dz <= 1 && !hit; ++dz) {
          const auto it = grid.find(CellKey(cx + dx, cy + dy, cz + dz));
          if (it == grid.end()) continue;
          for (std::size_t i : it->second) {
            const MapElement& e = cloud.elements[i];
            const Eigen::Vector3d d = q - e.p_W.cast<double>();
            const Eigen::Vector3d n = e.n_W.cast<double>().normalized();
            const double along = n.dot(d);
            const double across = (d - along * n).norm();
            if (std::abs(along) <= kThresholdM && across <= e.radius_m + kThresholdM) {
              hit = true;
              break;
            }
          }
        }
      }
    }
    covered += hit ? 1 : 0;
  }
  return static_cast<double>(covered) / static_cast<double>(survey.seen_W.size());
}

TEST(SurfelMapperReef, DefaultPruningKeepsTheRarelySeenSurface) {
  const Survey survey = RenderSurvey();
  ASSERT_GT(survey.seen_W.size(), 40000u);
  const double with_default = Completeness(survey, SurfelPruningOptions());
  const double with_wang = Completeness(survey, SurfelPruningOptions::Wang2019());
  RecordProperty("completeness_default", std::to_string(with_default));
  RecordProperty("completeness_wang2019", std::to_string(with_wang));
  EXPECT_GE(with_default, 0.9) << "Wang et al.'s rule gives " << with_wang;
  EXPECT_GE(with_default - with_wang, 0.1)
      << "the survey no longer separates the rules: default " << with_default << ", Wang et al. "
      << with_wang;
}

}  // namespace
}  // namespace reefmap
