#include "reefmap/experiments/generate/observed_surface.h"

#include <cassert>

#include "reefmap/core/status.h"
#include "reefmap/datasets/mesh_io/ply_mesh.h"

namespace reefmap {

Scene ObservedSubset(const Scene& scene, const std::vector<std::uint8_t>& seen) {
  assert(seen.size() == scene.mesh.num_triangles());
  Scene out;
  out.classes = scene.classes;
  const TriangleMesh& in = scene.mesh;
  std::vector<int> remap(in.num_vertices(), -1);
  for (std::size_t t = 0; t < in.num_triangles(); ++t) {
    if (seen[t] == 0) continue;
    Eigen::Vector3i tri;
    for (int k = 0; k < 3; ++k) {
      int& v = remap[static_cast<std::size_t>(in.triangles[t][k])];
      if (v < 0) {
        v = static_cast<int>(out.mesh.vertices.size());
        out.mesh.vertices.push_back(in.vertices[static_cast<std::size_t>(in.triangles[t][k])]);
      }
      tri[k] = v;
    }
    out.mesh.AddTriangle(tri, in.class_ids[t], in.instance_ids[t], in.colors[t]);
  }
  return out;
}

Scene LoadObservedSurface(const std::filesystem::path& sequence_folder) {
  const std::filesystem::path file = sequence_folder / kObservedMeshFile;
  if (!std::filesystem::is_regular_file(file)) {
    throw InputError(file.string() + ": observed surface not found (sequences written by "
                     "`reefmap generate` carry it)");
  }
  return ReadPlyMesh(file);
}

}  // namespace reefmap
