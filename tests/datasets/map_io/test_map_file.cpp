// Map files of other systems (ReadMapFile): every input kind, written here byte by byte or by
// the libraries' own writers, and the errors that name the file.

#include <cmath>
#include <cstring>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <octomap/ColorOcTree.h>
#include <octomap/OcTree.h>

#include "reefmap/datasets/map_io/map_file.h"
#include "reefmap/datasets/map_io/ply_io.h"
#include "reefmap/datasets/map_io/ply_reader.h"
#include "support/expect_error.h"
#include "support/temp_dir.h"

namespace reefmap {
namespace {

namespace fs = std::filesystem;
using testing::ExpectInputError;
using testing::TempDir;
using testing::WriteTextFile;

template <typename T>
void Put(std::string* out, T v, bool big_endian = false) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &v, sizeof(T));
  if (big_endian) std::reverse(bytes, bytes + sizeof(T));
  out->append(bytes, sizeof(T));
}

void WriteBinary(const fs::path& path, const std::string& header, const std::string& body) {
  std::ofstream out(path, std::ios::binary);
  out << header;
  out.write(body.data(), static_cast<std::streamsize>(body.size()));
}

bool Has(const std::vector<std::string>& v, const std::string& s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}

TEST(MapFile, BinaryPlyPointsWithNormalsRadiusAndLabels) {
  TempDir dir;
  // Property order and types of another tool: double positions, an unknown field in between,
  // normals of length 2 (normalised on reading), an int label named "class".
  std::string body;
  for (int i = 0; i < 3; ++i) {
    Put(&body, 0.5 * i);
    Put(&body, -1.0);
    Put(&body, 2.0 + i);
    Put(&body, static_cast<float>(7 * i));  // intensity: ignored
    Put(&body, 0.0f);
    Put(&body, 0.0f);
    Put(&body, 2.0f);
    Put(&body, 0.01f * (i + 1));
    Put(&body, static_cast<std::int32_t>(10 + i));
  }
  WriteBinary(dir / "m.ply",
              "ply\nformat binary_little_endian 1.0\ncomment from another tool\nelement vertex 3\n"
              "property double x\nproperty double y\nproperty double z\nproperty float intensity\n"
              "property float normal_x\nproperty float normal_y\nproperty float normal_z\n"
              "property float radius\nproperty int class\nend_header\n",
              body);
  const MapFile m = ReadMapFile(dir / "m.ply");
  EXPECT_EQ(m.kind, MapFileKind::kPoints);
  EXPECT_EQ(m.format, "PLY binary_little_endian");
  ASSERT_EQ(m.cloud.elements.size(), 3u);
  EXPECT_EQ(m.cloud.elements[2].p_W, Eigen::Vector3f(1.0f, -1.0f, 4.0f));
  EXPECT_EQ(m.cloud.elements[1].n_W, Eigen::Vector3f(0.0f, 0.0f, 1.0f));
  EXPECT_FLOAT_EQ(m.cloud.elements[1].radius_m, 0.02f);
  EXPECT_FLOAT_EQ(m.cloud.elements[1].area_m2, static_cast<float>(M_PI * 0.02 * 0.02));
  EXPECT_TRUE(m.has_normals && m.has_radius && !m.has_area);
  EXPECT_EQ(m.labels_on, MapLabelsOn::kElements);
  EXPECT_EQ(m.label_field, "class");
  EXPECT_EQ(m.labels, (std::vector<double>{10, 11, 12}));
  EXPECT_EQ(m.cloud.elements[0].label, kUnknownClassId) << "raw labels are mapped by the caller";
  EXPECT_TRUE(Has(m.fields_found, "normal_x") && Has(m.fields_found, "radius"));
  EXPECT_EQ(m.fields_ignored, std::vector<std::string>{"intensity"});

  // --label-field picks another property; one the file lacks is an error listing the fields.
  MapFileOptions options;
  options.label_field = "intensity";
  EXPECT_EQ(ReadMapFile(dir / "m.ply", options).labels, (std::vector<double>{0, 7, 14}));
  options.label_field = "semantic";
  ExpectInputError([&] { ReadMapFile(dir / "m.ply", options); },
                   {"m.ply", "no field 'semantic'", "intensity"});
}

