#include "reefmap/datasets/map_io/map_file.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <fstream>
#include <memory>
#include <set>
#include <sstream>
#include <type_traits>

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <octomap/AbstractOcTree.h>
#include <octomap/ColorOcTree.h>
#include <octomap/OcTree.h>
#include <octomap/OcTreeStamped.h>
#include <pcl/PCLPointCloud2.h>
#include <pcl/io/pcd_io.h>
#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_types.h>

#include "reefmap/core/status.h"
#include "reefmap/datasets/map_io/ply_reader.h"

namespace reefmap {
namespace fs = std::filesystem;

namespace {

// Named columns of per-point values (one value per point each), what PLY vertices and PCD
// fields both become.
struct Columns {
  std::size_t count = 0;
  std::vector<std::pair<std::string, const std::vector<double>*>> columns;

  const std::vector<double>* Find(const std::string& name) const {
    for (const auto& [n, c] : columns) {
      if (n == name) return c;
    }
    return nullptr;
  }
};

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string Vec(double x, double y, double z) {
  std::ostringstream s;
  s << "(" << x << ", " << y << ", " << z << ")";
  return s.str();
}

// Takes the first of `names` present in `columns` as a used field.
struct FieldPicker {
  const Columns& columns;
  MapFile* out;
  std::string prefix;  // how fields_found/ignored name this element's fields ("", "face ")
  std::set<std::string> used;

