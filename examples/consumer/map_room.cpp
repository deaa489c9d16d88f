// The library API without the CLI: a generated indoor room is rendered along a scripted orbit, the
// frames are mapped by the surfel mapper, and the map is written as PLY and read back.
//   map_room <out.ply>
// Prints the number of surfels; exits non-zero when a frame is rejected, the map is empty or
// not on the room's surfaces, or the PLY does not read back as it was written.

#include <cstdio>
#include <exception>
#include <string>

#include <Eigen/Geometry>

#include "reefmap/core/mapping/surfel_mapper.h"
#include "reefmap/core/version.h"
#include "reefmap/datasets/map_io/ply_io.h"
#include "reefmap/datasets/render/renderer.h"
#include "reefmap/datasets/scenes/indoor_room.h"
#include "reefmap/datasets/trajectory/scripted_paths.h"

namespace {

int Fail(const std::string& why) {
  std::fprintf(stderr, "map_room: %s\n", why.c_str());
  return 1;
}

int Run(const std::string& ply_path) {
  using namespace reefmap;
  const Scene scene = BuildIndoorRoom(IndoorRoomOptions(), 5);
  RenderOptions render_options;
  render_options.render_normals = false;
  render_options.render_instances = false;
  Renderer renderer(scene.mesh, render_options);
  PinholeCamera camera;  // a Kinect at half resolution
  camera.width = 320;
  camera.height = 240;
  camera.fx = camera.fy = 262.5;
  camera.cx = 159.5;
  camera.cy = 119.5;

  // A quarter of an orbit around the room centre, 2.5 m out and 1.5 m up, looking at the centre.
  OrbitOptions orbit;
  orbit.radius_m = 2.5;
  orbit.height_above_m = 1.5;
  orbit.revolutions = 0.25;
  orbit.timing.speed_mps = 1.0;
  orbit.timing.frame_rate_hz = 2.0;
  const Trajectory path = MakeOrbit(orbit);

  SurfelMapper mapper(camera, scene.classes, SurfelMapperOptions());
  for (std::size_t i = 0; i < path.size(); ++i) {
    const RenderedFrame rendered = renderer.Render(camera, path[i].T);
    Frame frame;
    frame.index = i;
    frame.stamp = path[i].stamp;
    frame.rgb = rendered.rgb;
    frame.depth_m = rendered.depth_m;
    frame.labels = rendered.labels;
    frame.T_W_C = path[i].T;
    frame.has_pose = true;
    const IntegrateResult r = mapper.Integrate(frame);
    if (!r.status.ok()) return Fail("frame " + std::to_string(i) + ": " + r.status.message());
  }
  mapper.Finish();
  const MapCloud cloud = mapper.ExportCloud();
  if (cloud.elements.size() < 500) {
    return Fail("only " + std::to_string(cloud.elements.size()) + " surfels");
  }
  // Every surfel inside the room (its mesh's bounding box, 5 cm margin); most carry a class of
  // the scene.
  Eigen::AlignedBox3f room;
  for (const Eigen::Vector3f& v : scene.mesh.vertices) room.extend(v);
  room.extend(room.min() - Eigen::Vector3f::Constant(0.05f));
  room.extend(room.max() + Eigen::Vector3f::Constant(0.05f));
  std::size_t labelled = 0;
  for (const MapElement& e : cloud.elements) {
    if (!e.p_W.allFinite() || !room.contains(e.p_W)) return Fail("a surfel outside the room");
    labelled += scene.classes.ContainsId(e.label) ? 1 : 0;
  }
  if (labelled * 2 < cloud.elements.size()) {
    return Fail(std::to_string(labelled) + " of " + std::to_string(cloud.elements.size()) +
                " surfels carry a class of the scene");
  }
  WriteCloudPly(ply_path, cloud);
  const MapCloud loaded = ReadCloudPly(ply_path);
  if (loaded.elements.size() != cloud.elements.size()) return Fail(ply_path + ": element count");
  for (std::size_t i = 0; i < cloud.elements.size(); ++i) {
    if (loaded.elements[i].p_W != cloud.elements[i].p_W ||
        loaded.elements[i].label != cloud.elements[i].label) {
      return Fail(ply_path + ": element " + std::to_string(i) + " differs");
    }
  }
  std::printf("%s: mapped %zu frames of the indoor room into %zu surfels (%zu labelled), %s\n",
              kReefmapVersion, path.size(), cloud.elements.size(), labelled, ply_path.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) return Fail("usage: map_room <out.ply>");
  try {
    return Run(argv[1]);
  } catch (const std::exception& e) {
    return Fail(e.what());
  }
}
