#include <fstream>

#include <gtest/gtest.h>

#include "reefmap/datasets/mesh_io/ply_mesh.h"
#include "reefmap/datasets/scenes/indoor_room.h"
#include "reefmap/datasets/scenes/mesh_import.h"
#include "reefmap/datasets/scenes/scene_registry.h"
#include "support/expect_error.h"
#include "support/temp_dir.h"

namespace reefmap {
namespace {

// Two quads (four triangles) in two materials.
void WriteObjWithTwoMaterials(const testing::TempDir& dir) {
  testing::WriteTextFile(dir / "two.mtl",
                         "newmtl coral\nKd 0.9 0.4 0.2\nnewmtl sand\nKd 0.8 0.8 0.6\n");
  testing::WriteTextFile(dir / "two.obj",
                         "mtllib two.mtl\n"
                         "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
                         "v 2 0 0\nv 3 0 0\nv 3 1 0\nv 2 1 0\n"
                         "usemtl coral\nf 1 2 3 4\n"
                         "usemtl sand\nf 5 6 7 8\n");
}

TEST(MeshImport, OneClassPerFile) {
  testing::TempDir dir;
  WriteObjWithTwoMaterials(dir);
  MeshFileOptions o;
  o.path = (dir / "two.obj").string();
  o.class_name = "reef";
  o.class_id = 7;
  o.scale = 2.0;
  o.offset_m = {0.0, 0.0, -1.0};
  const Scene scene = BuildScene(o, 0);
  EXPECT_EQ(scene.mesh.num_triangles(), 4u);
  ASSERT_EQ(scene.classes.size(), 1u);
  EXPECT_EQ(scene.classes[0].name, "reef");
  for (std::uint16_t id : scene.mesh.class_ids) EXPECT_EQ(id, 7);
  const Eigen::AlignedBox3f box = scene.mesh.BoundingBox();
  EXPECT_NEAR(box.max().x(), 6.0, 1e-6);
  EXPECT_NEAR(box.min().z(), -1.0, 1e-6);
  EXPECT_NEAR(scene.mesh.TriangleAreas()[0] + scene.mesh.TriangleAreas()[1], 4.0, 1e-5);
}

TEST(MeshImport, OneClassPerMaterial) {
  testing::TempDir dir;
  WriteObjWithTwoMaterials(dir);
  MeshFileOptions o;
  o.path = (dir / "two.obj").string();
  o.class_per_material = true;
  o.class_id = 20;
  const Scene scene = ImportMeshFile(o);
  ASSERT_EQ(scene.classes.size(), 2u);
  ASSERT_TRUE(scene.classes.IndexOfName("coral").has_value());
  ASSERT_TRUE(scene.classes.IndexOfName("sand").has_value());
  const std::uint16_t coral = scene.classes[*scene.classes.IndexOfName("coral")].id;
  const std::uint16_t sand = scene.classes[*scene.classes.IndexOfName("sand")].id;
  EXPECT_NE(coral, sand);
  for (std::size_t i = 0; i < scene.mesh.num_triangles(); ++i) {
    const bool left = scene.mesh.vertices[scene.mesh.triangles[i][0]].x() < 1.5f;
    EXPECT_EQ(scene.mesh.class_ids[i], left ? coral : sand);
    if (left) {
      EXPECT_EQ(scene.mesh.colors[i][0], 230); // Kd 0.9 · 255, rounded
    }
  }
}

TEST(MeshImport, UnreadableFilesAreNamed) {
  testing::TempDir dir;
  MeshFileOptions o;
  o.path = (dir / "missing.ply").string();
  testing::ExpectInputError([&] { ImportMeshFile(o); }, {"missing.ply", "does not exist"});
  testing::WriteTextFile(dir / "garbage.stl", "this is not a mesh");
  o.path = (dir / "garbage.stl").string();
  testing::ExpectInputError([&] { ImportMeshFile(o); }, {"garbage.stl"});
  o.path.clear();
  testing::ExpectInputError([&] { ImportMeshFile(o); }, {"scene.mesh_file.path"});
}

TEST(PlyMesh, RoundTripKeepsGeometryClassesAndColours) {
  testing::TempDir dir;
  const Scene room = BuildIndoorRoom(IndoorRoomOptions{}, 3);
  WritePlyMesh(room, dir / "scene.ply");
  const Scene back = ReadPlyMesh(dir / "scene.ply");
  EXPECT_TRUE(back.mesh.vertices == room.mesh.vertices);
  EXPECT_TRUE(back.mesh.triangles == room.mesh.triangles);
  EXPECT_TRUE(back.mesh.class_ids == room.mesh.class_ids);
  EXPECT_TRUE(back.mesh.instance_ids == room.mesh.instance_ids);
  EXPECT_TRUE(back.mesh.colors == room.mesh.colors);
  EXPECT_TRUE(back.classes == room.classes);
  // assimp reads the same file (MeshLab/CloudCompare compatibility of the header).
  MeshFileOptions o;
  o.path = (dir / "scene.ply").string();
  EXPECT_EQ(ImportMeshFile(o).mesh.num_triangles(), room.mesh.num_triangles());
}

TEST(PlyMesh, TruncatedAndForeignFilesGiveClearErrors) {
  testing::TempDir dir;
  const Scene room = BuildIndoorRoom(IndoorRoomOptions{}, 3);
  WritePlyMesh(room, dir / "scene.ply");
  const std::string full = testing::ReadTextFile(dir / "scene.ply");
  {
    std::ofstream cut(dir / "cut.ply", std::ios::binary);
    cut << full.substr(0, full.size() - 100);
  }
  testing::ExpectInputError([&] { ReadPlyMesh(dir / "cut.ply"); }, {"cut.ply", "ends inside element 'face'"});
  testing::WriteTextFile(dir / "ascii.ply", "ply\nformat ascii 1.0\nelement vertex 0\nend_header\n");
  testing::ExpectInputError([&] { ReadPlyMesh(dir / "ascii.ply"); }, {"ascii.ply", "line 2", "ascii"});
  testing::ExpectInputError([&] { ReadPlyMesh(dir / "none.ply"); }, {"none.ply", "cannot open"});
  testing::ExpectInputError([&] { WritePlyMesh(Scene{}, dir / "nodir" / "x.ply"); }, {"x.ply", "cannot write"});
}

}  // namespace
}  // namespace reefmap
