#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "reefmap/core/surfel/disc_mesh.h"
#include "reefmap/datasets/map_io/pcd_io.h"
#include "reefmap/datasets/map_io/ply_io.h"
#include "support/temp_dir.h"

namespace reefmap {
namespace {

MapCloud RandomCloud(std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> u(-5.0f, 5.0f);
  std::uniform_int_distribution<int> byte(0, 255);
  MapCloud cloud;
  for (std::size_t i = 0; i < n; ++i) {
    MapElement e;
    e.p_W = Eigen::Vector3f(u(rng), u(rng), u(rng));
    e.n_W = Eigen::Vector3f(u(rng), u(rng), u(rng)).normalized();
    e.radius_m = 0.01f + 0.001f * static_cast<float>(i % 17);
    e.area_m2 = static_cast<float>(M_PI) * e.radius_m * e.radius_m;
    e.label = i % 5 == 0 ? kUnknownClassId : static_cast<std::uint16_t>(i % 7);
    e.confidence = 0.5f + 0.05f * static_cast<float>(i % 10);
    e.entropy = 0.01f * static_cast<float>(i % 30);
    e.weight = 1.0f + static_cast<float>(i);
    e.r = static_cast<std::uint8_t>(byte(rng));
    e.g = static_cast<std::uint8_t>(byte(rng));
    e.b = static_cast<std::uint8_t>(byte(rng));
    cloud.elements.push_back(e);
  }
  return cloud;
}

void ExpectSameCloud(const MapCloud& a, const MapCloud& b) {
  ASSERT_EQ(a.elements.size(), b.elements.size());
  for (std::size_t i = 0; i < a.elements.size(); ++i) {
    const MapElement& x = a.elements[i];
    const MapElement& y = b.elements[i];
    EXPECT_EQ(x.p_W, y.p_W) << "element " << i;
    EXPECT_EQ(x.n_W, y.n_W) << "element " << i;
    EXPECT_EQ(x.radius_m, y.radius_m) << "element " << i;
    EXPECT_FLOAT_EQ(x.area_m2, y.area_m2) << "element " << i;
    EXPECT_EQ(x.label, y.label) << "element " << i;
    EXPECT_EQ(x.confidence, y.confidence) << "element " << i;
    EXPECT_EQ(x.entropy, y.entropy) << "element " << i;
    EXPECT_EQ(x.weight, y.weight) << "element " << i;
    EXPECT_EQ(x.r, y.r) << "element " << i;
    EXPECT_EQ(x.g, y.g) << "element " << i;
    EXPECT_EQ(x.b, y.b) << "element " << i;
  }
}

std::string Header(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::string header, line;
  while (std::getline(in, line)) {
    header += line + "\n";
    if (line == "end_header") break;
  }
  return header;
}

TEST(MapIo, PlyRoundTripsEveryField) {
  testing::TempDir dir;
  const MapCloud cloud = RandomCloud(500, 1);
  const auto path = dir / "maps" / "surfels.ply";  // parent folder created on demand
  WriteCloudPly(path, cloud);
  ExpectSameCloud(cloud, ReadCloudPly(path));
  EXPECT_FALSE(std::filesystem::exists(path.string() + ".tmp"));
  // Exactly the documented layout: 8 floats, ushort, 3 floats, 3 uchar = 49 bytes per vertex.
  const std::string header = Header(path);
  EXPECT_NE(header.find("format binary_little_endian 1.0"), std::string::npos);
  EXPECT_NE(header.find("element vertex 500"), std::string::npos);
  EXPECT_NE(header.find("property float radius\nproperty float area\nproperty ushort label\nproperty float confidence"),
            std::string::npos);
  EXPECT_EQ(std::filesystem::file_size(path), header.size() + 500 * 49);
}

TEST(MapIo, PlyReaderFindsPropertiesByNameAndType) {
  testing::TempDir dir;
  const auto path = dir / "foreign.ply";
  {
    std::ofstream out(path, std::ios::binary);
    out << "ply\r\nformat binary_little_endian 1.0\r\nelement vertex 1\r\n"
           "property double x\r\nproperty uchar r\r\nproperty float y\r\nproperty int unknown\r\n"
           "end_header\r\n";
    const double x = 1.25;
    const unsigned char r = 77;
    const float y = -2.5f;
    const int unknown = 9;
    out.write(reinterpret_cast<const char*>(&x), 8);
    out.write(reinterpret_cast<const char*>(&r), 1);
    out.write(reinterpret_cast<const char*>(&y), 4);
    out.write(reinterpret_cast<const char*>(&unknown), 4);
  }
  const MapCloud cloud = ReadCloudPly(path);
  ASSERT_EQ(cloud.elements.size(), 1u);
  EXPECT_EQ(cloud.elements[0].p_W, Eigen::Vector3f(1.25f, -2.5f, 0.0f));
  EXPECT_EQ(cloud.elements[0].r, 77);
}

TEST(MapIo, PlyReaderRejectsBadFilesNamingThem) {
  testing::TempDir dir;
  const auto missing = dir / "missing.ply";
  try {
    ReadCloudPly(missing);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("missing.ply"), std::string::npos);
  }
  // ascii PLY is read (ply_reader.h); a file without a vertex element is not.
  const auto ascii = dir / "ascii.ply";
  testing::WriteTextFile(
      ascii, "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nend_header\n1\n");
  EXPECT_EQ(ReadCloudPly(ascii).elements.at(0).p_W.x(), 1.0f);
  const auto no_vertex = dir / "faces.ply";
  testing::WriteTextFile(
      no_vertex, "ply\nformat ascii 1.0\nelement face 0\nproperty list uchar int vertex_indices\nend_header\n");
  EXPECT_THROW(ReadCloudPly(no_vertex), InputError);
  const auto truncated = dir / "truncated.ply";
  WriteCloudPly(truncated, RandomCloud(10, 2));
  std::filesystem::resize_file(truncated, std::filesystem::file_size(truncated) - 3);
  try {
    ReadCloudPly(truncated);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("truncated"), std::string::npos) << e.what();
  }
}

