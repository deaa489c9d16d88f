#include "reefmap/experiments/map_sequence.h"

#include <algorithm>
#include <chrono>
#include <iomanip>
#include <sstream>

#include "reefmap/datasets/io/tum_files.h"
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
      IntegrateResult ir = mapper.Integrate(r.frame);
      if (!ir.status.ok()) {
        ++result.rejected_frames;
        result.problems.push_back("rejected: " + ir.status.message());
        continue;
      }
      result.frames.push_back({r.index, r.frame.stamp, std::move(ir.timings)});
    }
  }
  mapper.Finish();
  result.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

void WriteTimingsCsv(const std::string& path, const std::vector<FrameRecord>& frames) {
  std::vector<std::string> stages;
  for (const FrameRecord& f : frames) {
    for (const auto& [name, ms] : f.timings.stages_ms) {
      if (std::find(stages.begin(), stages.end(), name) == stages.end()) stages.push_back(name);
    }
  }
  std::ostringstream out;
  out << "frame,stamp";
  for (const auto& s : stages) out << ',' << s << "_ms";
  out << ",total_ms\n" << std::fixed;
  for (const FrameRecord& f : frames) {
    out << f.index << ',' << std::setprecision(6) << f.stamp << std::setprecision(4);
    for (const auto& s : stages) {
      double ms = 0.0;
      for (const auto& [name, value] : f.timings.stages_ms) {
        if (name == s) ms += value;
      }
      out << ',' << ms;
    }
    out << ',' << f.timings.TotalMs() << '\n';
  }
  WriteFileAtomically(path, out.str());
}

}  // namespace reefmap
