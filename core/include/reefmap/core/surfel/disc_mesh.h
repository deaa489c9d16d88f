#pragma once
// Surfels as small polygons (one triangle fan per surfel) for viewers without surfel splatting,
// e.g. MeshLab.

#include "reefmap/core/mapping/mapper.h"

namespace reefmap {

// One regular `segments`-gon (≥ 3) of radius radius_m per element with a non-zero normal, in the
// plane orthogonal to the normal, as a fan around the centre vertex: segments + 1 vertices and
// `segments` triangles per element, wound counter-clockwise seen from the normal side. Vertex
// colours and labels come from the element.
MapMesh MakeSurfelDiscMesh(const MapCloud& cloud, int segments = 8);

}  // namespace reefmap
