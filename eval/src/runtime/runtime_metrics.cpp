#include "reefmap/eval/runtime/runtime_metrics.h"

#include <cmath>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>

#include "reefmap/datasets/io/tum_files.h"

namespace reefmap {
namespace {

// Stage names in order of first appearance, and per frame the summed time of each (nullopt
// where the frame did not run it).
struct StageTable {
  std::vector<std::string> stages;
  std::vector<std::vector<std::optional<double>>> ms;  // [frame][stage]
};

StageTable Tabulate(const std::vector<StageTimings>& frames) {
  StageTable table;
  for (const StageTimings& frame : frames) {
    std::vector<std::optional<double>> row(table.stages.size());
    for (const auto& [stage, ms] : frame.stages_ms) {
      std::size_t k = 0;
      while (k < table.stages.size() && table.stages[k] != stage) ++k;
      if (k == table.stages.size()) {
        table.stages.push_back(stage);
        row.emplace_back();
      }
      row[k] = row[k].value_or(0.0) + ms;
    }
    table.ms.push_back(std::move(row));
  }
  for (auto& row : table.ms) row.resize(table.stages.size());
  return table;
}

}  // namespace

RuntimeResult SummariseRuntime(const std::vector<StageTimings>& frames, const MapperStats& stats,
                               std::int64_t peak_rss_bytes) {
  const StageTable table = Tabulate(frames);
  RuntimeResult result;
  result.num_frames = frames.size();
  for (std::size_t k = 0; k < table.stages.size(); ++k) {
    std::vector<double> values;
    for (const auto& row : table.ms) {
      if (row[k]) values.push_back(*row[k]);
    }
    StageRuntime stage;
    stage.stage = table.stages[k];
    stage.num_frames = values.size();
    stage.ms = ComputeDistributionStats(std::move(values));
    result.stages.push_back(std::move(stage));
  }
  std::vector<double> totals;
  for (const StageTimings& frame : frames) totals.push_back(frame.TotalMs());
  double total_ms = 0.0;
  for (double t : totals) total_ms += t;
  result.frame_ms = ComputeDistributionStats(std::move(totals));
  result.total_time_s = total_ms / 1000.0;
  result.frames_per_second = result.total_time_s > 0.0
                                 ? static_cast<double>(frames.size()) / result.total_time_s
                                 : std::numeric_limits<double>::quiet_NaN();
  result.map_bytes = stats.map_bytes;
  result.num_elements = stats.num_elements;
  result.bytes_per_element = stats.bytes_per_element;
  result.peak_rss_bytes = peak_rss_bytes;
  return result;
}

std::int64_t ReadPeakRssBytes() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind("VmHWM:", 0) != 0) continue;
    std::istringstream fields(line.substr(6));
    std::int64_t kib = -1;
    if (fields >> kib) return kib * 1024;
  }
  return -1;
}

std::string TimingsCsv(const std::vector<StageTimings>& frames) {
  const StageTable table = Tabulate(frames);
  std::ostringstream out;
  out.precision(9);
  out << "frame";
  for (const std::string& stage : table.stages) out << ',' << stage << "_ms";
  out << ",total_ms\n";
  for (std::size_t f = 0; f < frames.size(); ++f) {
    out << f;
    for (const auto& cell : table.ms[f]) {
      out << ',';
      if (cell) out << *cell;
    }
    out << ',' << frames[f].TotalMs() << '\n';
  }
  return out.str();
}

void WriteTimingsCsv(const std::filesystem::path& file, const std::vector<StageTimings>& frames) {
  WriteFileAtomically(file, TimingsCsv(frames));
}

}  // namespace reefmap
