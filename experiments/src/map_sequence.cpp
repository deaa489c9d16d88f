#include "reefmap/experiments/map_sequence.h"

#include <algorithm>
#include <chrono>
#include "reefmap/experiments/progress.h"

namespace reefmap {

MapSequenceResult MapSequence(SequenceReader& reader, Mapper& mapper,
                              const MapSequenceOptions& options) {
  MapSequenceResult result;
  std::size_t total = reader.info().num_frames;
  if (options.max_frames > 0) total = std::min(total, options.max_frames);
  const auto start = std::chrono::steady_clock::now();
  reader.Rewind();
  {
    ProgressBar progress(options.progress_label, total, options.show_progress);
    for (std::size_t n = 0; n < total; ++n) {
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
      IntegrateResult ir = mapper.Integrate(r.frame);
      if (!ir.status.ok()) {
        ++result.rejected_frames;
        result.problems.push_back("rejected: " + ir.status.message());
        continue;
      }
      if (options.on_frame) options.on_frame(r.frame);
      result.frames.push_back({r.index, r.frame.stamp, std::move(ir.timings)});
    }
  }
  mapper.Finish();
  result.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace reefmap
