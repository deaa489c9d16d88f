#include "reefmap/datasets/sequence_writer.h"

#include <cstdio>
#include <iomanip>
#include <random>
#include <sstream>

#include "reefmap/datasets/io/image_io.h"

namespace reefmap {
namespace fs = std::filesystem;

namespace {

fs::path StagingFolderFor(const fs::path& folder) {
  std::random_device rd;
  std::ostringstream name;
  name << "." << folder.filename().string() << ".partial-" << std::hex << rd();
  return folder.parent_path() / name.str();
}

std::string FrameFileName(std::size_t index) {
  std::ostringstream s;
  s << std::setw(6) << std::setfill('0') << index << ".png";
  return s.str();
}

}  // namespace

SequenceWriter::SequenceWriter(const fs::path& folder, const SequenceMetadata& metadata,
                               const SequenceWriterOptions& options)
    : folder_(fs::absolute(folder).lexically_normal()), metadata_(metadata), options_(options) {
  if (folder_.filename().empty()) folder_ = folder_.parent_path();
  metadata_.Validate().WithContext(folder_.string() + ": sequence metadata: ").ThrowIfError();
  if (fs::exists(folder_) && !options_.overwrite) {
    throw InputError(folder_.string() + ": already exists (choose another folder or overwrite)");
  }
  fs::create_directories(folder_.parent_path());
  staging_ = StagingFolderFor(folder_);
  for (const char* sub : {"rgb", "depth"}) fs::create_directories(staging_ / sub);
  summary_.folder = folder_;
}

SequenceWriter::~SequenceWriter() {
  if (!committed_) {
    std::error_code ec;
    fs::remove_all(staging_, ec);
  }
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
  WriteRgbPng(staging_ / "rgb" / name, frame.rgb);
  rgb_.push_back({frame.stamp, "rgb/" + name});
  summary_.depth_pixels_clipped +=
      WriteDepthPng(staging_ / "depth" / name, frame.depth_m, metadata_.depth_scale);
  depth_.push_back({frame.stamp, "depth/" + name});
  if (!frame.labels.empty()) {
    fs::create_directories(staging_ / "labels");
    WriteLabelPng(staging_ / "labels" / name, frame.labels);
    labels_.push_back({frame.stamp, "labels/" + name});
  }
  if (!frame.gt_labels.empty()) {
    fs::create_directories(staging_ / "gt_labels");
    WriteLabelPng(staging_ / "gt_labels" / name, frame.gt_labels);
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
  if (committed_) throw InputError(folder_.string() + ": sequence already committed");
  WriteTumIndex(staging_ / "rgb.txt", rgb_, "color images");
  WriteTumIndex(staging_ / "depth.txt", depth_, "depth images");
  if (!labels_.empty()) WriteTumIndex(staging_ / "labels.txt", labels_, "segmentation labels");
  if (!gt_labels_.empty()) {
    WriteTumIndex(staging_ / "gt_labels.txt", gt_labels_, "ground-truth labels");
  }
  if (!groundtruth_.empty()) WriteTumTrajectory(staging_ / "groundtruth.txt", groundtruth_);
  if (!odometry_.empty()) WriteTumTrajectory(staging_ / "odometry.txt", odometry_);
  if (!metadata_.scene_mesh.empty() && !fs::exists(staging_ / metadata_.scene_mesh)) {
    throw InputError(folder_.string() + ": scene_mesh '" + metadata_.scene_mesh +
                     "' was not written into the staging folder");
  }
  // sequence.yaml last: a folder with it is complete.
  WriteFileAtomically(staging_ / "sequence.yaml", SequenceMetadataToYaml(metadata_));
  if (fs::exists(folder_)) fs::remove_all(folder_);
  fs::rename(staging_, folder_);
  committed_ = true;
  return summary_;
}

}  // namespace reefmap
