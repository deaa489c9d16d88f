#pragma once
// Streams a sequence through a mapper: the loop shared by `reefmap map` and `reefmap run`.

#include <functional>
#include <string>
#include <vector>

#include "reefmap/core/mapping/mapper.h"
#include "reefmap/datasets/sequence_reader.h"

namespace reefmap {

struct MapSequenceOptions {
  std::size_t max_frames = 0;   // 0 = every frame
  bool show_progress = true;    // progress bar on stderr
  std::string progress_label = "mapping";
  // Optional: adjusts each frame before integration (e.g. its segmentation source); an error
  // rejects the frame.
  std::function<Status(Frame*)> prepare_frame;
  std::function<void(const Frame&)> on_frame;  // optional: sees every integrated frame
};

struct FrameRecord {
  std::size_t index = 0;
  double stamp = 0.0;
  StageTimings timings;          // empty for bad or rejected frames
};

struct MapSequenceResult {
  std::vector<FrameRecord> frames;     // integrated frames, in order
  std::vector<std::string> problems;   // bad frames (reader) and rejected frames (mapper)
  std::vector<std::string> warnings;   // integrated, but suspect (e.g. a pose far from the origin)
  std::size_t bad_frames = 0;          // the reader could not load them
  std::size_t rejected_frames = 0;     // the mapper refused them (NaN pose, wrong size, …)
  double wall_time_s = 0.0;            // integration + Finish()
};

// Rewinds the reader, integrates frames (up to max_frames), then calls Finish(). Throws
// InterruptedError when a stop is requested (interrupt.h), and InputError naming the frame when
// the mapper runs out of memory or the process grows past max_map_memory_gb (resource_limits.h):
// the run fails with a message instead of the process being killed.
MapSequenceResult MapSequence(SequenceReader& reader, Mapper& mapper,
                              const MapSequenceOptions& options = {});

// The bad-frame policy of `reefmap map` and `reefmap run`: a frame the reader could not load or
// the mapper rejected fails the map, unless `allow_bad_frames` (then they are listed in log.txt
// and counted); a map of no frame at all always fails.
Status CheckFramePolicy(const MapSequenceResult& result, bool allow_bad_frames);

// Resident memory of this process in bytes (Linux /proc/self/statm), 0 where unknown.
std::uint64_t ResidentMemoryBytes();

}  // namespace reefmap
