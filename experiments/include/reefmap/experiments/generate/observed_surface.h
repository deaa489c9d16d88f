#pragma once
// The part of the ground-truth scene the cameras saw, stored beside scene.ply so that evaluation
// measures completeness and class area against the observed surface rather than the whole scene.
//
// File: scene_visible.bin in the sequence folder (mesh_io/surface_visibility_io.h), the
// visibility of every scene.ply triangle at sub-triangle resolution (render/surface_visibility.h):
// which parts ground-truth rays hit within the sequence's depth range and incidence limit,
// occlusion (dynamic objects included) honoured. sequence.yaml names it in provenance
// (visible_surface: scene_visible.bin).
//
// Sequences written before the file existed (they carry scene_observed.ply, whole triangles any
// ray hit) cannot be scored: LoadGroundTruthSurface says so and names the folder.

#include <filesystem>

#include "reefmap/datasets/noise/depth_noise.h"
#include "reefmap/datasets/render/surface_visibility.h"
#include "reefmap/eval/geometry/ground_truth_surface.h"

namespace reefmap {

inline constexpr const char* kSceneMeshFile = "scene.ply";
inline constexpr const char* kVisibleSurfaceFile = "scene_visible.bin";

// The visibility rules of a sequence rendered with `depth_noise`: its depth range and incidence
// limit (the pixels a noise-free sensor would return), the default cell and tolerances.
SurfaceVisibilityOptions VisibilityOptionsFor(const DepthNoiseOptions& depth_noise);

// The scene mesh `scene_mesh` (sequence.yaml scene_mesh) with the observed surface of
// <sequence>/scene_visible.bin. Throws InputError naming the folder when the file is missing
// (a sequence from before it existed: regenerate it) and naming the file when it is corrupt or
// belongs to another mesh.
GroundTruthSurface LoadGroundTruthSurface(const std::filesystem::path& sequence_folder,
                                          const std::filesystem::path& scene_mesh);

}  // namespace reefmap
