#pragma once
// Renders a generator spec into a reefmap sequence folder: a pure function of the spec and its
// seed (same spec + seed → byte-identical files).
//
// Besides the sequence format (sequence_writer.h) the folder holds
//   scene.ply            the ground-truth static scene with per-face classes (sequence.yaml
//                        scene_mesh); a dynamic diver is not part of it
//   scene_visible.bin    the parts of scene.ply the cameras saw (observed_surface.h)
//   spec.resolved.yaml   the fully resolved spec, seed included
// and sequence.yaml provenance names the generator, version, spec file, seed and scene.

#include <cstddef>
#include <filesystem>
#include <string>

#include "reefmap/experiments/generate/generator_spec.h"

namespace reefmap {

inline constexpr const char* kResolvedSpecFile = "spec.resolved.yaml";
// Version of the folder's files beyond the sequence format (scene meshes, visibility). Raised
// whenever they change, so that caches of generated folders (reefmap run's runs/.cache) are
// regenerated rather than scored with files of an older layout. 2: scene_visible.bin replaces
// scene_observed.ply.
inline constexpr int kGeneratedSequenceLayout = 2;

struct GenerateOptions {
  bool overwrite = false;      // replace an existing output folder
  bool show_progress = false;  // progress bar on stderr
};

struct GenerateSummary {
  std::filesystem::path folder;          // the committed sequence folder
  std::string scene;                     // registry name
  std::size_t frames = 0;                // frames written
  std::size_t triangles = 0;             // static scene triangles
  std::size_t observed_triangles = 0;    // of those, seen at least in part (observed_surface.h)
  double visible_area_m2 = 0.0;          // the observed surface's area
  std::size_t depth_pixels_clipped = 0;  // depth beyond 65535 / depth_scale, written as missing
  double render_ms_per_frame = 0.0;      // mean renderer time per frame
  double ms_per_frame = 0.0;             // mean wall time per frame: render, noise and writing
  double total_s = 0.0;                  // wall time including the scene build
};

// Builds the scene, renders every trajectory pose, applies the noise models and commits the
// folder `out`. Throws InputError naming the field, file or frame on any problem; nothing that
// looks like a complete sequence is left behind then.
GenerateSummary GenerateSequence(const GeneratorSpec& spec, const std::filesystem::path& out,
                                 const GenerateOptions& options = {});

}  // namespace reefmap
