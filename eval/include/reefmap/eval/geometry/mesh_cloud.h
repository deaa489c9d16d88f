#pragma once
// A map exported as a mesh (marching cubes, surfel discs) evaluated as a cloud of its vertices,
// so every metric takes one input type.

#include "reefmap/core/mapping/mapper.h"

namespace reefmap {

// One element per vertex: position, area-weighted vertex normal, a third of the area of every
// adjacent triangle (so the areas sum to the mesh's area), and the vertex label and colour when
// the mesh has them (kUnknownClassId / black otherwise). Throws InputError for triangle indices
// out of range or per-vertex arrays of the wrong size.
MapCloud MapCloudFromMesh(const MapMesh& mesh);

}  // namespace reefmap