  const std::vector<double>* Use(const std::string& name) {
    const std::vector<double>* c = columns.Find(name);
    if (c != nullptr) {
      used.insert(name);
      out->fields_found.push_back(prefix + name);
    }
    return c;
  }
  const std::vector<double>* Pick(std::initializer_list<const char*> names) {
    for (const char* n : names) {
      if (const std::vector<double>* c = Use(n)) return c;
    }
    return nullptr;
  }
  void ListIgnored() {
    for (const auto& [name, c] : columns.columns) {
      if (used.count(name) == 0) out->fields_ignored.push_back(prefix + name);
    }
  }
};

// The name of the label column of `columns`: options.label_field if present, else the first
// default name present; empty when there is none.
std::string LabelColumn(const Columns& columns, const MapFileOptions& options) {
  if (!options.label_field.empty()) {
    return columns.Find(options.label_field) ? options.label_field : std::string();
  }
  for (const std::string& n : DefaultLabelFieldNames()) {
    if (columns.Find(n)) return n;
  }
  return {};
}

[[noreturn]] void NoLabelField(const std::string& where, const std::string& field,
                               const std::vector<const Columns*>& elements) {
  std::string have;
  for (const Columns* c : elements) {
    for (const auto& [n, col] : c->columns) have += (have.empty() ? "" : ", ") + n;
  }
  throw InputError(where + ": no field '" + field + "' for labels (fields: " + have + ")");
}

void CheckLabels(const std::vector<double>& labels, const std::string& where, const char* what) {
  for (std::size_t i = 0; i < labels.size(); ++i) {
    const double v = labels[i];
    if (!(v >= 0.0) || v != std::floor(v) || v > 4294967295.0) {
      throw InputError(where + ": " + what + " " + std::to_string(i) + " has label " +
                       std::to_string(v) + ", not a whole number ≥ 0");
    }
  }
}

// Points (with optional normals, radius, area, colour, labels, confidence, entropy, weight).
void CloudFromColumns(const Columns& columns, const MapFileOptions& options,
                      const std::string& where, MapFile* out) {
  FieldPicker picker{columns, out, "", {}};
  const auto* x = picker.Pick({"x"});
  const auto* y = picker.Pick({"y"});
  const auto* z = picker.Pick({"z"});
  if (!x || !y || !z) throw InputError(where + ": the points have no x, y and z fields");
  const auto* nx = picker.Pick({"nx", "normal_x"});
  const auto* ny = picker.Pick({"ny", "normal_y"});
  const auto* nz = picker.Pick({"nz", "normal_z"});
  if ((nx || ny || nz) && !(nx && ny && nz)) {
    throw InputError(where + ": normals need all three of nx ny nz (or normal_x normal_y normal_z)");
  }
  const auto* radius = picker.Pick({"radius"});
  const auto* area = picker.Pick({"area"});
  const auto* red = picker.Pick({"red", "r", "diffuse_red"});
  const auto* green = picker.Pick({"green", "g", "diffuse_green"});
  const auto* blue = picker.Pick({"blue", "b", "diffuse_blue"});
  const auto* confidence = picker.Pick({"confidence"});
  const auto* entropy = picker.Pick({"entropy"});
  const auto* weight = picker.Pick({"weight"});
  const std::string label_column = LabelColumn(columns, options);
  if (label_column.empty() && !options.label_field.empty()) {
    NoLabelField(where, options.label_field, {&columns});
  }
  const auto* labels = label_column.empty() ? nullptr : picker.Use(label_column);
  out->label_field = label_column;
  picker.ListIgnored();
  out->has_normals = nx != nullptr;
  out->has_radius = radius != nullptr;
  out->has_area = area != nullptr;
  out->has_colour = red && green && blue;

  const std::size_t n = columns.count;
  out->cloud.elements.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    MapElement& e = out->cloud.elements[i];
    const Eigen::Vector3d p((*x)[i], (*y)[i], (*z)[i]);
    if (!p.allFinite()) {
      throw InputError(where + ": point " + std::to_string(i) + " has a non-finite coordinate " +
                       Vec(p.x(), p.y(), p.z()));
    }
    e.p_W = p.cast<float>();
    if (nx) {
      const Eigen::Vector3d normal((*nx)[i], (*ny)[i], (*nz)[i]);
      if (!normal.allFinite()) {
        throw InputError(where + ": point " + std::to_string(i) + " has a non-finite normal " +
                         Vec(normal.x(), normal.y(), normal.z()));
      }
      // A zero normal is "no normal" (the point is a ball or a bare point); unit normals are
      // kept as written (a map's own file reproduces it exactly), others normalised.
      const double norm = normal.norm();
      if (std::abs(norm - 1.0) <= 1e-3) {
        e.n_W = normal.cast<float>();
      } else if (norm > 0.0) {
        e.n_W = (normal / norm).cast<float>();
      }
    }
    if (radius) {
      const double r = (*radius)[i];
      if (!(r >= 0.0) || !std::isfinite(r)) {
        throw InputError(where + ": point " + std::to_string(i) + " has radius " +
                         std::to_string(r) + " (must be finite and ≥ 0)");
      }
      e.radius_m = static_cast<float>(r);
      e.area_m2 = static_cast<float>(M_PI) * e.radius_m * e.radius_m;
    }
    if (area) {
      const double a = (*area)[i];
      if (!(a >= 0.0) || !std::isfinite(a)) {
        throw InputError(where + ": point " + std::to_string(i) + " has area " +
                         std::to_string(a) + " (must be finite and ≥ 0)");
      }
      e.area_m2 = static_cast<float>(a);
    }
    if (out->has_colour) {
      e.r = static_cast<std::uint8_t>(std::clamp((*red)[i], 0.0, 255.0));
      e.g = static_cast<std::uint8_t>(std::clamp((*green)[i], 0.0, 255.0));
      e.b = static_cast<std::uint8_t>(std::clamp((*blue)[i], 0.0, 255.0));
    }
    if (confidence) e.confidence = static_cast<float>((*confidence)[i]);
    if (entropy) e.entropy = static_cast<float>((*entropy)[i]);
    if (weight) e.weight = static_cast<float>((*weight)[i]);
  }
  if (labels) {
    CheckLabels(*labels, where, "point");
    out->labels = *labels;
    out->labels_on = MapLabelsOn::kElements;
  }
}

Columns ScalarColumns(const PlyElement& element) {
  Columns c;
  c.count = element.count;
  for (const PlyProperty& p : element.properties) {
    if (!p.is_list()) c.columns.emplace_back(p.name, &p.values);
  }
  return c;
}

void ReadPly(const fs::path& path, const MapFileOptions& options, MapFile* out) {
  const std::string where = path.string();
  const PlyFile ply = ReadPlyFile(path);
  out->format = "PLY " + ply.format;
  const PlyElement* vertex = ply.Find("vertex");
  if (vertex == nullptr || vertex->count == 0) throw InputError(where + ": no vertices");
  const PlyElement* face = ply.Find("face");
  for (const PlyElement& e : ply.elements) {
    if (&e != vertex && !(face && &e == face && face->count > 0)) {
      out->fields_ignored.push_back("element " + e.name);
    }
  }
  for (const PlyProperty& p : vertex->properties) {
    if (p.is_list()) out->fields_ignored.push_back(p.name);
  }
  if (face == nullptr || face->count == 0) {
    out->kind = MapFileKind::kPoints;
    CloudFromColumns(ScalarColumns(*vertex), options, where, out);
    return;
  }

  // A mesh: vertex positions, colours and labels; faces with indices and labels.
  out->kind = MapFileKind::kMesh;
  const PlyProperty* indices = face->Find("vertex_indices");
  if (indices == nullptr) indices = face->Find("vertex_index");
  if (indices == nullptr || !indices->is_list()) {
    throw InputError(where + ": the face element has no vertex_indices list");
  }
  const Columns vertex_columns = ScalarColumns(*vertex);
  FieldPicker vertex_fields{vertex_columns, out, "", {}};
  const auto* x = vertex_fields.Pick({"x"});
  const auto* y = vertex_fields.Pick({"y"});
  const auto* z = vertex_fields.Pick({"z"});
  if (!x || !y || !z) throw InputError(where + ": the vertices have no x, y and z fields");
  const auto* red = vertex_fields.Pick({"red", "r", "diffuse_red"});
  const auto* green = vertex_fields.Pick({"green", "g", "diffuse_green"});
  const auto* blue = vertex_fields.Pick({"blue", "b", "diffuse_blue"});
  // Face labels win over vertex labels.
  const Columns face_columns = ScalarColumns(*face);
  FieldPicker face_fields{face_columns, out, "face ", {}};
  face_fields.used.insert(indices->name);
  const std::vector<double>* face_labels = nullptr;
  const std::vector<double>* vertex_labels = nullptr;
  if (const std::string f = LabelColumn(face_columns, options); !f.empty()) {
    face_labels = face_fields.Use(f);
    out->label_field = "face " + f;
  } else if (const std::string v = LabelColumn(vertex_columns, options); !v.empty()) {
    vertex_labels = vertex_fields.Use(v);
    out->label_field = v;
  } else if (!options.label_field.empty()) {
    NoLabelField(where, options.label_field, {&vertex_columns, &face_columns});
  }
  vertex_fields.ListIgnored();
  face_fields.ListIgnored();
  out->has_colour = red && green && blue;

  MapMesh& mesh = out->mesh;
  mesh.vertices_W.resize(vertex->count);
  for (std::size_t i = 0; i < vertex->count; ++i) {
    const Eigen::Vector3d p((*x)[i], (*y)[i], (*z)[i]);
    if (!p.allFinite()) {
      throw InputError(where + ": vertex " + std::to_string(i) + " has a non-finite coordinate " +
                       Vec(p.x(), p.y(), p.z()));
    }
    mesh.vertices_W[i] = p.cast<float>();
  }
  if (out->has_colour) {
    mesh.vertex_colours.resize(vertex->count);
    for (std::size_t i = 0; i < vertex->count; ++i) {
      mesh.vertex_colours[i] << static_cast<std::uint8_t>(std::clamp((*red)[i], 0.0, 255.0)),
          static_cast<std::uint8_t>(std::clamp((*green)[i], 0.0, 255.0)),
          static_cast<std::uint8_t>(std::clamp((*blue)[i], 0.0, 255.0));
    }
  }
  std::vector<double> triangle_labels;
  for (std::size_t f = 0; f < face->count; ++f) {
    const std::size_t begin = indices->list_offsets[f], end = indices->list_offsets[f + 1];
    if (end - begin < 3) {
      throw InputError(where + ": face " + std::to_string(f) + " has " +
                       std::to_string(end - begin) + " vertices (at least 3)");
    }
    int corner[3];
    for (std::size_t k = begin; k < end; ++k) {
      const double v = indices->values[k];
      if (!(v >= 0.0) || v >= static_cast<double>(vertex->count) || v != std::floor(v)) {
        throw InputError(where + ": face " + std::to_string(f) + " refers to vertex " +
                         std::to_string(v) + " of " + std::to_string(vertex->count));
      }
    }
    if (end - begin > 3) ++out->num_polygons_split;
    corner[0] = static_cast<int>(indices->values[begin]);
    for (std::size_t k = begin + 1; k + 1 < end; ++k) {
      corner[1] = static_cast<int>(indices->values[k]);
      corner[2] = static_cast<int>(indices->values[k + 1]);
      mesh.triangles.emplace_back(corner[0], corner[1], corner[2]);
      if (face_labels) triangle_labels.push_back((*face_labels)[f]);
    }
  }
  if (face_labels) {
    CheckLabels(*face_labels, where, "face");
    out->labels = std::move(triangle_labels);
    out->labels_on = MapLabelsOn::kFaces;
  } else if (vertex_labels) {
    CheckLabels(*vertex_labels, where, "vertex");
    out->labels = *vertex_labels;
    out->labels_on = MapLabelsOn::kVertices;
  }
}

// PCD through PCL: every single-valued field decoded to doubles; rgb/rgba unpacked.
void ReadPcd(const fs::path& path, const MapFileOptions& options, MapFile* out) {
  const std::string where = path.string();
  pcl::PCLPointCloud2 pc;
  pcl::PCDReader reader;
  if (reader.read(where, pc) != 0) throw InputError(where + ": PCL could not read the PCD file");
  out->format = "PCD";
  out->kind = MapFileKind::kPoints;
  const std::size_t n = static_cast<std::size_t>(pc.width) * pc.height;
  if (n == 0) throw InputError(where + ": no points");
  if (pc.data.size() < n * pc.point_step) throw InputError(where + ": PCD data is truncated");

  std::vector<std::unique_ptr<std::vector<double>>> storage;
  Columns columns;
  columns.count = n;
  const auto add = [&](const std::string& name) {
    storage.push_back(std::make_unique<std::vector<double>>(n));
    columns.columns.emplace_back(name, storage.back().get());
    return storage.back().get();
  };
  for (const pcl::PCLPointField& f : pc.fields) {
    if (f.name == "_") continue;  // PCL's padding
    if (f.count != 1) {
      out->fields_ignored.push_back(f.name);
      continue;
    }
    const std::size_t size = pcl::getFieldSize(f.datatype);
    if (size == 0 || f.offset + size > pc.point_step) {
      throw InputError(where + ": field '" + f.name + "' has an unknown type or lies outside the point");
    }
    if (f.name == "rgb" || f.name == "rgba") {
      // PCL packs 8-bit r g b into the low 24 bits of a float or uint32.
      std::vector<double>* r = add("red");
      std::vector<double>* g = add("green");
      std::vector<double>* b = add("blue");
      out->fields_found.push_back(f.name);
      for (std::size_t i = 0; i < n; ++i) {
        std::uint32_t v;
        std::memcpy(&v, pc.data.data() + i * pc.point_step + f.offset, 4);
        (*r)[i] = (v >> 16) & 0xFF;
        (*g)[i] = (v >> 8) & 0xFF;
        (*b)[i] = v & 0xFF;
      }
      continue;
    }
    std::vector<double>* column = add(f.name);
    for (std::size_t i = 0; i < n; ++i) {
      const std::uint8_t* p = pc.data.data() + i * pc.point_step + f.offset;
      double v = 0.0;
      switch (f.datatype) {
        case pcl::PCLPointField::INT8: { std::int8_t t; std::memcpy(&t, p, 1); v = t; break; }
        case pcl::PCLPointField::UINT8: { std::uint8_t t; std::memcpy(&t, p, 1); v = t; break; }
        case pcl::PCLPointField::INT16: { std::int16_t t; std::memcpy(&t, p, 2); v = t; break; }
        case pcl::PCLPointField::UINT16: { std::uint16_t t; std::memcpy(&t, p, 2); v = t; break; }
        case pcl::PCLPointField::INT32: { std::int32_t t; std::memcpy(&t, p, 4); v = t; break; }
        case pcl::PCLPointField::UINT32: { std::uint32_t t; std::memcpy(&t, p, 4); v = t; break; }
        case pcl::PCLPointField::FLOAT32: { float t; std::memcpy(&t, p, 4); v = t; break; }
        case pcl::PCLPointField::FLOAT64: { double t; std::memcpy(&t, p, 8); v = t; break; }
        default:
          throw InputError(where + ": field '" + f.name + "' has an unsupported type");
      }
      (*column)[i] = v;
    }
  }
  const std::size_t found_before = out->fields_found.size();
  CloudFromColumns(columns, options, where, out);
  // The unpacked colour channels are reported as the packed field they came from.
  auto& found = out->fields_found;
  found.erase(std::remove_if(found.begin() + static_cast<long>(found_before), found.end(),
                             [](const std::string& s) { return s == "red" || s == "green" || s == "blue"; }),
              found.end());
}

template <typename Tree>
void LeavesOf(const Tree& tree, MapFile* out) {
  out->octree_resolution_m = tree.getResolution();
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    if (!tree.isNodeOccupied(*it)) continue;
    MapElement e;
    const octomap::point3d c = it.getCoordinate();
    e.p_W = Eigen::Vector3f(c.x(), c.y(), c.z());
    const float size = static_cast<float>(it.getSize());
    e.radius_m = 0.5f * size;
    e.area_m2 = size * size;  // a cell's face, as the OctoMap mapper exports its voxels
    e.weight = static_cast<float>(it->getOccupancy());
    e.r = e.g = e.b = 200;
    if constexpr (std::is_same_v<Tree, octomap::ColorOcTree>) {
      const octomap::ColorOcTreeNode::Color colour = it->getColor();
      e.r = colour.r;
      e.g = colour.g;
      e.b = colour.b;
    }
    out->cloud.elements.push_back(e);
  }
}

