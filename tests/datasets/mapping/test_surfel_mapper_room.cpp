// End-to-end accuracy: the surfel mapper on a rendered indoor room with ground-truth poses and
// noiseless depth (the target: mean surfel-to-mesh distance under 1 cm).

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "reefmap/core/mapping/surfel_mapper.h"
#include "reefmap/datasets/render/renderer.h"
#include "reefmap/datasets/scenes/indoor_room.h"
#include "support/fixtures.h"

namespace reefmap {
namespace {

// Closest point on triangle abc to p (Ericson, Real-Time Collision Detection §5.1.5): the plain
// reference used to measure map accuracy.
Eigen::Vector3d ClosestPointOnTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                       const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + ab * (d1 / (d1 - d3));
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + ac * (d2 / (d2 - d6));
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
  }
  const double denom = 1.0 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

double DistanceToMesh(const Eigen::Vector3d& p, const TriangleMesh& mesh,
                      const std::vector<Eigen::AlignedBox3d>& boxes) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    if (boxes[t].exteriorDistance(p) >= best) continue;
    const Eigen::Vector3i& tri = mesh.triangles[t];
    const Eigen::Vector3d q = ClosestPointOnTriangle(p, mesh.vertices[tri[0]].cast<double>(),
                                                     mesh.vertices[tri[1]].cast<double>(),
                                                     mesh.vertices[tri[2]].cast<double>());
    best = std::min(best, (p - q).norm());
  }
  return best;
}

TEST(SurfelMapperRoom, MeanSurfelToMeshDistanceIsUnderOneCentimetre) {
  const Scene scene = BuildIndoorRoom(IndoorRoomOptions(), 5);
  RenderOptions render_options;
  render_options.render_normals = false;
  render_options.render_instances = false;
  render_options.num_threads = 1;
  Renderer renderer(scene.mesh, render_options);
  const PinholeCamera camera = testing::HalfKinectCamera();

  SurfelMapperOptions options;
  options.superpixels.num_threads = 1;
  SurfelMapper mapper(camera, scene.classes, options);
  // Standing near the room centre at 1.4 m, turning a quarter turn while looking 25° down.
  const int num_frames = 16;
  for (int i = 0; i < num_frames; ++i) {
    const double yaw = 0.5 * M_PI * i / (num_frames - 1);
    // Camera frame: z forward, x right, y down; world z up.
    const Eigen::Matrix3d R_W_C =
        (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
         Eigen::AngleAxisd(-M_PI / 2 - 25.0 * M_PI / 180, Eigen::Vector3d::UnitX()))
            .toRotationMatrix();
    const SE3d T_W_C = MakeSE3(R_W_C, Eigen::Vector3d(0.3, -0.2, 1.4));
    const RenderedFrame rendered = renderer.Render(camera, T_W_C);
    Frame frame;
    frame.index = i;
    frame.rgb = rendered.rgb;
    frame.depth_m = rendered.depth_m;
    frame.T_W_C = T_W_C;
    frame.has_pose = true;
    const IntegrateResult r = mapper.Integrate(frame);
    ASSERT_TRUE(r.status.ok()) << r.status.message();
  }
  mapper.Finish();
  const MapCloud cloud = mapper.ExportCloud();
  ASSERT_GT(cloud.elements.size(), 500u);

  std::vector<Eigen::AlignedBox3d> boxes;
  for (const Eigen::Vector3i& tri : scene.mesh.triangles) {
    Eigen::AlignedBox3d box;
    for (int k = 0; k < 3; ++k) box.extend(scene.mesh.vertices[tri[k]].cast<double>());
    boxes.push_back(box);
  }
  double sum = 0.0;
  for (const MapElement& e : cloud.elements)
    sum += DistanceToMesh(e.p_W.cast<double>(), scene.mesh, boxes);
  const double mean_m = sum / cloud.elements.size();
  EXPECT_LT(mean_m, 0.01) << cloud.elements.size() << " surfels";
  RecordProperty("mean_surfel_to_mesh_mm", std::to_string(mean_m * 1000.0));
}

}  // namespace
}  // namespace reefmap
