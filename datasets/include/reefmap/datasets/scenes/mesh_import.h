#pragma once
// Imports a user mesh (PLY, OBJ, STL and anything else assimp reads) as a scene, with one class
// for the whole file or one class per material — e.g. a photogrammetric reef model.

#include <cstdint>
#include <string>

#include <Eigen/Core>

#include "reefmap/core/status.h"
#include "reefmap/datasets/scenes/scene.h"

namespace reefmap {

struct MeshFileOptions {
  std::string path;                   // mesh file to import (required)
  std::string class_name = "mesh";    // class of every triangle when class_per_material is false
  std::uint16_t class_id = 0;         // its id; with class_per_material, the first material's id
  bool class_per_material = false;    // one class per material, named after it, ids class_id + k
  double scale = 1.0;                 // multiplies every coordinate (e.g. 0.001 for millimetres)
  Eigen::Vector3d offset_m{0.0, 0.0, 0.0};  // added after scaling: position of the mesh origin in W
  Status Validate() const;
};

// Colours come from per-vertex colours when present, else the material's diffuse colour.
// Throws InputError naming the file when it cannot be read or holds no triangles.
Scene ImportMeshFile(const MeshFileOptions& options);

}  // namespace reefmap
