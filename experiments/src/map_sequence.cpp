#include "reefmap/experiments/map_sequence.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <new>
#include <unistd.h>

#include "reefmap/core/resource_limits.h"
#include "reefmap/experiments/interrupt.h"
#include "reefmap/experiments/progress.h"

namespace reefmap {

namespace {

// Beyond this, float32 coordinates are spaced more than 1 mm apart.
constexpr double kFarFromOriginM = 8192.0;

std::string Gigabytes(std::uint64_t bytes) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.2f GB", static_cast<double>(bytes) / (1024.0 * 1024.0 * 1024.0));
  return text;
}

// Fails the run when the process has grown past the map memory limit: the OOM killer would
// otherwise end the whole process (and every run of a sweep with it).
void CheckMemory(std::size_t frame_index, const Mapper& mapper) {
  const std::uint64_t limit = CurrentResourceLimits().max_map_bytes();
  const std::uint64_t resident = ResidentMemoryBytes();
  if (resident <= limit) return;
  throw InputError("frame " + std::to_string(frame_index) + ": the process holds " +
                   Gigabytes(resident) + " of memory (map of " +
                   std::to_string(mapper.Stats().num_elements) +
                   " elements), above the map memory limit max_map_memory_gb = " +
                   std::to_string(CurrentResourceLimits().max_map_memory_gb) +
                   " (raise it with --limit max_map_memory_gb=… or limits: in the config, or "
                   "coarsen the map)");
}

}  // namespace

std::uint64_t ResidentMemoryBytes() {
  std::FILE* f = std::fopen("/proc/self/statm", "r");
  if (f == nullptr) return 0;
  unsigned long long size_pages = 0, resident_pages = 0;
  const int n = std::fscanf(f, "%llu %llu", &size_pages, &resident_pages);
  std::fclose(f);
  if (n != 2) return 0;
  return static_cast<std::uint64_t>(resident_pages) * static_cast<std::uint64_t>(sysconf(_SC_PAGESIZE));
}

MapSequenceResult MapSequence(SequenceReader& reader, Mapper& mapper,
                              const MapSequenceOptions& options) {
  MapSequenceResult result;
  std::size_t total = reader.info().num_frames;
  if (options.max_frames > 0) total = std::min(total, options.max_frames);
  const auto start = std::chrono::steady_clock::now();
  bool warned_far = false;
  reader.Rewind();
  {
    ProgressBar progress(options.progress_label, total, options.show_progress);
    for (std::size_t n = 0; n < total; ++n) {
      ThrowIfInterrupted("while mapping frame " + std::to_string(n));
      ReadResult r = reader.Next();
      if (r.kind == ReadResult::Kind::kEnd) break;
      progress.Advance();
      if (r.kind == ReadResult::Kind::kBadFrame) {
        ++result.bad_frames;
        result.problems.push_back("bad frame: " + r.reason);
        continue;
      }
      if (options.prepare_frame) {
        const Status prepared = options.prepare_frame(&r.frame);
        if (!prepared.ok()) {
          ++result.rejected_frames;
          result.problems.push_back("rejected: " + prepared.message());
          continue;
        }
      }
      IntegrateResult ir;
      try {
        ir = mapper.Integrate(r.frame);
      } catch (const std::bad_alloc&) {
        throw InputError("frame " + std::to_string(r.index) +
                         ": out of memory while integrating it (the map held " +
                         std::to_string(mapper.Stats().num_elements) +
                         " elements); coarsen the map or give the run more memory");
      }
      if (!ir.status.ok()) {
        ++result.rejected_frames;
        result.problems.push_back("rejected: " + ir.status.message());
        continue;
      }
      if (!warned_far && r.frame.has_pose) {
        const double distance_m = r.frame.T_W_C.translation().cwiseAbs().maxCoeff();
        if (distance_m > kFarFromOriginM) {
          warned_far = true;
          // float32 map coordinates are spaced 2^(e − 23) there.
          const double spacing_m = std::ldexp(1.0, std::ilogb(distance_m) - 23);
          result.warnings.push_back(
              "warning: frame " + std::to_string(r.index) + ": the camera is " +
              std::to_string(distance_m) + " m from the origin, where map coordinates (float32) "
              "are spaced " + std::to_string(spacing_m * 1000.0) +
              " mm; subtract an origin from the poses for a map at full precision");
        }
      }
      if (options.on_frame) options.on_frame(r.frame);
      result.frames.push_back({r.index, r.frame.stamp, std::move(ir.timings)});
      CheckMemory(r.index, mapper);
    }
  }
  try {
    mapper.Finish();
  } catch (const std::bad_alloc&) {
    throw InputError("out of memory while finishing the map (" +
                     std::to_string(mapper.Stats().num_elements) + " elements)");
  }
  result.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

Status CheckFramePolicy(const MapSequenceResult& result, bool allow_bad_frames) {
  const std::size_t problems = result.bad_frames + result.rejected_frames;
  const std::string first = result.problems.empty() ? std::string() : "; first: " + result.problems.front();
  if (result.frames.empty()) {
    return Status::Error("no frame was mapped (" + std::to_string(result.bad_frames) + " bad, " +
                         std::to_string(result.rejected_frames) + " rejected" + first + ")");
  }
  if (problems > 0 && !allow_bad_frames) {
    return Status::Error(
        std::to_string(problems) + " of " + std::to_string(problems + result.frames.size()) +
        " frames could not be mapped (" + std::to_string(result.bad_frames) + " bad, " +
        std::to_string(result.rejected_frames) + " rejected" + first +
        "); to map the others, pass --allow-bad-frames (reefmap map) or set allow_bad_frames: "
        "true on the dataset (experiment configs)");
  }
  return Status::Ok();
}

}  // namespace reefmap
