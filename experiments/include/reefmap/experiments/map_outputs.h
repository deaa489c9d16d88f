#pragma once
// The files a finished map is written as, shared by `reefmap map` and `reefmap run`:
//   map.ply          binary PLY of the map elements (x y z nx ny nz radius label confidence
//                    entropy weight red green blue), for CloudCompare / MeshLab
//   map.pcd          the same points for PCL
//   map_mesh.ply     the mapper's surface mesh (surfel discs, marching cubes), if it has one
//   map.ot + map_labels.ply   a mapper whose native map is an occupancy octree (OctoMap,
//                    through Mapper::VisitNativeOutputs): the octree for octovis, labels beside it
//   classes/<name>.ply        with per_class: one cloud per fused class (thesis Fig. 4.5)
// A map of a sequence without classes (a label-free recording, mapped geometry only) has the same
// files with the same fields and placeholder values: label 65535 (kUnknownClassId, "unknown" in
// every reader) on every element and mesh vertex, confidence 0 and entropy 0 on every element;
// OctoMap cells, which have no colour of their own, are grey (200, 200, 200).

#include <filesystem>
#include <string>

#include "reefmap/core/class_list.h"
#include "reefmap/core/mapping/mapper.h"
#include "reefmap/core/enum_names.h"

namespace reefmap {

// What the red/green/blue of exported elements show.
enum class ColourBy { kRgb, kLabel, kConfidence, kEntropy };
template <>
struct EnumNames<ColourBy> {
  static constexpr const char* kWhat = "colouring";
  static constexpr EnumNameEntry<ColourBy> kTable[] = {
      {ColourBy::kRgb, "rgb"},
      {ColourBy::kLabel, "label"},
      {ColourBy::kConfidence, "confidence"},
      {ColourBy::kEntropy, "entropy"},
  };
};

struct MapOutputOptions {
  ColourBy colour_by = ColourBy::kRgb;
  bool per_class = false;  // also write classes/<name>.ply
  bool pcd = true;
  bool mesh = true;
};

// Recolours `cloud` in place: class colours, or a blue→red ramp of confidence (0..1) or entropy
// (0..ln K nats).
void ColourCloud(const ClassList& classes, ColourBy colour_by, MapCloud* cloud);

// Throws InputError when `cloud` has no element, or an element with a non-finite position or
// normal: a map of nothing (or of garbage) is never written as a result.
void CheckMapNotEmpty(const MapCloud& cloud);

// Writes every output of `mapper` into `folder` (which must exist); an empty map is an error
// (CheckMapNotEmpty).
void WriteMapOutputs(const Mapper& mapper, const ClassList& classes,
                     const std::filesystem::path& folder, const MapOutputOptions& options);

}  // namespace reefmap
