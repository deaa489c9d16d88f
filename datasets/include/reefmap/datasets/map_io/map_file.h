#pragma once
// Map files made by any system, read for scoring (`reefmap evaluate`, external methods in
// experiment configs), with a report of what was read.
//
// Kinds, chosen by extension (case-insensitive):
//   .ply   a point cloud, or a mesh when it has a `face` element with at least one face
//          (ply_reader.h: ascii or binary, any property types)
//   .pcd   a point cloud (PCL: ascii, binary or binary_compressed)
//   .obj .stl .off .dae .gltf .glb .3ds .fbx   a mesh, through assimp (geometry and vertex
//          colours; these formats carry no labels)
//   .ot .bt  an OctoMap: one element per occupied leaf (isNodeOccupied with the tree's own
//          threshold), at the leaf's centre with half its edge as radius; .ot may hold an
//          OcTree, ColorOcTree (colours kept) or OcTreeStamped
// Point fields, matched by name: x y z; normals nx ny nz or normal_x normal_y normal_z; radius
// (a surfel: a disc about its normal, or a ball without one); area (the surface an element
// stands for); colour red green blue, r g b, or PCL's packed rgb/rgba; confidence, entropy,
// weight; labels from MapFileOptions::label_field or the first of DefaultLabelFieldNames()
// present (per point, per mesh vertex or per mesh face — face labels win). Every other field is
// listed in fields_ignored. Labels are returned raw (the other system's ids); the caller maps
// them onto a class list.
//
// Errors (InputError naming the file): unreadable or unknown format, no points (no vertices,
// or a mesh without faces that is not a PLY), a non-finite coordinate, normal, radius or area
// (naming the element), a negative radius or area, a label that is not a whole number ≥ 0, a
// face with fewer than 3 vertices or an index out of range, a label_field the file does not
// have. Polygons with more than 3 vertices are split into a triangle fan.

#include <filesystem>
#include <string>
#include <vector>

#include "reefmap/core/mapping/mapper.h"

namespace reefmap {

enum class MapFileKind { kPoints, kMesh, kOctree };
std::string ToString(MapFileKind kind);  // "points" | "mesh" | "octree"

enum class MapLabelsOn { kNone, kElements, kVertices, kFaces };

struct MapFileOptions {
  // Name of the label property; empty: the first of DefaultLabelFieldNames() present.
  std::string label_field;
};

// label, class, class_id, semantic, semantic_label, category, category_id, object_class.
const std::vector<std::string>& DefaultLabelFieldNames();

struct MapFile {
  std::filesystem::path path;
  MapFileKind kind = MapFileKind::kPoints;
  std::string format;  // e.g. "PLY binary_little_endian", "PCD", "OBJ (assimp)", "OctoMap .ot ColorOcTree"
  // Points and octrees: one element per point / occupied leaf (labels left kUnknownClassId,
  // area_m2 from the file, else π·radius² with a radius, else 0, see has_area).
  MapCloud cloud;
  // Meshes: vertices, triangles and vertex colours (vertex_labels unused: see labels).
  MapMesh mesh;
  // Raw label values of the file, one per element, vertex or face (labels_on); empty: none.
  std::vector<double> labels;
  MapLabelsOn labels_on = MapLabelsOn::kNone;
  std::string label_field;                  // the property they came from
  std::vector<std::string> fields_found;    // properties used, as named in the file
  std::vector<std::string> fields_ignored;  // properties present but not used
  bool has_normals = false, has_radius = false, has_area = false, has_colour = false;
  std::size_t num_polygons_split = 0;       // mesh faces with more than 3 vertices
  double octree_resolution_m = 0.0;         // octrees: the finest leaf size
};

MapFile ReadMapFile(const std::filesystem::path& path, const MapFileOptions& options = {});

// Median distance from a point of `cloud` to its nearest other point, over up to `max_queries`
// points spread evenly through the cloud (0 for fewer than two points). For the area a point
// of a cloud without radius or area stands for.
double MedianNearestNeighbourDistance(const MapCloud& cloud, std::size_t max_queries = 20000);

}  // namespace reefmap
