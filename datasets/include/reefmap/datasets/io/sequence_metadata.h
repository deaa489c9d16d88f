#pragma once
// sequence.yaml: the description of a reefmap sequence folder.
//
//   format: reefmap_sequence        # required, fixed
//   version: 1                      # required
//   camera: {fx: 525, fy: 525, cx: 319.5, cy: 239.5, width: 640, height: 480}
//   depth_scale: 5000               # PNG units per metre (TUM convention)
//   classes:                        # optional
//     - {id: 0, name: sand, colour: [194, 178, 128]}
//   scene_mesh: scene.ply           # optional, relative to the folder
//   provenance: {generator: reefmap generate, spec: room.yaml, seed: 1}   # free-form strings
//
// Unknown keys are errors naming the key and its line.

#include <filesystem>
#include <map>
#include <string>

#include "reefmap/core/class_list.h"
#include "reefmap/core/geometry/pinhole_camera.h"

namespace reefmap {

struct SequenceMetadata {
  PinholeCamera camera;
  double depth_scale = 5000.0;  // 16-bit PNG units per metre
  ClassList classes;
  std::string scene_mesh;       // path relative to the sequence folder, or empty
  std::map<std::string, std::string> provenance;

  Status Validate() const;
};

SequenceMetadata ReadSequenceMetadata(const std::filesystem::path& yaml_file);
std::string SequenceMetadataToYaml(const SequenceMetadata& metadata);

// Camera preset files in third_party_configs/cameras/<name>.yaml:
//   camera: {fx:, fy:, cx:, cy:, width:, height:}
//   depth_scale: 5000
//   distortion: [k1, k2, p1, p2, k3]   # recorded for reference; the pinhole model ignores it
//   source: "…"
struct CameraPreset {
  std::string name;
  PinholeCamera camera;
  double depth_scale = 5000.0;
};
// `name_or_file`: a preset name (e.g. "tum_fr1") or a path to such a file.
CameraPreset LoadCameraPreset(const std::string& name_or_file);

}  // namespace reefmap
