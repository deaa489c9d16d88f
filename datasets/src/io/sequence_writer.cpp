#include "reefmap/datasets/sequence_writer.h"

#include <cstdio>
#include <iomanip>
#include <random>
#include <sstream>

#include "reefmap/datasets/io/image_io.h"

namespace reefmap {
namespace fs = std::filesystem;

namespace {

std::string FrameFileName(std::size_t index) {
  std::ostringstream s;
  s << std::setw(6) << std::setfill('0') << index << ".png";
  return s.str();
}

}  // namespace

namespace {

const SequenceMetadata& Validated(const SequenceMetadata& metadata, const fs::path& folder) {
  metadata.Validate().WithContext(folder.string() + ": sequence metadata: ").ThrowIfError();
  return metadata;
}

}  // namespace

SequenceWriter::SequenceWriter(const fs::path& folder, const SequenceMetadata& metadata,
                               const SequenceWriterOptions& options)
    : metadata_(Validated(metadata, folder)), staging_(folder, options.overwrite) {
  folder_ = staging_.final_path();
  for (const char* sub : {"rgb", "depth"}) fs::create_directories(staging_.path() / sub);
  summary_.folder = folder_;
}

void SequenceWriter::Write(const Frame& frame) {
  const std::size_t index = rgb_.size();
  const std::string where = "frame " + std::to_string(index);
  frame.Validate(metadata_.camera).WithContext(folder_.string() + ": ").ThrowIfError();
  if (frame.rgb.empty()) throw InputError(where + ": rgb image is required");
  if (!rgb_.empty() && !(frame.stamp > rgb_.back().stamp)) {
    throw InputError(where + ": stamp " + std::to_string(frame.stamp) +
                     " does not increase after " + std::to_string(rgb_.back().stamp));
  }
  if (index > 0 && frame.labels.empty() != labels_.empty()) {
    throw InputError(where + ": labels must be present in every frame or in none");
  }
  if (index > 0 && frame.gt_labels.empty() != gt_labels_.empty()) {
    throw InputError(where + ": gt_labels must be present in every frame or in none");
  }
  if (index > 0 && frame.T_W_C_gt.has_value() != !odometry_.empty()) {
    throw InputError(where + ": T_W_C_gt must be present in every frame or in none");
  }
  const std::string name = FrameFileName(index);
  WriteRgbPng(staging_.path() / "rgb" / name, frame.rgb);
  rgb_.push_back({frame.stamp, "rgb/" + name});
  summary_.depth_pixels_clipped +=
      WriteDepthPng(staging_.path() / "depth" / name, frame.depth_m, metadata_.depth_scale);
  depth_.push_back({frame.stamp, "depth/" + name});
  if (!frame.labels.empty()) {
    fs::create_directories(staging_.path() / "labels");
    WriteLabelPng(staging_.path() / "labels" / name, frame.labels);
    labels_.push_back({frame.stamp, "labels/" + name});
  }
  if (!frame.gt_labels.empty()) {
    fs::create_directories(staging_.path() / "gt_labels");
    WriteLabelPng(staging_.path() / "gt_labels" / name, frame.gt_labels);
    gt_labels_.push_back({frame.stamp, "gt_labels/" + name});
  }
  if (frame.has_pose) {
    if (frame.T_W_C_gt) {
      groundtruth_.push_back({frame.stamp, *frame.T_W_C_gt});
      odometry_.push_back({frame.stamp, frame.T_W_C});
    } else {
      groundtruth_.push_back({frame.stamp, frame.T_W_C});
    }
  }
  ++summary_.frames;
}

SequenceWriteSummary SequenceWriter::Commit() {
  WriteTumIndex(staging_.path() / "rgb.txt", rgb_, "color images");
  WriteTumIndex(staging_.path() / "depth.txt", depth_, "depth images");
  if (!labels_.empty()) WriteTumIndex(staging_.path() / "labels.txt", labels_, "segmentation labels");
  if (!gt_labels_.empty()) {
    WriteTumIndex(staging_.path() / "gt_labels.txt", gt_labels_, "ground-truth labels");
  }
  if (!groundtruth_.empty()) WriteTumTrajectory(staging_.path() / "groundtruth.txt", groundtruth_);
  if (!odometry_.empty()) WriteTumTrajectory(staging_.path() / "odometry.txt", odometry_);
  if (!metadata_.scene_mesh.empty() && !fs::exists(staging_.path() / metadata_.scene_mesh)) {
    throw InputError(folder_.string() + ": scene_mesh '" + metadata_.scene_mesh +
                     "' was not written into the staging folder");
  }
  // sequence.yaml last: a folder with it is complete.
  WriteFileAtomically(staging_.path() / "sequence.yaml", SequenceMetadataToYaml(metadata_));
  staging_.Commit();
  return summary_;
}

}  // namespace reefmap
