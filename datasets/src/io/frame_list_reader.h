#pragma once
// The reader behind every format: a list of frames (stamps, image paths, poses) resolved when
// the sequence is opened, and images loaded one frame at a time.

#include <optional>
#include <vector>

#include "reefmap/datasets/sequence_reader.h"

namespace reefmap {

enum class DepthEncoding {
  kPng16,        // 16-bit PNG of z-depth · depth_scale
  kIclRawRange,  // ICL-NUIM raw text: Euclidean ray length per pixel, converted to z-depth
};

struct FrameEntry {
  double stamp = 0.0;
  std::filesystem::path rgb, depth, labels, gt_labels;  // empty when absent
  std::optional<SE3d> T_W_C;     // from the chosen pose source
  std::optional<SE3d> T_W_C_gt;  // exact pose when T_W_C comes from odometry
  std::string pose_problem;      // why T_W_C is missing although a trajectory exists
  std::filesystem::path pose_file;  // ICL raw: per-frame pose file, parsed when read
};

class FrameListReader : public SequenceReader {
 public:
  FrameListReader(SequenceInfo info, std::vector<FrameEntry> entries, DepthEncoding encoding,
                  double depth_unit_m);

  const SequenceInfo& info() const override { return info_; }
  ReadResult Next() override;
  void Rewind() override { next_ = 0; }

 private:
  Frame Load(const FrameEntry& entry, std::size_t index) const;

  SequenceInfo info_;
  std::vector<FrameEntry> entries_;
  DepthEncoding encoding_;
  double depth_unit_m_;
  std::vector<std::int32_t> class_lookup_;  // id → index in info_.classes, −1 = not a class
  std::size_t next_ = 0;
};

// ICL-NUIM raw pose file (cam_pos / cam_dir / cam_up) → T_W_C, with the camera frame of the
// ICL-NUIM tools (z along cam_dir, y along cam_up; hence fy < 0).
SE3d ReadIclRawPose(const std::filesystem::path& file);
// ICL-NUIM raw .depth text file → z-depth in metres.
cv::Mat ReadIclRawDepth(const std::filesystem::path& file, const PinholeCamera& camera,
                        double unit_m);

}  // namespace reefmap
