#pragma once
// Label-free recordings written by the tests themselves (no downloaded data): a small rendered
// room from the sequence generator, copied
//   - into the TUM RGB-D layout (rgb/, depth/, rgb.txt, depth.txt, groundtruth.txt: no labels,
//     no classes, no scene mesh), with a camera preset file holding the rendered intrinsics, as
//     a TUM or ICL-NUIM recording arrives, and
//   - into a reefmap sequence stripped of its labels and classes but keeping the scene mesh, so
//     that geometry can still be scored.
// The frames (rgb and depth PNGs, stamps, poses) are byte-identical to the labelled sequence, so
// a mapper must build the same geometry from all three.

#include <filesystem>

namespace reefmap::testing {

struct LabelFreeSequences {
  std::filesystem::path labelled;    // the generated reefmap sequence (classes, labels, mesh)
  std::filesystem::path tum;         // TUM RGB-D layout, label-free
  std::filesystem::path tum_camera;  // camera preset file for `tum` (--camera, dataset camera:)
  std::filesystem::path reefmap;     // reefmap layout without labels and classes, with the mesh
};

// Renders the indoor room at 80×60 px along `frames` poses of an orbit into root/labelled and
// writes the two label-free copies beside it (root/tum, root/tum_camera.yaml, root/label_free).
LabelFreeSequences WriteLabelFreeSequences(const std::filesystem::path& root, int frames = 6);

}  // namespace reefmap::testing
