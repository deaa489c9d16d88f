#pragma once
// The part of the ground-truth scene the camera saw, stored beside scene.ply so that evaluation
// can measure completeness against the observed surface rather than the whole scene.
//
// File: scene_observed.ply in the sequence folder, same layout as scene.ply (mesh_io/ply_mesh.h),
// holding only the triangles that at least one rendered ray hit, in their scene.ply order.
// sequence.yaml names it in provenance (observed_mesh: scene_observed.ply), so eval can read it
// with ReadPlyMesh without depending on experiments/.

#include <cstdint>
#include <filesystem>
#include <vector>

#include "reefmap/core/frame.h"
#include "reefmap/datasets/scenes/scene.h"

namespace reefmap {

inline constexpr const char* kSceneMeshFile = "scene.ply";
inline constexpr const char* kObservedMeshFile = "scene_observed.ply";

// The triangles of `scene` whose `seen` flag is non-zero (one flag per triangle), with only the
// vertices they use; classes are kept whole.
Scene ObservedSubset(const Scene& scene, const std::vector<std::uint8_t>& seen);

// Reads <sequence>/scene_observed.ply; throws InputError naming the file when it is missing.
Scene LoadObservedSurface(const std::filesystem::path& sequence_folder);

}  // namespace reefmap