TEST(MapFile, AsciiAndBigEndianPlyPointsWithoutNormals) {
  TempDir dir;
  WriteTextFile(dir / "a.ply",
                "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
                "property float z\nproperty uchar red\nproperty uchar green\nproperty uchar blue\n"
                "end_header\n1 2 3 255 0 10\n-4.5 0 1e-1 0 128 0\n");
  const MapFile a = ReadMapFile(dir / "a.ply");
  ASSERT_EQ(a.cloud.elements.size(), 2u);
  EXPECT_EQ(a.cloud.elements[1].p_W, Eigen::Vector3f(-4.5f, 0.0f, 0.1f));
  EXPECT_EQ(a.cloud.elements[0].r, 255);
  EXPECT_EQ(a.cloud.elements[1].g, 128);
  EXPECT_EQ(a.cloud.elements[0].n_W, Eigen::Vector3f::Zero());
  EXPECT_FALSE(a.has_normals || a.has_radius || a.has_area);
  EXPECT_EQ(a.labels_on, MapLabelsOn::kNone);

  std::string body;
  Put(&body, 1.5f, true);
  Put(&body, -2.0f, true);
  Put(&body, 3.25f, true);
  Put(&body, static_cast<std::uint16_t>(513), true);
  WriteBinary(dir / "b.ply",
              "ply\nformat binary_big_endian 1.0\nelement vertex 1\nproperty float x\n"
              "property float y\nproperty float z\nproperty ushort label\nend_header\n",
              body);
  const MapFile b = ReadMapFile(dir / "b.ply");
  EXPECT_EQ(b.cloud.elements[0].p_W, Eigen::Vector3f(1.5f, -2.0f, 3.25f));
  EXPECT_EQ(b.labels, std::vector<double>{513});
}

TEST(MapFile, PlyMeshWithFaceLabelsAndPolygons) {
  TempDir dir;
  // A unit square as one quad (split into two triangles) and a triangle, labels per face and
  // per vertex: face labels win.
  WriteTextFile(dir / "mesh.ply",
                "ply\nformat ascii 1.0\nelement vertex 5\nproperty float x\nproperty float y\n"
                "property float z\nproperty ushort label\nelement face 2\n"
                "property list uchar int vertex_indices\nproperty int semantic\nend_header\n"
                "0 0 0 1\n1 0 0 1\n1 1 0 1\n0 1 0 1\n2 0 0 1\n"
                "4 0 1 2 3 5\n3 1 4 2 6\n");
  const MapFile m = ReadMapFile(dir / "mesh.ply");
  EXPECT_EQ(m.kind, MapFileKind::kMesh);
  ASSERT_EQ(m.mesh.triangles.size(), 3u);
  EXPECT_EQ(m.mesh.triangles[0], Eigen::Vector3i(0, 1, 2));
  EXPECT_EQ(m.mesh.triangles[1], Eigen::Vector3i(0, 2, 3));
  EXPECT_EQ(m.num_polygons_split, 1u);
  EXPECT_EQ(m.labels_on, MapLabelsOn::kFaces);
  EXPECT_EQ(m.label_field, "face semantic");
  EXPECT_EQ(m.labels, (std::vector<double>{5, 5, 6})) << "one label per triangle";
  EXPECT_TRUE(Has(m.fields_ignored, "label")) << "the vertex labels lose to the face labels";

  // Without face labels the vertex labels are used.
  WriteTextFile(dir / "vmesh.ply",
                "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                "property float z\nproperty ushort label\nelement face 1\n"
                "property list uchar int vertex_indices\nend_header\n0 0 0 3\n1 0 0 4\n0 1 0 5\n3 0 1 2\n");
  const MapFile v = ReadMapFile(dir / "vmesh.ply");
  EXPECT_EQ(v.labels_on, MapLabelsOn::kVertices);
  EXPECT_EQ(v.labels, (std::vector<double>{3, 4, 5}));

  WriteTextFile(dir / "bad.ply",
                "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
                "end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n");
  ExpectInputError([&] { ReadMapFile(dir / "bad.ply"); }, {"bad.ply", "face 0", "vertex 7"});
}

