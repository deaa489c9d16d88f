#include <cmath>
#include <set>

#include <gtest/gtest.h>

#include "reefmap/datasets/render/renderer.h"
#include "reefmap/datasets/scenes/primitives.h"
#include "reefmap/datasets/scenes/scene_classes.h"
#include "reefmap/datasets/scenes/scene_registry.h"
#include "reefmap/datasets/trajectory/trajectory.h"
#include "support/expect_error.h"

namespace reefmap {
namespace {

// Volume enclosed by a closed mesh (divergence theorem); positive iff the faces point outwards.
double SignedVolume(const TriangleMesh& m) {
  double volume = 0.0;
  for (const Eigen::Vector3i& t : m.triangles) {
    const Eigen::Vector3d a = m.vertices[t[0]].cast<double>(), b = m.vertices[t[1]].cast<double>(),
                          c = m.vertices[t[2]].cast<double>();
    volume += a.dot(b.cross(c)) / 6.0;
  }
  return volume;
}

void ExpectConsistent(const Scene& scene, const std::string& name) {
  SCOPED_TRACE(name);
  ASSERT_TRUE(scene.mesh.Validate().ok()) << scene.mesh.Validate().message();
  ASSERT_TRUE(scene.classes.Validate().ok()) << scene.classes.Validate().message();
  EXPECT_FALSE(scene.mesh.empty());
  for (std::uint16_t id : std::set<std::uint16_t>(scene.mesh.class_ids.begin(), scene.mesh.class_ids.end())) {
    EXPECT_TRUE(scene.classes.ContainsId(id)) << "class id " << id << " not in the class list";
  }
}

TEST(Primitives, ClosedPrimitivesFaceOutwardsAndEncloseTheirVolume) {
  const double pi = 3.14159265358979;
  EXPECT_NEAR(SignedVolume(MakeBox({1.0f, 2.0f, 0.5f}, {})), 8.0, 1e-5);
  EXPECT_NEAR(SignedVolume(MakeEllipsoid({1.0f, 2.0f, 0.5f}, 128, {})), 4.0 / 3.0 * pi, 0.01 * 4.19);
  EXPECT_NEAR(SignedVolume(MakeCylinder(0.5f, 2.0f, 128, {})), pi * 0.25 * 2.0, 0.01 * 1.57);
  const double capsule = pi * 0.09 * 1.0 + 4.0 / 3.0 * pi * 0.027;
  EXPECT_NEAR(SignedVolume(MakeCapsule({0, 0, 0}, {0.6f, 0.8f, 0}, 0.3f, 128, {})), capsule,
              0.01 * capsule);
  TriangleMesh inside_out = MakeBox({1, 1, 1}, {});
  FlipWinding(&inside_out);
  EXPECT_NEAR(SignedVolume(inside_out), -8.0, 1e-5);
}

TEST(Primitives, HeightfieldFacesUpAndFollowsTheHeightFunction) {
  const HeightfieldGrid grid{-2.0f, -1.0f, 4.0f, 2.0f, 0.25f};
  const TriangleMesh m = MakeHeightfield(
      grid, [](float x, float y) { return 0.3f * x - 0.2f * y; },
      [](const Eigen::Vector3f&, const Eigen::Vector3f&) { return SurfaceAttributes{}; });
  EXPECT_EQ(m.num_triangles(), 16u * 8u * 2u);
  for (std::size_t i = 0; i < m.num_triangles(); ++i) EXPECT_GT(m.FaceNormal(i).z(), 0.0f);
  for (const Eigen::Vector3f& v : m.vertices) EXPECT_NEAR(v.z(), 0.3f * v.x() - 0.2f * v.y(), 1e-5);
}

TEST(SceneRegistry, EveryProceduralSceneBuildsConsistently) {
  for (const SceneEntry& entry : SceneCatalog()) {
    if (entry.name == "mesh_file") continue;  // needs a file; tested below
    EXPECT_EQ(SceneName(entry.defaults), entry.name);
    ExpectConsistent(BuildScene(entry.defaults, 11), entry.name);
  }
}

TEST(SceneRegistry, SameSeedGivesIdenticalMeshAndOtherSeedsDiffer) {
  const SceneSpec spec = DefaultSceneSpec("coral_reef");
  const Scene a = BuildScene(spec, 5), b = BuildScene(spec, 5), c = BuildScene(spec, 6);
  ASSERT_EQ(a.mesh.num_vertices(), b.mesh.num_vertices());
  EXPECT_TRUE(a.mesh.vertices == b.mesh.vertices);
  EXPECT_TRUE(a.mesh.triangles == b.mesh.triangles);
  EXPECT_TRUE(a.mesh.class_ids == b.mesh.class_ids);
  EXPECT_TRUE(a.mesh.colors == b.mesh.colors);
  EXPECT_FALSE(a.mesh.vertices == c.mesh.vertices);
  const Scene room_a = BuildScene(DefaultSceneSpec("indoor_room"), 2);
  const Scene room_b = BuildScene(DefaultSceneSpec("indoor_room"), 2);
  EXPECT_TRUE(room_a.mesh.vertices == room_b.mesh.vertices);
}

TEST(SceneRegistry, UnknownNamesAndBadFieldsAreNamed) {
  using testing::ExpectInputError;
  ExpectInputError([] { DefaultSceneSpec("coral_garden"); },
                   {"unknown scene 'coral_garden'", "coral_reef", "indoor_room"});
  CoralReefOptions reef;
  reef.cell_m = 0.0;
  ExpectInputError([&] { BuildScene(reef, 1); }, {"scene.coral_reef.cell_m"});
  IndoorRoomOptions room;
  room.blue_objects = -1;
  ExpectInputError([&] { BuildScene(room, 1); }, {"scene.indoor_room.blue_objects"});
  SinusoidalSeabedOptions sine;
  sine.wavelength_m = -2.0;
  ExpectInputError([&] { BuildScene(sine, 1); }, {"scene.sinusoidal_seabed.wavelength_m"});
}

TEST(CoralReef, HasReliefDropOffAndEveryClass) {
  const CoralReefOptions o;
  const Scene reef = BuildCoralReef(o, 3);
  EXPECT_GT(reef.mesh.num_triangles(), 250000u);  // the benchmark's ~300k-triangle scene
  EXPECT_LT(reef.mesh.num_triangles(), 400000u);
  std::set<std::uint16_t> classes(reef.mesh.class_ids.begin(), reef.mesh.class_ids.end());
  for (std::uint16_t id : {scene_classes::kSand, scene_classes::kRock, scene_classes::kCoralBranching,
                           scene_classes::kCoralMound, scene_classes::kCoralTable}) {
    EXPECT_TRUE(classes.count(id)) << "class " << id << " missing";
  }
  const Eigen::AlignedBox3f box = reef.mesh.BoundingBox();
  EXPECT_GT(box.max().z() - box.min().z(), o.drop_height_m);   // metre-scale relief plus the drop
  EXPECT_NEAR(box.max().x() - box.min().x(), o.size_x_m, 0.5);
  std::set<std::uint16_t> colonies(reef.mesh.instance_ids.begin(), reef.mesh.instance_ids.end());
  colonies.erase(kNoInstanceId);
  EXPECT_GT(colonies.size(), 100u);  // most of the 135 colonies find a gentle spot
}

TEST(IndoorRoom, HasBlueObjectsAndCanBeRenderedFromInside) {
  IndoorRoomOptions o;
  const Scene room = BuildIndoorRoom(o, 4);
  std::set<std::uint16_t> blue;
  for (std::size_t i = 0; i < room.mesh.num_triangles(); ++i) {
    if (room.mesh.class_ids[i] == scene_classes::kBlueObject) {
      blue.insert(room.mesh.instance_ids[i]);
      EXPECT_GT(room.mesh.colors[i][2], 200);
      EXPECT_LT(room.mesh.colors[i][0], 60);
    }
  }
  EXPECT_EQ(blue.size(), static_cast<std::size_t>(o.blue_objects));
  // Walls face inwards: a camera inside the room sees only front faces.
  Renderer renderer(room.mesh, RenderOptions{});
  PinholeCamera cam;
  cam.width = 80;
  cam.height = 60;
  cam.fx = cam.fy = 60;
  cam.cx = 39.5;
  cam.cy = 29.5;
  const RenderedFrame f =
      renderer.Render(cam, LookAt({0.0, 0.0, 1.6}, {3.0, 1.0, 0.5}, Eigen::Vector3d::UnitZ()));
  EXPECT_EQ(f.stats.backface_hits, 0);
  EXPECT_EQ(f.stats.hits, f.stats.rays);
}

TEST(FaultScarp, ClimbsAboutTwentyMetres) {
  const FaultScarpOptions o;
  const Scene scarp = BuildFaultScarp(o, 9);
  const Eigen::AlignedBox3f box = scarp.mesh.BoundingBox();
  EXPECT_NEAR(box.max().z() - box.min().z(), o.climb_m, 2.0);
  EXPECT_GT(scarp.mesh.ClassArea(scene_classes::kRock), 100.0);  // the steep face
  EXPECT_GT(scarp.mesh.ClassArea(scene_classes::kSand), 1000.0);
}

TEST(Diver, IsAClosedDiverSizedBody) {
  DiverOptions o;
  o.instance_id = 42;
  const Scene diver = BuildDiver(o, 0);
  const Eigen::AlignedBox3f box = diver.mesh.BoundingBox();
  EXPECT_NEAR(box.max().x() - box.min().x(), 2.1, 0.25);  // 1.8 m body plus fins
  EXPECT_LT(box.max().y() - box.min().y(), 0.8);
  EXPECT_GT(SignedVolume(diver.mesh), 0.03);  // union of outward parts: positive volume
  for (std::size_t i = 0; i < diver.mesh.num_triangles(); ++i) {
    ASSERT_EQ(diver.mesh.class_ids[i], scene_classes::kDiver);
    ASSERT_EQ(diver.mesh.instance_ids[i], 42);
  }
  o.height_m = 0.9;
  EXPECT_NEAR(BuildDiver(o, 0).mesh.BoundingBox().sizes().x(), box.sizes().x() / 2, 1e-4);
}

}  // namespace
}  // namespace reefmap
