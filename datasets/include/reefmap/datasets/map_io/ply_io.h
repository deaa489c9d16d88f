#pragma once
// Binary little-endian PLY files of maps, readable by CloudCompare and MeshLab.
//
// Point clouds (surfels, voxel centres) have one `vertex` element with the properties
//   float x y z nx ny nz radius area, ushort label, float confidence entropy weight, uchar red
//   green blue
// (area: the surface the element stands for, MapElement::area_m2)
// in this order (positions in the world frame, metres; label 65535 = unknown). Meshes have
// `vertex` (float x y z, optional uchar red green blue, optional ushort label) and `face`
// (list uchar int vertex_indices). Every writer writes a temporary file next to the target and
// renames it into place, so a reader never sees a half-written map. Errors throw InputError
// naming the file.

#include <filesystem>

#include "reefmap/core/mapping/mapper.h"

namespace reefmap {

void WriteCloudPly(const std::filesystem::path& path, const MapCloud& cloud);

// Reads the `vertex` element of any PLY (ply_reader.h: ascii or binary). Properties are matched
// by name (x y z, nx ny nz or normal_x normal_y normal_z, radius, area, label, confidence,
// entropy, weight, red green blue or r g b) and may have any PLY scalar type and order; missing
// ones keep MapElement's defaults, unknown ones are skipped. Without an area property, area_m2
// is π·radius². (Maps of other systems, with their checks and fields report: map_file.h.)
MapCloud ReadCloudPly(const std::filesystem::path& path);

void WriteMeshPly(const std::filesystem::path& path, const MapMesh& mesh);

}  // namespace reefmap