TEST(MapFile, ObjAndStlMeshesThroughAssimp) {
  TempDir dir;
  WriteTextFile(dir / "m.obj", "v 0 0 0\nv 2 0 0\nv 0 2 0\nv 2 2 0\nf 1 2 3\nf 2 4 3\n");
  const MapFile obj = ReadMapFile(dir / "m.obj");
  EXPECT_EQ(obj.kind, MapFileKind::kMesh);
  EXPECT_EQ(obj.format, "OBJ (assimp)");
  EXPECT_EQ(obj.mesh.triangles.size(), 2u);
  double area = 0.0;
  for (const Eigen::Vector3i& t : obj.mesh.triangles) {
    area += 0.5 * (obj.mesh.vertices_W[t[1]] - obj.mesh.vertices_W[t[0]])
                      .cross(obj.mesh.vertices_W[t[2]] - obj.mesh.vertices_W[t[0]])
                      .norm();
  }
  EXPECT_NEAR(area, 4.0, 1e-6);
  WriteTextFile(dir / "m.stl",
                "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 1\nvertex 1 0 1\nvertex 0 1 1\n"
                "endloop\nendfacet\nendsolid t\n");
  const MapFile stl = ReadMapFile(dir / "m.stl");
  ASSERT_EQ(stl.mesh.triangles.size(), 1u);
  EXPECT_FLOAT_EQ(stl.mesh.vertices_W[stl.mesh.triangles[0][1]].x(), 1.0f);
  MapFileOptions options;
  options.label_field = "label";
  ExpectInputError([&] { ReadMapFile(dir / "m.obj", options); }, {"m.obj", "carry no labels"});
}

TEST(MapFile, AsciiPcdWithLabelsAndPackedColour) {
  TempDir dir;
  // PCL's PointXYZRGBL layout: rgb packed in a float, label as uint32.
  const std::uint32_t packed = (10u << 16) | (20u << 8) | 30u;
  float rgb;
  std::memcpy(&rgb, &packed, 4);
  char rgb_text[64];
  std::snprintf(rgb_text, sizeof(rgb_text), "%.9g", rgb);
  WriteTextFile(dir / "c.pcd", std::string("# .PCD v0.7\nVERSION 0.7\nFIELDS x y z rgb label curvature\n"
                                            "SIZE 4 4 4 4 4 4\nTYPE F F F F U F\nCOUNT 1 1 1 1 1 1\n"
                                            "WIDTH 2\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 2\nDATA ascii\n") +
                                    "1 2 3 " + rgb_text + " 40 0.5\n4 5 6 " + rgb_text + " 41 0.5\n");
  const MapFile m = ReadMapFile(dir / "c.pcd");
  EXPECT_EQ(m.format, "PCD");
  ASSERT_EQ(m.cloud.elements.size(), 2u);
  EXPECT_EQ(m.cloud.elements[1].p_W, Eigen::Vector3f(4, 5, 6));
  EXPECT_EQ(m.cloud.elements[0].r, 10);
  EXPECT_EQ(m.cloud.elements[0].g, 20);
  EXPECT_EQ(m.cloud.elements[0].b, 30);
  EXPECT_EQ(m.labels, (std::vector<double>{40, 41}));
  EXPECT_TRUE(Has(m.fields_found, "rgb"));
  EXPECT_EQ(m.fields_ignored, std::vector<std::string>{"curvature"});

  WriteTextFile(dir / "nan.pcd", "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
                                 "WIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA ascii\n1 2 3\nnan 0 0\n");
  ExpectInputError([&] { ReadMapFile(dir / "nan.pcd"); }, {"nan.pcd", "point 1", "non-finite"});
}

