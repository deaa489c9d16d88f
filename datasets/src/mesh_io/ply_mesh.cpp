#include "reefmap/datasets/mesh_io/ply_mesh.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "reefmap/datasets/io/quoted_bytes.h"

namespace reefmap {
namespace {

struct Property {
  std::string name;
  std::string type;        // scalar type, or the index type of a list
  std::string count_type;  // non-empty for list properties
};

struct Element {
  std::string name;
  std::size_t count = 0;
  std::vector<Property> properties;
};

int ScalarSize(const std::string& type) {
  if (type == "char" || type == "uchar" || type == "int8" || type == "uint8") return 1;
  if (type == "short" || type == "ushort" || type == "int16" || type == "uint16") return 2;
  if (type == "int" || type == "uint" || type == "int32" || type == "uint32" ||
      type == "float" || type == "float32") return 4;
  if (type == "double" || type == "float64") return 8;
  return 0;
}

// Reads one little-endian scalar of `type` as double (x86 and ARM are little-endian hosts).
double ReadScalar(const char* p, const std::string& type) {
  auto get = [p](auto v) { std::memcpy(&v, p, sizeof(v)); return static_cast<double>(v); };
  if (type == "char" || type == "int8") return get(std::int8_t{});
  if (type == "uchar" || type == "uint8") return get(std::uint8_t{});
  if (type == "short" || type == "int16") return get(std::int16_t{});
  if (type == "ushort" || type == "uint16") return get(std::uint16_t{});
  if (type == "int" || type == "int32") return get(std::int32_t{});
  if (type == "uint" || type == "uint32") return get(std::uint32_t{});
  if (type == "float" || type == "float32") return get(float{});
  return get(double{});
}

template <class T>
void Put(std::string* out, T value) {
  out->append(reinterpret_cast<const char*>(&value), sizeof(T));
}

}  // namespace

void WritePlyMesh(const Scene& scene, const std::filesystem::path& path) {
  const TriangleMesh& mesh = scene.mesh;
  mesh.Validate().WithContext("PLY '" + path.string() + "': ").ThrowIfError();
  std::ostringstream header;
  header << "ply\nformat binary_little_endian 1.0\n"
         << "comment reefmap ground-truth mesh: per-face class_id, instance_id, colour\n";
  for (const ClassInfo& c : scene.classes.classes()) {
    header << "comment class " << c.id << ' ' << c.name << ' ' << int(c.r) << ' ' << int(c.g)
           << ' ' << int(c.b) << '\n';
  }
  header << "element vertex " << mesh.num_vertices() << "\n"
         << "property float x\nproperty float y\nproperty float z\n"
         << "element face " << mesh.num_triangles() << "\n"
         << "property list uchar int vertex_indices\nproperty ushort class_id\n"
         << "property ushort instance_id\nproperty uchar red\nproperty uchar green\n"
         << "property uchar blue\nend_header\n";
  std::string body;
  body.reserve(mesh.num_vertices() * 12 + mesh.num_triangles() * 20);
  for (const Eigen::Vector3f& v : mesh.vertices) {
    for (int k = 0; k < 3; ++k) Put(&body, v[k]);
  }
  for (std::size_t i = 0; i < mesh.num_triangles(); ++i) {
    Put(&body, std::uint8_t{3});
    for (int k = 0; k < 3; ++k) Put(&body, static_cast<std::int32_t>(mesh.triangles[i][k]));
    Put(&body, mesh.class_ids[i]);
    Put(&body, mesh.instance_ids[i]);
    for (int k = 0; k < 3; ++k) Put(&body, mesh.colors[i][k]);
  }
  std::ofstream file(path, std::ios::binary | std::ios::trunc);
  file << header.str();
  file.write(body.data(), static_cast<std::streamsize>(body.size()));
  file.flush();
  if (!file) throw InputError("PLY '" + path.string() + "': cannot write (is the disk full?)");
}

namespace {

// Parses the header of `file` (positioned at the start) up to end_header; classes from
// "comment class" lines go to `classes`.
std::vector<Element> ReadHeader(std::ifstream& file, const std::string& where, ClassList* classes) {
  std::string line;
  std::getline(file, line);
  if (line != "ply" && line != "ply\r") throw InputError(where + ": not a PLY file");
  std::vector<Element> elements;
  int line_number = 1;
  while (std::getline(file, line)) {
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream in(line);
    std::string keyword;
    in >> keyword;
    const std::string at = where + " header line " + std::to_string(line_number);
    if (keyword == "end_header") return elements;
    if (keyword == "format") {
      std::string format;
      in >> format;
      if (format != "binary_little_endian") {
        throw InputError(at + ": format '" + QuoteBytes(format) + "' unsupported (binary_little_endian only)");
      }
    } else if (keyword == "comment") {
      std::string tag, name;
      long id, r, g, b;
      if (in >> tag && tag == "class" && in >> id >> name >> r >> g >> b) {
        if (id < 0 || id >= kUnknownClassId || r < 0 || r > 255 || g < 0 || g > 255 || b < 0 || b > 255) {
          throw InputError(at + ": class comment needs an id in [0, 65534] and colours in [0, 255]");
        }
        if (classes->ContainsId(static_cast<std::uint16_t>(id))) {
          throw InputError(at + ": class id " + std::to_string(id) + " is listed twice");
        }
        classes->Add({static_cast<std::uint16_t>(id), name, static_cast<std::uint8_t>(r),
                      static_cast<std::uint8_t>(g), static_cast<std::uint8_t>(b)});
      }
    } else if (keyword == "element") {
      Element e;
      if (!(in >> e.name >> e.count)) throw InputError(at + ": malformed element line");
      elements.push_back(e);
    } else if (keyword == "property") {
      if (elements.empty()) throw InputError(at + ": property before any element");
      Property p;
      std::string type;
      in >> type;
      if (type == "list") in >> p.count_type >> p.type;
      else p.type = type;
      in >> p.name;
      if (ScalarSize(p.type) == 0 || (!p.count_type.empty() && ScalarSize(p.count_type) == 0)) {
        throw InputError(at + ": unknown property type in '" + QuoteBytes(line) + "'");
      }
      elements.back().properties.push_back(p);
    } else if (keyword != "obj_info" && !keyword.empty()) {
      throw InputError(at + ": unexpected '" + QuoteBytes(keyword) + "'");
    }
  }
  throw InputError(where + ": header has no end_header");
}

// `value` as an integer in [lo, hi], or nullopt (NaN, infinite, fractional or out of range).
std::optional<long long> AsInteger(double value, long long lo, long long hi) {
  if (!(value >= static_cast<double>(lo) && value <= static_cast<double>(hi))) return std::nullopt;
  if (std::floor(value) != value) return std::nullopt;
  return static_cast<long long>(value);
}

// Opens `path`, reads its header and checks that the element counts fit the file's size (each
// entry takes at least its fixed-size properties' bytes): a damaged count fails here, not as an
// allocation of billions of entries. Leaves `file` at the first byte of the body.
std::vector<Element> OpenChecked(const std::filesystem::path& path, const std::string& where,
                                 std::ifstream* file, ClassList* classes) {
  file->open(path, std::ios::binary);
  if (!*file) throw InputError(where + ": cannot open");
  std::vector<Element> elements = ReadHeader(*file, where, classes);
  const std::streamoff body_start = file->tellg();
  file->seekg(0, std::ios::end);
  const auto body_bytes = static_cast<std::size_t>(file->tellg() - body_start);
  file->seekg(body_start);
  std::size_t needed = 0;
  for (const Element& e : elements) {
    std::size_t fixed = 0;
    for (const Property& p : e.properties) {
      fixed += static_cast<std::size_t>(p.count_type.empty() ? ScalarSize(p.type) : ScalarSize(p.count_type));
    }
    if (fixed == 0 && e.count > 0) {
      // Entries of no bytes: any count fits the file, and reading them would only loop.
      throw InputError(where + ": element '" + QuoteBytes(e.name) + "' claims " +
                       std::to_string(e.count) + " entries but has no properties");
    }
    if (fixed > 0 && e.count > (body_bytes - std::min(needed, body_bytes)) / fixed) {
      throw InputError(where + ": element '" + QuoteBytes(e.name) + "' claims " +
                       std::to_string(e.count) + " entries, more than the file's " +
                       std::to_string(body_bytes) + " bytes of data hold (truncated or damaged)");
    }
    needed += fixed * e.count;
  }
  return elements;
}

}  // namespace

void CheckPlyMeshFile(const std::filesystem::path& path) {
  std::ifstream file;
  ClassList classes;
  OpenChecked(path, "PLY '" + path.string() + "'", &file, &classes);
}

Scene ReadPlyMesh(const std::filesystem::path& path) {
  const std::string where = "PLY '" + path.string() + "'";
  std::ifstream file;
  Scene scene;
  const std::vector<Element> elements = OpenChecked(path, where, &file, &scene.classes);

  std::vector<char> record;
  for (const Element& e : elements) {
    const bool is_vertex = e.name == "vertex", is_face = e.name == "face";
    for (std::size_t i = 0; i < e.count; ++i) {
      Eigen::Vector3f position = Eigen::Vector3f::Zero();
      Eigen::Vector3i triangle(-1, -1, -1);
      std::uint16_t class_id = kUnknownClassId, instance_id = kNoInstanceId;
      Rgb8 color{200, 200, 200};
      for (const Property& p : e.properties) {
        const int size = ScalarSize(p.type);
        if (!p.count_type.empty()) {
          char count_bytes[8];
          if (!file.read(count_bytes, ScalarSize(p.count_type))) break;
          const auto count_value = AsInteger(ReadScalar(count_bytes, p.count_type), 0, 1 << 20);
          if (!count_value) {
            throw InputError(where + ": element '" + QuoteBytes(e.name) + "' " + std::to_string(i) +
                             ": list length out of range");
          }
          const auto count = static_cast<std::size_t>(*count_value);
          record.resize(count * static_cast<std::size_t>(size));
          if (!file.read(record.data(), static_cast<std::streamsize>(record.size()))) break;
          if (is_face && (p.name == "vertex_indices" || p.name == "vertex_index")) {
            if (count != 3) {
              throw InputError(where + ": face " + std::to_string(i) + " has " +
                               std::to_string(count) + " vertices (triangles only)");
            }
            for (int k = 0; k < 3; ++k) {
              const auto index = AsInteger(ReadScalar(record.data() + k * size, p.type), 0,
                                           std::numeric_limits<int>::max());
              if (!index) {
                throw InputError(where + ": face " + std::to_string(i) + " has a vertex index out of range");
              }
              triangle[k] = static_cast<int>(*index);
            }
          }
          continue;
        }
        char bytes[8];
        if (!file.read(bytes, size)) break;
        const double value = ReadScalar(bytes, p.type);
        if (is_vertex) {
          if (!std::isfinite(value) || std::abs(value) > 1e30) {
            throw InputError(where + ": vertex " + std::to_string(i) + " has a non-finite coordinate");
          }
          if (p.name == "x") position.x() = static_cast<float>(value);
          if (p.name == "y") position.y() = static_cast<float>(value);
          if (p.name == "z") position.z() = static_cast<float>(value);
        } else if (is_face) {
          const bool colour = p.name == "red" || p.name == "green" || p.name == "blue";
          if (colour || p.name == "class_id" || p.name == "instance_id") {
            const auto v = AsInteger(value, 0, colour ? 255 : 65535);
            if (!v) {
              throw InputError(where + ": face " + std::to_string(i) + ": " + p.name + " " +
                               std::to_string(value) + " is out of range");
            }
            if (p.name == "class_id") class_id = static_cast<std::uint16_t>(*v);
            if (p.name == "instance_id") instance_id = static_cast<std::uint16_t>(*v);
            if (p.name == "red") color[0] = static_cast<std::uint8_t>(*v);
            if (p.name == "green") color[1] = static_cast<std::uint8_t>(*v);
            if (p.name == "blue") color[2] = static_cast<std::uint8_t>(*v);
          }
        }
      }
      if (!file) {
        throw InputError(where + ": file ends inside element '" + e.name + "' " +
                         std::to_string(i) + " of " + std::to_string(e.count));
      }
      if (is_vertex) scene.mesh.vertices.push_back(position);
      if (is_face) scene.mesh.AddTriangle(triangle, class_id, instance_id, color);
    }
  }
  scene.mesh.Validate().WithContext(where + ": ").ThrowIfError();
  return scene;
}

}  // namespace reefmap