void ReadOctree(const fs::path& path, const std::string& extension, MapFile* out) {
  const std::string where = path.string();
  out->kind = MapFileKind::kOctree;
  out->has_radius = out->has_area = true;
  out->fields_found = {"occupancy", "leaf size"};
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(where + ": cannot open");
  if (extension == ".bt") {
    octomap::OcTree tree(0.1);  // the file's header sets the resolution
    if (!tree.readBinary(in)) throw InputError(where + ": not a valid .bt octree");
    out->format = "OctoMap .bt";
    LeavesOf(tree, out);
  } else {
    std::unique_ptr<octomap::AbstractOcTree> tree(octomap::AbstractOcTree::read(in));
    if (!tree) throw InputError(where + ": not a valid .ot octree");
    out->format = "OctoMap .ot " + tree->getTreeType();
    if (const auto* t = dynamic_cast<const octomap::ColorOcTree*>(tree.get())) {
      out->has_colour = true;
      out->fields_found.push_back("colour");
      LeavesOf(*t, out);
    } else if (const auto* s = dynamic_cast<const octomap::OcTreeStamped*>(tree.get())) {
      out->fields_ignored.push_back("timestamp");
      LeavesOf(*s, out);
    } else if (const auto* o = dynamic_cast<const octomap::OcTree*>(tree.get())) {
      LeavesOf(*o, out);
    } else {
      throw InputError(where + ": holds a " + tree->getTreeType() +
                       " (readable: OcTree, ColorOcTree, OcTreeStamped)");
    }
  }
  if (out->cloud.elements.empty()) throw InputError(where + ": the octree has no occupied leaf");
}