TEST(MapFile, OctoMapOtAndBtGiveOccupiedLeavesWithTheirSize) {
  TempDir dir;
  octomap::OcTree tree(0.1);
  // Eight voxels of one 0.2 m parent, all occupied: pruned into one leaf of twice the size.
  for (double x : {0.05, 0.15}) {
    for (double y : {0.05, 0.15}) {
      for (double z : {0.05, 0.15}) {
        for (int k = 0; k < 20; ++k) tree.updateNode(x, y, z, true);
      }
    }
  }
  for (int k = 0; k < 20; ++k) tree.updateNode(1.05, 0.05, 0.05, true);
  for (int k = 0; k < 20; ++k) tree.updateNode(2.05, 0.05, 0.05, false);  // free: not an element
  tree.prune();
  ASSERT_TRUE(tree.writeBinary((dir / "m.bt").string()));
  ASSERT_TRUE(tree.write((dir / "m.ot").string()));
  for (const char* name : {"m.bt", "m.ot"}) {
    const MapFile m = ReadMapFile(dir / name);
    EXPECT_EQ(m.kind, MapFileKind::kOctree);
    ASSERT_EQ(m.cloud.elements.size(), 2u) << name;
    EXPECT_DOUBLE_EQ(m.octree_resolution_m, 0.1);
    // Leaves in key order; find the big one by its radius.
    const MapElement& big = m.cloud.elements[0].radius_m > m.cloud.elements[1].radius_m
                                ? m.cloud.elements[0]
                                : m.cloud.elements[1];
    const MapElement& small = &big == &m.cloud.elements[0] ? m.cloud.elements[1] : m.cloud.elements[0];
    EXPECT_NEAR(big.radius_m, 0.1f, 1e-6) << name;
    EXPECT_NEAR(big.area_m2, 0.04f, 1e-6);
    EXPECT_TRUE(big.p_W.isApprox(Eigen::Vector3f(0.1f, 0.1f, 0.1f), 1e-5)) << big.p_W.transpose();
    EXPECT_NEAR(small.radius_m, 0.05f, 1e-6);
    EXPECT_TRUE(small.p_W.isApprox(Eigen::Vector3f(1.05f, 0.05f, 0.05f), 1e-5));
    EXPECT_GT(small.weight, 0.9f) << "occupancy probability";
  }
  octomap::ColorOcTree color(0.1);
  for (int k = 0; k < 10; ++k) color.updateNode(0.05, 0.05, 0.05, true);
  color.setNodeColor(0.05, 0.05, 0.05, 11, 22, 33);
  ASSERT_TRUE(color.write((dir / "c.ot").string()));
  const MapFile c = ReadMapFile(dir / "c.ot");
  EXPECT_EQ(c.format, "OctoMap .ot ColorOcTree");
  ASSERT_EQ(c.cloud.elements.size(), 1u);
  EXPECT_EQ(c.cloud.elements[0].g, 22);

  WriteTextFile(dir / "junk.ot", "# Octomap OcTree file\nnot really\n");
  ExpectInputError([&] { ReadMapFile(dir / "junk.ot"); }, {"junk.ot"});
}

