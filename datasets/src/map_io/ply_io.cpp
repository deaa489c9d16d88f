#include "reefmap/datasets/map_io/ply_io.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "map_io/atomic_write.h"
#include "reefmap/datasets/map_io/ply_reader.h"
#include "reefmap/core/status.h"
#include "reefmap/datasets/io/quoted_bytes.h"

namespace reefmap {
namespace {

// Explicit little-endian encoding, independent of the host byte order.
class LeWriter {
 public:
  void U8(std::uint8_t v) { bytes_.push_back(static_cast<char>(v)); }
  void U16(std::uint16_t v) {
    for (int i = 0; i < 2; ++i) bytes_.push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
  }
  void U32(std::uint32_t v) {
    for (int i = 0; i < 4; ++i) bytes_.push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
  }
  void F32(float f) {
    std::uint32_t v;
    std::memcpy(&v, &f, 4);
    U32(v);
  }
  void Reserve(std::size_t n) { bytes_.reserve(n); }
  const std::vector<char>& bytes() const { return bytes_; }

 private:
  std::vector<char> bytes_;
};

void WriteFile(const std::filesystem::path& path, const std::string& header,
               const std::vector<char>& body) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw InputError(path.string() + ": cannot open for writing");
  out.write(header.data(), static_cast<std::streamsize>(header.size()));
  out.write(body.data(), static_cast<std::streamsize>(body.size()));
  out.close();
  if (!out) throw InputError(path.string() + ": write failed (disk full?)");
}

}  // namespace

void WriteCloudPly(const std::filesystem::path& path, const MapCloud& cloud) {
  std::ostringstream header;
  header << "ply\nformat binary_little_endian 1.0\ncomment reefmap map cloud, world frame, metres\n"
         << "element vertex " << cloud.elements.size() << "\n";
  for (const char* p : {"x", "y", "z", "nx", "ny", "nz", "radius", "area"}) {
    header << "property float " << p << "\n";
  }
  header << "property ushort label\n";
  for (const char* p : {"confidence", "entropy", "weight"})
    header << "property float " << p << "\n";
  header << "property uchar red\nproperty uchar green\nproperty uchar blue\nend_header\n";

  LeWriter body;
  body.Reserve(cloud.elements.size() * 49);
  for (const MapElement& e : cloud.elements) {
    for (int i = 0; i < 3; ++i) body.F32(e.p_W[i]);
    for (int i = 0; i < 3; ++i) body.F32(e.n_W[i]);
    body.F32(e.radius_m);
    body.F32(e.area_m2);
    body.U16(e.label);
    body.F32(e.confidence);
    body.F32(e.entropy);
    body.F32(e.weight);
    body.U8(e.r);
    body.U8(e.g);
    body.U8(e.b);
  }
  map_io::WriteAtomically(
      path, [&](const std::filesystem::path& tmp) { WriteFile(tmp, header.str(), body.bytes()); });
}

MapCloud ReadCloudPly(const std::filesystem::path& path) {
  const PlyFile ply = ReadPlyFile(path);
  const PlyElement* vertex = ply.Find("vertex");
  if (vertex == nullptr) throw InputError(path.string() + ": no vertex element");
  // Property names → MapElement fields; the first name found wins.
  const auto column = [&](std::initializer_list<const char*> names) -> const std::vector<double>* {
    for (const char* n : names) {
      const PlyProperty* p = vertex->Find(n);
      if (p == nullptr) continue;
      if (p->is_list()) throw InputError(path.string() + ": vertex property '" + n + "' is a list");
      return &p->values;
    }
    return nullptr;
  };
  const std::vector<double>* x = column({"x"});
  const std::vector<double>* y = column({"y"});
  const std::vector<double>* z = column({"z"});
  const std::vector<double>* nx = column({"nx", "normal_x"});
  const std::vector<double>* ny = column({"ny", "normal_y"});
  const std::vector<double>* nz = column({"nz", "normal_z"});
  const std::vector<double>* radius = column({"radius"});
  const std::vector<double>* area = column({"area"});
  const std::vector<double>* label = column({"label"});
  const std::vector<double>* confidence = column({"confidence"});
  const std::vector<double>* entropy = column({"entropy"});
  const std::vector<double>* weight = column({"weight"});
  const std::vector<double>* red = column({"red", "r"});
  const std::vector<double>* green = column({"green", "g"});
  const std::vector<double>* blue = column({"blue", "b"});
  const auto f = [](const std::vector<double>* c, std::size_t i, float fallback) {
    return c ? static_cast<float>((*c)[i]) : fallback;
  };
  MapCloud cloud;
  cloud.elements.resize(vertex->count);
  for (std::size_t i = 0; i < vertex->count; ++i) {
    MapElement& e = cloud.elements[i];
    e.p_W = Eigen::Vector3f(f(x, i, 0.0f), f(y, i, 0.0f), f(z, i, 0.0f));
    e.n_W = Eigen::Vector3f(f(nx, i, 0.0f), f(ny, i, 0.0f), f(nz, i, 0.0f));
    e.radius_m = f(radius, i, 0.0f);
    e.area_m2 = area ? f(area, i, 0.0f) : static_cast<float>(M_PI) * e.radius_m * e.radius_m;
    if (label) e.label = static_cast<std::uint16_t>((*label)[i]);
    e.confidence = f(confidence, i, 0.0f);
    e.entropy = f(entropy, i, 0.0f);
    e.weight = f(weight, i, 0.0f);
    if (red) e.r = static_cast<std::uint8_t>((*red)[i]);
    if (green) e.g = static_cast<std::uint8_t>((*green)[i]);
    if (blue) e.b = static_cast<std::uint8_t>((*blue)[i]);
  }
  return cloud;
}

void WriteMeshPly(const std::filesystem::path& path, const MapMesh& mesh) {
  const std::size_t nv = mesh.vertices_W.size();
  const bool colours = mesh.vertex_colours.size() == nv && nv > 0;
  const bool labels = mesh.vertex_labels.size() == nv && nv > 0;
  std::ostringstream header;
  header << "ply\nformat binary_little_endian 1.0\ncomment reefmap map mesh, world frame, metres\n"
         << "element vertex " << nv << "\nproperty float x\nproperty float y\nproperty float z\n";
  if (colours) header << "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  if (labels) header << "property ushort label\n";
  header << "element face " << mesh.triangles.size()
         << "\nproperty list uchar int vertex_indices\nend_header\n";

  LeWriter body;
  body.Reserve(nv * 17 + mesh.triangles.size() * 13);
  for (std::size_t i = 0; i < nv; ++i) {
    for (int k = 0; k < 3; ++k) body.F32(mesh.vertices_W[i][k]);
    if (colours) {
      for (int k = 0; k < 3; ++k) body.U8(mesh.vertex_colours[i][k]);
    }
    if (labels) body.U16(mesh.vertex_labels[i]);
  }
  for (const Eigen::Vector3i& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) {
      if (t[k] < 0 || static_cast<std::size_t>(t[k]) >= nv) {
        throw InputError(path.string() + ": triangle refers to vertex " + std::to_string(t[k]) +
                         " of " + std::to_string(nv));
      }
    }
    body.U8(3);
    for (int k = 0; k < 3; ++k) body.U32(static_cast<std::uint32_t>(t[k]));
  }
  map_io::WriteAtomically(
      path, [&](const std::filesystem::path& tmp) { WriteFile(tmp, header.str(), body.bytes()); });
}

}  // namespace reefmap
