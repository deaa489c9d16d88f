#pragma once
// One streaming interface over every RGB-D source: reefmap sequences, TUM RGB-D recordings and
// ICL-NUIM (TUM layout and raw POV-Ray layout). Index files are read when the sequence is
// opened (errors there are fatal and thrown as InputError); images are read one frame at a time
// by Next(), which reports an unreadable frame as a bad frame with its reason and goes on.

#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>

#include "reefmap/core/class_list.h"
#include "reefmap/core/frame.h"
#include "reefmap/core/geometry/pinhole_camera.h"
#include "reefmap/datasets/io/association.h"
#include "reefmap/core/enum_names.h"

namespace reefmap {

enum class SequenceFormat { kAuto, kReefmap, kTum, kIcl };
template <>
struct EnumNames<SequenceFormat> {
  static constexpr const char* kWhat = "sequence format";
  static constexpr EnumNameEntry<SequenceFormat> kTable[] = {
      {SequenceFormat::kAuto, "auto"},
      {SequenceFormat::kReefmap, "reefmap"},
      {SequenceFormat::kTum, "tum"},
      {SequenceFormat::kIcl, "icl"},
  };
};

// Which trajectory provides Frame::T_W_C.
enum class PoseSource { kGroundTruth, kOdometry };
template <>
struct EnumNames<PoseSource> {
  static constexpr const char* kWhat = "pose source";
  static constexpr EnumNameEntry<PoseSource> kTable[] = {
      {PoseSource::kGroundTruth, "groundtruth"},
      {PoseSource::kOdometry, "odometry"},
  };
};

struct SequenceReadOptions {
  SequenceFormat format = SequenceFormat::kAuto;
  // Largest stamp difference for associating rgb, depth and label images (TUM's
  // associate.py default), seconds.
  double max_association_dt_s = 0.02;
  // kOdometry reads odometry.txt (a drifting estimate, reefmap sequences only); the exact pose
  // then goes to Frame::T_W_C_gt.
  PoseSource pose_source = PoseSource::kGroundTruth;
  // Interpolation of the trajectory at frame stamps.
  PoseInterpolationOptions pose_interpolation;
  // Camera preset name or file overriding the format's default intrinsics (TUM, ICL-NUIM).
  std::string camera_preset;
  // ICL-NUIM raw: metres per unit of the .depth files (Euclidean ray length).
  double icl_raw_depth_unit_m = 1.0;
  // ICL-NUIM raw: frame rate used to make stamps from frame numbers, Hz.
  double icl_raw_frame_rate_hz = 30.0;

  Status Validate() const;
};

struct SequenceInfo {
  std::filesystem::path folder;
  SequenceFormat format = SequenceFormat::kReefmap;
  std::string description;   // e.g. "TUM RGB-D (freiburg1 intrinsics)"
  PinholeCamera camera;
  double depth_scale = 5000.0;
  ClassList classes;
  std::size_t num_frames = 0;  // associated frames Next() will produce (good or bad)
  double first_stamp = 0.0;
  double last_stamp = 0.0;
  bool has_labels = false;
  bool has_gt_labels = false;
  bool has_trajectory = false;
  std::filesystem::path scene_mesh;  // absolute, or empty
  // The ground-truth trajectory file (TUM format; absolute), or empty (none, or ICL-NUIM raw
  // with one pose file per frame).
  std::filesystem::path ground_truth_file;
  std::map<std::string, std::string> provenance;
  std::size_t unmatched_rgb = 0;     // rgb images without a depth partner
  std::size_t unmatched_depth = 0;   // depth images without an rgb partner
};

struct ReadResult {
  enum class Kind { kFrame, kBadFrame, kEnd };
  Kind kind = Kind::kEnd;
  std::size_t index = 0;  // frame index (for kFrame and kBadFrame)
  Frame frame;            // valid for kFrame
  std::string reason;     // for kBadFrame: names the frame, file and problem
};

class SequenceReader {
 public:
  virtual ~SequenceReader() = default;
  virtual const SequenceInfo& info() const = 0;
  // The next frame in stamp order, a bad frame with its reason, or the end.
  virtual ReadResult Next() = 0;
  // Back to the first frame.
  virtual void Rewind() = 0;
};

// Detects the layout of `folder` (sequence.yaml → reefmap; scene_00_0000.* → ICL raw;
// associations.txt → ICL TUM layout; rgb.txt + depth.txt → TUM). Throws InputError naming the
// folder and what was looked for when nothing matches.
SequenceFormat DetectSequenceFormat(const std::filesystem::path& folder);

std::unique_ptr<SequenceReader> OpenSequence(const std::filesystem::path& folder,
                                             const SequenceReadOptions& options = {});

}  // namespace reefmap