TEST(MapFile, BadFilesAreErrorsNamingThem) {
  TempDir dir;
  ExpectInputError([&] { ReadMapFile(dir / "missing.ply"); }, {"missing.ply", "not found"});
  WriteTextFile(dir / "empty.ply",
                "ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nproperty float y\n"
                "property float z\nend_header\n");
  ExpectInputError([&] { ReadMapFile(dir / "empty.ply"); }, {"empty.ply", "no vertices"});
  WriteTextFile(dir / "nan.ply",
                "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
                "property float z\nend_header\n0 0 0\n1 nan 2\n");
  ExpectInputError([&] { ReadMapFile(dir / "nan.ply"); }, {"nan.ply", "point 1", "non-finite coordinate"});
  WriteTextFile(dir / "label.ply",
                "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
                "property float z\nproperty float label\nend_header\n0 0 0 2.5\n");
  ExpectInputError([&] { ReadMapFile(dir / "label.ply"); }, {"label.ply", "point 0", "2.5", "whole number"});
  WriteTextFile(dir / "radius.ply",
                "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
                "property float z\nproperty float radius\nend_header\n0 0 0 -1\n");
  ExpectInputError([&] { ReadMapFile(dir / "radius.ply"); }, {"radius.ply", "radius"});
  WriteTextFile(dir / "short.ply",
                "ply\nformat binary_little_endian 1.0\nelement vertex 1000000000\nproperty float x\n"
                "property float y\nproperty float z\nend_header\nabc");
  ExpectInputError([&] { ReadMapFile(dir / "short.ply"); }, {"short.ply", "truncated"});
  WriteTextFile(dir / "word.ply",
                "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
                "property float z\nend_header\n0 zero 0\n");
  ExpectInputError([&] { ReadMapFile(dir / "word.ply"); }, {"word.ply", "'zero' is not a number"});
  WriteTextFile(dir / "m.xyz", "0 0 0\n");
  ExpectInputError([&] { ReadMapFile(dir / "m.xyz"); }, {"m.xyz", "unknown map format"});
}

TEST(MapFile, ReefmapsOwnPlyReadsBackExactly) {
  TempDir dir;
  MapCloud cloud;
  for (int i = 0; i < 50; ++i) {
    MapElement e;
    e.p_W = Eigen::Vector3f(0.013f * i, std::sin(0.1f * i), 1.0f / (i + 1));
    e.n_W = Eigen::Vector3f(std::sin(0.3f * i), std::cos(0.3f * i), 0.1f).normalized();
    e.radius_m = 0.002f * (i % 7);
    e.area_m2 = 0.0031f * i;  // not πr²: the file's area is kept
    e.label = i % 3 == 0 ? kUnknownClassId : static_cast<std::uint16_t>(i % 3);
    e.confidence = 0.5f;
    cloud.elements.push_back(e);
  }
  WriteCloudPly(dir / "map.ply", cloud);
  const MapFile m = ReadMapFile(dir / "map.ply");
  ASSERT_EQ(m.cloud.elements.size(), cloud.elements.size());
  for (std::size_t i = 0; i < cloud.elements.size(); ++i) {
    EXPECT_EQ(m.cloud.elements[i].p_W, cloud.elements[i].p_W);
    EXPECT_EQ(m.cloud.elements[i].n_W, cloud.elements[i].n_W) << "unit normals are kept bit for bit";
    EXPECT_EQ(m.cloud.elements[i].radius_m, cloud.elements[i].radius_m);
    EXPECT_EQ(m.cloud.elements[i].area_m2, cloud.elements[i].area_m2);
    EXPECT_EQ(m.labels[i], cloud.elements[i].label);
  }
  EXPECT_TRUE(m.fields_ignored.empty());
}

TEST(MapFile, MedianNearestNeighbourSpacingOfAGrid) {
  MapCloud grid;
  for (int x = 0; x < 30; ++x) {
    for (int y = 0; y < 20; ++y) {
      MapElement e;
      e.p_W = Eigen::Vector3f(0.01f * x, 0.01f * y, 0.0f);
      grid.elements.push_back(e);
    }
  }
  EXPECT_NEAR(MedianNearestNeighbourDistance(grid), 0.01, 1e-6);
  EXPECT_EQ(MedianNearestNeighbourDistance(MapCloud()), 0.0);
}

}  // namespace
}  // namespace reefmap