void ReadAssimpMesh(const fs::path& path, MapFile* out) {
  const std::string where = path.string();
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(
      where, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                 aiProcess_PreTransformVertices | aiProcess_SortByPType);
  if (scene == nullptr) throw InputError(where + ": cannot read: " + importer.GetErrorString());
  out->kind = MapFileKind::kMesh;
  std::string ext = Lower(path.extension().string());
  for (char& c : ext) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  out->format = ext.substr(1) + " (assimp)";
  out->fields_found = {"vertices", "faces"};
  MapMesh& mesh = out->mesh;
  bool colours = true;
  for (unsigned mi = 0; mi < scene->mNumMeshes; ++mi) colours = colours && scene->mMeshes[mi]->HasVertexColors(0);
  for (unsigned mi = 0; mi < scene->mNumMeshes; ++mi) {
    const aiMesh& m = *scene->mMeshes[mi];
    if (!(m.mPrimitiveTypes & aiPrimitiveType_TRIANGLE)) continue;
    const int base = static_cast<int>(mesh.vertices_W.size());
    for (unsigned v = 0; v < m.mNumVertices; ++v) {
      const Eigen::Vector3f p(m.mVertices[v].x, m.mVertices[v].y, m.mVertices[v].z);
      if (!p.allFinite()) {
        throw InputError(where + ": vertex " + std::to_string(mesh.vertices_W.size()) +
                         " has a non-finite coordinate " + Vec(p.x(), p.y(), p.z()));
      }
      mesh.vertices_W.push_back(p);
      if (colours) {
        const aiColor4D& c = m.mColors[0][v];
        const auto byte = [](float x) {
          return static_cast<std::uint8_t>(std::lround(std::clamp(x, 0.0f, 1.0f) * 255.0f));
        };
        mesh.vertex_colours.emplace_back(byte(c.r), byte(c.g), byte(c.b));
      }
    }
    for (unsigned f = 0; f < m.mNumFaces; ++f) {
      const aiFace& face = m.mFaces[f];
      if (face.mNumIndices != 3) continue;
      mesh.triangles.emplace_back(base + static_cast<int>(face.mIndices[0]),
                                  base + static_cast<int>(face.mIndices[1]),
                                  base + static_cast<int>(face.mIndices[2]));
    }
  }
  if (colours) out->fields_found.push_back("vertex colours");
  out->has_colour = colours;
  if (mesh.vertices_W.empty()) throw InputError(where + ": no vertices");
  if (mesh.triangles.empty()) throw InputError(where + ": no triangles");
}

}  // namespace

