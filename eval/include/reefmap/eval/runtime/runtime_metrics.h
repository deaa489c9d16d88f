#pragma once
// Runtime and memory of a mapping run: per-stage statistics over frames, throughput, map size
// and the process's peak resident memory; per-frame timings as CSV.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "reefmap/core/mapping/mapper.h"
#include "reefmap/eval/stats/distribution_stats.h"

namespace reefmap {

struct StageRuntime {
  std::string stage;
  std::size_t num_frames = 0;  // frames that ran the stage
  DistributionStats ms;        // per-frame wall time of the stage, milliseconds
  DistributionStats cpu_ms;    // per-frame CPU time of the mapping thread(s) in the stage, ms
};

struct RuntimeResult {
  std::size_t num_frames = 0;
  std::vector<StageRuntime> stages;  // in order of first appearance
  DistributionStats frame_ms;        // per-frame total wall time over stages, milliseconds
  // Per-frame total CPU time of the mapping thread(s) over stages (StageLap), milliseconds;
  // frames whose stages lack a CPU time are left out (count says how many were measured).
  DistributionStats frame_cpu_ms;
  double total_time_s = 0.0;         // sum of all stage times
  double frames_per_second = 0.0;    // num_frames / total_time_s (NaN when the total is 0)
  std::size_t map_bytes = 0;         // MapperStats::map_bytes
  std::size_t num_elements = 0;      // MapperStats::num_elements
  std::size_t bytes_per_element = 0; // MapperStats::bytes_per_element
  std::int64_t peak_rss_bytes = -1;  // process peak resident set (VmHWM), -1 when unknown
};

// Summarises `frames` (one StageTimings per integrated frame). A stage listed twice within one
// frame counts with its summed time. `peak_rss_bytes` is usually ReadPeakRssBytes().
RuntimeResult SummariseRuntime(const std::vector<StageTimings>& frames, const MapperStats& stats,
                               std::int64_t peak_rss_bytes);

// VmHWM of this process from /proc/self/status in bytes, -1 where unavailable.
std::int64_t ReadPeakRssBytes();

// Lowers this process's peak resident set to what it holds now, after handing freed heap back to
// the system (Linux: malloc_trim, then "5" written to /proc/self/clear_refs), so that a later
// ReadPeakRssBytes() is the peak since this call rather than since the process started. False
// where the kernel does not offer it; the peak then stays the process's.
bool ResetPeakRss();

// One row per frame (`frame,<stage>_ms…,total_ms,<stage>_cpu_ms…,total_cpu_ms`): wall times, then
// CPU times of the mapping thread(s), stages in order of first appearance; a stage a frame did
// not run, or a CPU time that was not measured, is an empty cell.
std::string TimingsCsv(const std::vector<StageTimings>& frames);

// Writes TimingsCsv atomically; throws InputError naming the file when it cannot be written.
void WriteTimingsCsv(const std::filesystem::path& file, const std::vector<StageTimings>& frames);

}  // namespace reefmap
