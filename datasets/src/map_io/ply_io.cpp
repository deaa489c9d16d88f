#include "reefmap/datasets/map_io/ply_io.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "map_io/atomic_write.h"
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

enum class PlyType { kInt8, kUInt8, kInt16, kUInt16, kInt32, kUInt32, kFloat32, kFloat64 };

bool ParsePlyType(const std::string& name, PlyType* type, int* size) {
  static const struct {
    const char* names[2];
    PlyType type;
    int size;
  } kTypes[] = {
      {{"char", "int8"}, PlyType::kInt8, 1},        {{"uchar", "uint8"}, PlyType::kUInt8, 1},
      {{"short", "int16"}, PlyType::kInt16, 2},     {{"ushort", "uint16"}, PlyType::kUInt16, 2},
      {{"int", "int32"}, PlyType::kInt32, 4},       {{"uint", "uint32"}, PlyType::kUInt32, 4},
      {{"float", "float32"}, PlyType::kFloat32, 4}, {{"double", "float64"}, PlyType::kFloat64, 8}};
  for (const auto& t : kTypes) {
    if (name == t.names[0] || name == t.names[1]) {
      *type = t.type;
      *size = t.size;
      return true;
    }
  }
  return false;
}

// Value of a little-endian scalar of `size` bytes.
double DecodeLe(const unsigned char* p, PlyType type, int size) {
  std::uint64_t v = 0;
  for (int i = 0; i < size; ++i) v |= static_cast<std::uint64_t>(p[i]) << (8 * i);
  switch (type) {
    case PlyType::kInt8:
      return static_cast<std::int8_t>(v);
    case PlyType::kUInt8:
      return static_cast<std::uint8_t>(v);
    case PlyType::kInt16:
      return static_cast<std::int16_t>(v);
    case PlyType::kUInt16:
      return static_cast<std::uint16_t>(v);
    case PlyType::kInt32:
      return static_cast<std::int32_t>(v);
    case PlyType::kUInt32:
      return static_cast<std::uint32_t>(v);
    case PlyType::kFloat32: {
      const auto u = static_cast<std::uint32_t>(v);
      float f;
      std::memcpy(&f, &u, 4);
      return f;
    }
    case PlyType::kFloat64: {
      double d;
      std::memcpy(&d, &v, 8);
      return d;
    }
  }
  return 0.0;
}

// Where a vertex property goes in MapElement.
enum class Field {
  kSkip,
  kX,
  kY,
  kZ,
  kNx,
  kNy,
  kNz,
  kRadius,
  kLabel,
  kConfidence,
  kEntropy,
  kWeight,
  kR,
  kG,
  kB
};

Field FieldOf(const std::string& name) {
  static const std::pair<const char*, Field> kNames[] = {{"x", Field::kX},
                                                         {"y", Field::kY},
                                                         {"z", Field::kZ},
                                                         {"nx", Field::kNx},
                                                         {"ny", Field::kNy},
                                                         {"nz", Field::kNz},
                                                         {"radius", Field::kRadius},
                                                         {"label", Field::kLabel},
                                                         {"confidence", Field::kConfidence},
                                                         {"entropy", Field::kEntropy},
                                                         {"weight", Field::kWeight},
                                                         {"red", Field::kR},
                                                         {"green", Field::kG},
                                                         {"blue", Field::kB},
                                                         {"r", Field::kR},
                                                         {"g", Field::kG},
                                                         {"b", Field::kB}};
  for (const auto& [n, f] : kNames) {
    if (name == n) return f;
  }
  return Field::kSkip;
}

void Assign(Field field, double v, MapElement* e) {
  switch (field) {
    case Field::kSkip:
      break;
    case Field::kX:
      e->p_W.x() = static_cast<float>(v);
      break;
    case Field::kY:
      e->p_W.y() = static_cast<float>(v);
      break;
    case Field::kZ:
      e->p_W.z() = static_cast<float>(v);
      break;
    case Field::kNx:
      e->n_W.x() = static_cast<float>(v);
      break;
    case Field::kNy:
      e->n_W.y() = static_cast<float>(v);
      break;
    case Field::kNz:
      e->n_W.z() = static_cast<float>(v);
      break;
    case Field::kRadius:
      e->radius_m = static_cast<float>(v);
      break;
    case Field::kLabel:
      e->label = static_cast<std::uint16_t>(v);
      break;
    case Field::kConfidence:
      e->confidence = static_cast<float>(v);
      break;
    case Field::kEntropy:
      e->entropy = static_cast<float>(v);
      break;
    case Field::kWeight:
      e->weight = static_cast<float>(v);
      break;
    case Field::kR:
      e->r = static_cast<std::uint8_t>(v);
      break;
    case Field::kG:
      e->g = static_cast<std::uint8_t>(v);
      break;
    case Field::kB:
      e->b = static_cast<std::uint8_t>(v);
      break;
  }
}

}  // namespace

