#pragma once
// Binary PLY for ground-truth scene meshes with per-face semantics (opens in MeshLab and
// CloudCompare; eval reloads it as the reference surface).
//
// Layout: vertex {float x, y, z}; face {list uchar int vertex_indices, ushort class_id,
// ushort instance_id, uchar red, green, blue}; one header comment per class:
// "comment class <id> <name> <r> <g> <b>".

#include <filesystem>

#include "reefmap/datasets/scenes/scene.h"

namespace reefmap {

// Writes `scene` to `path` (binary little-endian). Throws InputError if the mesh is invalid or
// the file cannot be written.
void WritePlyMesh(const Scene& scene, const std::filesystem::path& path);

// Reads a binary little-endian PLY. Vertex properties other than x, y, z and face properties
// other than the ones above are skipped; missing class/instance/colour get kUnknownClassId /
// kNoInstanceId / grey. Throws InputError naming the file and the problem.
Scene ReadPlyMesh(const std::filesystem::path& path);

// Reads only the header of a PLY mesh and checks that its element counts fit the file's size:
// a cheap test that a file is a complete PLY mesh. Throws InputError naming the file.
void CheckPlyMeshFile(const std::filesystem::path& path);

}  // namespace reefmap