TEST(MapIo, PcdRoundTripsEveryField) {
  testing::TempDir dir;
  const MapCloud cloud = RandomCloud(300, 3);
  const auto path = dir / "surfels.pcd";
  WriteCloudPcd(path, cloud);
  ExpectSameCloud(cloud, ReadCloudPcd(path));
  EXPECT_FALSE(std::filesystem::exists(path.string() + ".tmp"));
  EXPECT_THROW(ReadCloudPcd(dir / "nope.pcd"), InputError);
}

TEST(MapIo, EmptyCloudRoundTrips) {
  testing::TempDir dir;
  WriteCloudPly(dir / "empty.ply", MapCloud());
  EXPECT_TRUE(ReadCloudPly(dir / "empty.ply").elements.empty());
  WriteCloudPcd(dir / "empty.pcd", MapCloud());
  EXPECT_TRUE(ReadCloudPcd(dir / "empty.pcd").elements.empty());
}

TEST(MapIo, DiscMeshIsPlanarAndWrittenAsPly) {
  const MapCloud cloud = RandomCloud(20, 4);
  const MapMesh mesh = MakeSurfelDiscMesh(cloud, 6);
  ASSERT_EQ(mesh.vertices_W.size(), 20u * 7);
  ASSERT_EQ(mesh.triangles.size(), 20u * 6);
  ASSERT_EQ(mesh.vertex_colours.size(), mesh.vertices_W.size());
  for (std::size_t i = 0; i < cloud.elements.size(); ++i) {
    const MapElement& e = cloud.elements[i];
    for (int k = 1; k <= 6; ++k) {
      const Eigen::Vector3f d = mesh.vertices_W[i * 7 + k] - e.p_W;
      EXPECT_NEAR(d.norm(), e.radius_m, 1e-5) << "corner on the disc rim";
      EXPECT_NEAR(d.dot(e.n_W), 0.0f, 1e-5) << "corner in the surfel plane";
    }
    const Eigen::Vector3i& t = mesh.triangles[i * 6];
    const Eigen::Vector3f face_n = (mesh.vertices_W[t[1]] - mesh.vertices_W[t[0]])
                                       .cross(mesh.vertices_W[t[2]] - mesh.vertices_W[t[0]]);
    EXPECT_GT(face_n.dot(e.n_W), 0.0f) << "triangles wound counter-clockwise about the normal";
  }
  testing::TempDir dir;
  const auto path = dir / "discs.ply";
  WriteMeshPly(path, mesh);
  const std::string header = Header(path);
  EXPECT_NE(header.find("element vertex 140"), std::string::npos);
  EXPECT_NE(header.find("element face 120\nproperty list uchar int vertex_indices"),
            std::string::npos);
  // vertex: 3 floats + 3 uchar + ushort = 17 bytes; face: 1 + 3·4 = 13 bytes.
  EXPECT_EQ(std::filesystem::file_size(path), header.size() + 140 * 17 + 120 * 13);
  MapMesh broken = mesh;
  broken.triangles.back()[2] = 100000;
  EXPECT_THROW(WriteMeshPly(dir / "broken.ply", broken), InputError);
  EXPECT_FALSE(std::filesystem::exists(dir / "broken.ply"));
}

}  // namespace
}  // namespace reefmap
