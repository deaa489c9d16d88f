#include "reefmap/datasets/mesh_io/ply_mesh.h"

#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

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
  if (!file) throw InputError("PLY '" + path.string() + "': cannot write");
}

Scene ReadPlyMesh(const std::filesystem::path& path) {
  const std::string where = "PLY '" + path.string() + "'";
  std::ifstream file(path, std::ios::binary);
  if (!file) throw InputError(where + ": cannot open");
  std::string line;
  std::getline(file, line);
  if (line != "ply" && line != "ply\r") throw InputError(where + ": not a PLY file");

  Scene scene;
  std::vector<Element> elements;
  int line_number = 1;
  while (std::getline(file, line)) {
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream in(line);
    std::string keyword;
    in >> keyword;
    const std::string at = where + " header line " + std::to_string(line_number);
    if (keyword == "end_header") break;
    if (keyword == "format") {
      std::string format;
      in >> format;
      if (format != "binary_little_endian") {
        throw InputError(at + ": format '" + format + "' unsupported (binary_little_endian only)");
      }
    } else if (keyword == "comment") {
      std::string tag, name;
      int id, r, g, b;
      if (in >> tag && tag == "class" && in >> id >> name >> r >> g >> b) {
        scene.classes.Add({static_cast<std::uint16_t>(id), name, static_cast<std::uint8_t>(r),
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
        throw InputError(at + ": unknown property type in '" + line + "'");
      }
      elements.back().properties.push_back(p);
    } else if (keyword != "obj_info" && !keyword.empty()) {
      throw InputError(at + ": unexpected '" + keyword + "'");
    }
  }
  if (!file) throw InputError(where + ": header has no end_header");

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
          const auto count = static_cast<std::size_t>(ReadScalar(count_bytes, p.count_type));
          record.resize(count * size);
          if (!file.read(record.data(), static_cast<std::streamsize>(record.size()))) break;
          if (is_face && (p.name == "vertex_indices" || p.name == "vertex_index")) {
            if (count != 3) {
              throw InputError(where + ": face " + std::to_string(i) + " has " +
                               std::to_string(count) + " vertices (triangles only)");
            }
            for (int k = 0; k < 3; ++k) {
              triangle[k] = static_cast<int>(ReadScalar(record.data() + k * size, p.type));
            }
          }
          continue;
        }
        char bytes[8];
        if (!file.read(bytes, size)) break;
        const double value = ReadScalar(bytes, p.type);
        if (is_vertex) {
          if (p.name == "x") position.x() = static_cast<float>(value);
          if (p.name == "y") position.y() = static_cast<float>(value);
          if (p.name == "z") position.z() = static_cast<float>(value);
        } else if (is_face) {
          if (p.name == "class_id") class_id = static_cast<std::uint16_t>(value);
          if (p.name == "instance_id") instance_id = static_cast<std::uint16_t>(value);
          if (p.name == "red") color[0] = static_cast<std::uint8_t>(value);
          if (p.name == "green") color[1] = static_cast<std::uint8_t>(value);
          if (p.name == "blue") color[2] = static_cast<std::uint8_t>(value);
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
