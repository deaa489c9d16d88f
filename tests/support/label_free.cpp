#include "support/label_free.h"

#include <fstream>
#include <iomanip>
#include <set>
#include <sstream>
#include <string>

#include "reefmap/datasets/io/sequence_metadata.h"
#include "reefmap/experiments/generate/generate_sequence.h"
#include "support/temp_dir.h"

namespace reefmap::testing {
namespace fs = std::filesystem;

LabelFreeSequences WriteLabelFreeSequences(const fs::path& root, int frames) {
  LabelFreeSequences out;
  out.labelled = root / "labelled";
  out.tum = root / "tum";
  out.tum_camera = root / "tum_camera.yaml";
  out.reefmap = root / "label_free";

  const fs::path spec_file = root / "room.yaml";
  WriteTextFile(spec_file,
                "scene: indoor_room\nseed: 1\n"
                "camera: {fx: 66, fy: 66, cx: 39.5, cy: 29.5, width: 80, height: 60}\n"
                "trajectory: {type: orbit, frames: " +
                    std::to_string(frames) +
                    ", rate_hz: 10, centre_m: [0, 0, 0.3], radius_m: 1.5, "
                    "height_above_m: 1.0, revolutions: 0.2}\n");
  GenerateSequence(LoadGeneratorSpec(spec_file), out.labelled);

  // TUM layout: the images, their index files and the trajectory; nothing else.
  fs::create_directories(out.tum);
  for (const char* folder : {"rgb", "depth"}) {
    fs::copy(out.labelled / folder, out.tum / folder, fs::copy_options::recursive);
  }
  for (const char* file : {"rgb.txt", "depth.txt", "groundtruth.txt"}) {
    fs::copy_file(out.labelled / file, out.tum / file);
  }
  const SequenceMetadata meta = ReadSequenceMetadata(out.labelled / "sequence.yaml");
  std::ostringstream preset;
  preset << std::setprecision(17) << "source: \"the rendered test room's intrinsics\"\n"
         << "camera: {fx: " << meta.camera.fx << ", fy: " << meta.camera.fy
         << ", cx: " << meta.camera.cx << ", cy: " << meta.camera.cy
         << ", width: " << meta.camera.width << ", height: " << meta.camera.height << "}\n"
         << "depth_scale: " << meta.depth_scale << "\n";
  WriteTextFile(out.tum_camera, preset.str());

  // reefmap layout without labels and classes: everything else (scene mesh, observed surface)
  // stays.
  const std::set<std::string> label_files = {"labels", "gt_labels", "labels.txt", "gt_labels.txt"};
  fs::create_directories(out.reefmap);
  for (const fs::directory_entry& e : fs::directory_iterator(out.labelled)) {
    const std::string name = e.path().filename().string();
    if (label_files.count(name) > 0 || name == "sequence.yaml") continue;
    fs::copy(e.path(), out.reefmap / name, fs::copy_options::recursive);
  }
  SequenceMetadata stripped = meta;
  stripped.classes = ClassList();
  WriteTextFile(out.reefmap / "sequence.yaml", SequenceMetadataToYaml(stripped));
  return out;
}

}  // namespace reefmap::testing
