#pragma once
// A map exported as a mesh evaluated as a cloud, so every metric takes one input type: either
// one element per vertex (MapCloudFromMesh), or — how mesh maps of other systems are scored —
// samples of its surface (SampleMeshSurface).

#include <cstddef>
#include <cstdint>
#include <vector>

#include "reefmap/core/mapping/mapper.h"
#include "reefmap/core/status.h"
#include "reefmap/eval/geometry/surface_sampling.h"

namespace reefmap {

// One element per vertex: position, area-weighted vertex normal, a third of the area of every
// adjacent triangle (so the areas sum to the mesh's area), and the vertex label and colour when
// the mesh has them (kUnknownClassId / black otherwise). Throws InputError for triangle indices
// out of range or per-vertex arrays of the wrong size.
MapCloud MapCloudFromMesh(const MapMesh& mesh);

struct MeshSurfaceCloud {
  MapCloud cloud;
  std::vector<std::uint32_t> triangle;  // the triangle each element lies on
  double area_m2 = 0.0;                 // mesh area (degenerate triangles count 0)
  double density_per_m2 = 0.0;          // effective density (after max_samples)
};

// The mesh's surface (at options.density_per_m2, lowered to fit options.max_samples) as elements that stand for equal areas, so that element-based metrics
// become area-based: precision is the fraction of the mesh's area within τ of the ground truth,
// completeness the ground truth within τ of the mesh's surface. Each triangle of area A gets
// ⌊A·ρ + u⌋ samples (u uniform in [0, 1), drawn per triangle: the expected count is A·ρ, and
// large triangles are sampled evenly rather than by chance), uniform within it. A sample is a
// disc of area 1/ρ (radius 1/√(πρ), 2.5 mm at the default density) about the triangle's unit
// normal (winding order: (b − a) × (c − a)), with area_m2 = 1/ρ; its label is the triangle's
// entry of `triangle_labels` when given (one per triangle), else the label of its nearest
// corner (largest barycentric weight) when mesh.vertex_labels is given, else kUnknownClassId,
// with confidence 1 when labelled; its colour the nearest corner's. Deterministic for a seed.
// Throws InputError for invalid options, indices out of range or label arrays of the wrong size.
MeshSurfaceCloud SampleMeshSurface(const MapMesh& mesh,
                                   const std::vector<std::uint16_t>& triangle_labels,
                                   const SurfaceSamplingOptions& options, std::uint64_t seed);

}  // namespace reefmap
