#pragma once
// Writes a reefmap sequence folder (TUM-compatible layout):
//
//   <folder>/sequence.yaml            camera, depth scale, classes, scene mesh, provenance
//   <folder>/rgb/NNNNNN.png           8-bit colour
//   <folder>/depth/NNNNNN.png         16-bit, z-depth · depth_scale (0 = missing)
//   <folder>/labels/NNNNNN.png        16-bit class ids: the segmentation input (optional)
//   <folder>/gt_labels/NNNNNN.png     16-bit ground-truth class ids (optional)
//   <folder>/rgb.txt depth.txt labels.txt gt_labels.txt   TUM index files `stamp path`
//   <folder>/groundtruth.txt          exact T_W_C, `stamp tx ty tz qx qy qz qw`
//   <folder>/odometry.txt             drifting T_W_C estimate (only when frames carry one)
//
// Everything is written into a hidden staging folder beside <folder>; Commit() renames it into
// place, so an interrupted run never leaves a folder that looks complete.

#include <filesystem>

#include "reefmap/core/frame.h"
#include "reefmap/datasets/io/sequence_metadata.h"
#include "reefmap/datasets/io/staged_folder.h"
#include "reefmap/datasets/io/tum_files.h"

namespace reefmap {

struct SequenceWriterOptions {
  bool overwrite = false;  // replace an existing <folder> on Commit()
};

struct SequenceWriteSummary {
  std::size_t frames = 0;
  std::size_t depth_pixels_clipped = 0;  // valid depth beyond 65535 / depth_scale, written as 0
  std::filesystem::path folder;
};

class SequenceWriter {
 public:
  // Throws InputError when metadata is invalid or <folder> exists and overwrite is off.
  SequenceWriter(const std::filesystem::path& folder, const SequenceMetadata& metadata,
                 const SequenceWriterOptions& options = {});
  // Folder being written; extra files (the scene mesh) go here before Commit(). Destroying an
  // uncommitted writer removes it.
  const std::filesystem::path& staging_folder() const { return staging_.path(); }

  // Appends a frame: rgb and depth are required, labels and gt_labels optional but then
  // required for every frame. Frame::T_W_C goes to groundtruth.txt, unless T_W_C_gt is set:
  // then T_W_C_gt is the ground truth and T_W_C goes to odometry.txt. Stamps must increase.
  void Write(const Frame& frame);

  SequenceWriteSummary Commit();

 private:
  std::filesystem::path folder_;
  SequenceMetadata metadata_;
  StagedFolder staging_;
  std::vector<StampedPath> rgb_, depth_, labels_, gt_labels_;
  std::vector<StampedPose> groundtruth_, odometry_;
  SequenceWriteSummary summary_;
};

}  // namespace reefmap