void WriteCloudPly(const std::filesystem::path& path, const MapCloud& cloud) {
  std::ostringstream header;
  header << "ply\nformat binary_little_endian 1.0\ncomment reefmap map cloud, world frame, metres\n"
         << "element vertex " << cloud.elements.size() << "\n";
  for (const char* p : {"x", "y", "z", "nx", "ny", "nz", "radius"}) {
    header << "property float " << p << "\n";
  }
  header << "property ushort label\n";
  for (const char* p : {"confidence", "entropy", "weight"})
    header << "property float " << p << "\n";
  header << "property uchar red\nproperty uchar green\nproperty uchar blue\nend_header\n";

  LeWriter body;
  body.Reserve(cloud.elements.size() * 45);
  for (const MapElement& e : cloud.elements) {
    for (int i = 0; i < 3; ++i) body.F32(e.p_W[i]);
    for (int i = 0; i < 3; ++i) body.F32(e.n_W[i]);
    body.F32(e.radius_m);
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
  const std::string name = path.string();
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(name + ": cannot open");
  std::string line;
  const auto next_line = [&]() {
    if (!std::getline(in, line)) return false;
    if (!line.empty() && line.back() == '\r') line.pop_back();  // headers written on Windows
    return true;
  };
  if (!next_line() || line != "ply") throw InputError(name + ": not a PLY file");

  struct Property {
    PlyType type;
    int size;
    Field field;
  };
  std::vector<Property> vertex_properties;
  std::size_t num_vertices = 0;
  bool in_vertex = false, seen_vertex = false, seen_format = false;
  while (true) {
    if (!next_line()) throw InputError(name + ": header has no end_header");
    std::istringstream ls(line);
    std::string word;
    ls >> word;
    if (word == "end_header") break;
    if (word == "format") {
      std::string format;
      ls >> format;
      if (format != "binary_little_endian") {
        throw InputError(name + ": PLY format '" + QuoteBytes(format) +
                         "' is not supported "
                         "(binary_little_endian only)");
      }
      seen_format = true;
    } else if (word == "element") {
      std::string element;
      std::size_t count = 0;
      if (!(ls >> element >> count)) throw InputError(name + ": bad element line '" + QuoteBytes(line) + "'");
      // Elements after `vertex` are not needed; elements before it would have to be skipped.
      if (element == "vertex") {
        if (seen_vertex) throw InputError(name + ": two vertex elements");
        in_vertex = seen_vertex = true;
        num_vertices = count;
      } else {
        if (!seen_vertex && count > 0) {
          throw InputError(name + ": element '" + QuoteBytes(element) + "' before vertex is not supported");
        }
        in_vertex = false;
      }
    } else if (word == "property" && in_vertex) {
      std::string type_name, prop;
      ls >> type_name >> prop;
      Property p;
      if (type_name == "list" || !ParsePlyType(type_name, &p.type, &p.size)) {
        throw InputError(name + ": vertex property '" + QuoteBytes(line) + "' is not a supported scalar");
      }
      p.field = FieldOf(prop);
      vertex_properties.push_back(p);
    }
  }
  if (!seen_format) throw InputError(name + ": header has no format line");
  if (!seen_vertex) throw InputError(name + ": no vertex element");

  std::size_t stride = 0;
  for (const Property& p : vertex_properties) stride += p.size;
  std::vector<unsigned char> data(stride * num_vertices);
  in.read(reinterpret_cast<char*>(data.data()), static_cast<std::streamsize>(data.size()));
  if (static_cast<std::size_t>(in.gcount()) != data.size()) {
    throw InputError(name + ": truncated, expected " + std::to_string(num_vertices) +
                     " vertices of " + std::to_string(stride) + " bytes");
  }
  MapCloud cloud;
  cloud.elements.resize(num_vertices);
  const unsigned char* p = data.data();
  for (MapElement& e : cloud.elements) {
    for (const Property& prop : vertex_properties) {
      Assign(prop.field, DecodeLe(p, prop.type, prop.size), &e);
      p += prop.size;
    }
    e.area_m2 = static_cast<float>(M_PI) * e.radius_m * e.radius_m;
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
