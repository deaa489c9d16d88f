#pragma once
// What `reefmap info` reports about a sequence, computed by streaming every frame once.

#include <string>
#include <vector>

#include "reefmap/datasets/sequence_reader.h"

namespace reefmap {

struct DepthStatistics {
  std::size_t pixels = 0;        // pixels examined
  std::size_t valid_pixels = 0;  // pixels with valid depth
  double min_m = 0.0, median_m = 0.0, mean_m = 0.0, max_m = 0.0;  // over valid pixels
  double valid_fraction() const { return pixels ? double(valid_pixels) / double(pixels) : 0.0; }
};

struct SequenceSummary {
  SequenceInfo info;
  std::size_t good_frames = 0;
  std::vector<std::string> bad_frames;  // one reason per bad frame
  std::size_t frames_with_pose = 0;
  double duration_s = 0.0;              // last − first frame stamp
  double trajectory_length_m = 0.0;     // summed camera translation between consecutive poses
  double trajectory_rotation_deg = 0.0; // summed rotation between consecutive poses
  DepthStatistics depth;
  std::vector<std::size_t> label_pixels_per_class;  // in ClassList order (if labels exist)
};

struct SummaryOptions {
  std::size_t depth_stride_frames = 1;  // depth statistics over every N-th good frame
};

// Streams the whole sequence (rewinding first). Never throws for bad frames: they are listed.
SequenceSummary SummarizeSequence(SequenceReader& reader, const SummaryOptions& options = {});

}  // namespace reefmap
