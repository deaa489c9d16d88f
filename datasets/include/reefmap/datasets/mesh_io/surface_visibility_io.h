#pragma once
// File of a SurfaceVisibility (render/surface_visibility.h), stored beside the scene mesh it
// belongs to (a sequence's scene_visible.bin next to scene.ply).
//
// Binary little-endian layout:
//   char[8]  magic "RMVISIB1"
//   uint64   triangle count
//   uint64   fingerprint of the mesh (MeshFingerprint: vertex positions and indices)
//   double   cell_m
//   uint32   level, one per triangle
//   uint8    state, one per triangle: 0 nothing visible, 1 all visible, 2 partly visible
//   uint64   word count
//   uint64   words: the bits of the partly visible triangles in triangle order, each triangle
//            starting on a new word, bit k = sub-triangle k
// and nothing after. The fingerprint ties the file to one mesh: reading it against another (a
// regenerated scene.ply, a different scene) is an error rather than nonsense.

#include <cstdint>
#include <filesystem>

#include "reefmap/core/geometry/triangle_mesh.h"
#include "reefmap/datasets/render/surface_visibility.h"

namespace reefmap {

// FNV-1a over the vertex coordinates (float bits) and triangle indices.
std::uint64_t MeshFingerprint(const TriangleMesh& mesh);

// Throws InputError naming the file if it cannot be written or `visibility` does not have one
// entry per triangle of `mesh`.
void WriteSurfaceVisibility(const SurfaceVisibility& visibility, const TriangleMesh& mesh,
                            const std::filesystem::path& path);

// Throws InputError naming the file for a missing, truncated or corrupt file, or one written for
// another mesh.
SurfaceVisibility ReadSurfaceVisibility(const std::filesystem::path& path, const TriangleMesh& mesh);

}  // namespace reefmap