std::string ToString(MapFileKind kind) {
  switch (kind) {
    case MapFileKind::kPoints: return "points";
    case MapFileKind::kMesh: return "mesh";
    case MapFileKind::kOctree: return "octree";
  }
  return "?";
}

const std::vector<std::string>& DefaultLabelFieldNames() {
  static const std::vector<std::string> kNames = {"label",          "class",    "class_id",
                                                  "semantic",       "semantic_label",
                                                  "category",       "category_id",
                                                  "object_class"};
  return kNames;
}

MapFile ReadMapFile(const fs::path& path, const MapFileOptions& options) {
  const std::string where = path.string();
  if (!fs::is_regular_file(path)) throw InputError(where + ": map file not found");
  MapFile out;
  out.path = path;
  const std::string ext = Lower(path.extension().string());
  static const std::set<std::string> kAssimp = {".obj", ".stl", ".off", ".dae", ".gltf",
                                                ".glb", ".3ds", ".fbx"};
  if (ext == ".ply") {
    ReadPly(path, options, &out);
  } else if (ext == ".pcd") {
    ReadPcd(path, options, &out);
  } else if (ext == ".ot" || ext == ".bt") {
    if (!options.label_field.empty()) {
      throw InputError(where + ": an OctoMap has no label field ('" + options.label_field + "')");
    }
    ReadOctree(path, ext, &out);
  } else if (kAssimp.count(ext) != 0) {
    if (!options.label_field.empty()) {
      throw InputError(where + ": " + ext + " meshes carry no labels (label field '" +
                       options.label_field + "'); use a PLY with a label property");
    }
    ReadAssimpMesh(path, &out);
  } else {
    throw InputError(where + ": unknown map format '" + ext +
                     "' (.ply, .pcd, .ot, .bt, .obj, .stl, .off, .dae, .gltf, .glb, .3ds, .fbx)");
  }
  return out;
}

double MedianNearestNeighbourDistance(const MapCloud& cloud, std::size_t max_queries) {
  const std::size_t n = cloud.elements.size();
  if (n < 2 || max_queries == 0) return 0.0;
  auto points = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  points->reserve(n);
  for (const MapElement& e : cloud.elements) points->emplace_back(e.p_W.x(), e.p_W.y(), e.p_W.z());
  pcl::KdTreeFLANN<pcl::PointXYZ> tree;
  tree.setInputCloud(points);
  const std::size_t queries = std::min(n, max_queries);
  std::vector<double> distances;
  distances.reserve(queries);
  std::vector<int> index(2);
  std::vector<float> sq(2);
  for (std::size_t q = 0; q < queries; ++q) {
    const std::size_t i = q * n / queries;
    if (tree.nearestKSearch((*points)[i], 2, index, sq) == 2) distances.push_back(std::sqrt(sq[1]));
  }
  if (distances.empty()) return 0.0;
  std::nth_element(distances.begin(), distances.begin() + distances.size() / 2, distances.end());
  return distances[distances.size() / 2];
}

}  // namespace reefmap
