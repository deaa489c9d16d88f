#pragma once
// A built scene: its world-frame mesh and the classes its triangles use.

#include "reefmap/core/class_list.h"
#include "reefmap/core/geometry/triangle_mesh.h"

namespace reefmap {

struct Scene {
  TriangleMesh mesh;   // world frame, metres, z up
  ClassList classes;   // every class id used by mesh.class_ids
};

}  // namespace reefmap
