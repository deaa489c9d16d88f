#include "reefmap/eval/runtime/runtime_metrics.h"

#include <cmath>
#include <fstream>
#if defined(__GLIBC__)
#include <malloc.h>
#endif
#include <limits>
#include <optional>
#include <sstream>

#include "reefmap/datasets/io/tum_files.h"

namespace reefmap {
namespace {

// Stage names in order of first appearance, and per frame the summed wall and CPU time of each
// (nullopt where the frame did not run it, or for CPU time did not measure it).
struct StageTable {
  std::vector<std::string> stages;
  std::vector<std::vector<std::optional<double>>> ms;      // [frame][stage]
  std::vector<std::vector<std::optional<double>>> cpu_ms;  // [frame][stage]
};

void AddTo(std::optional<double>* cell, double ms) { *cell = cell->value_or(0.0) + ms; }

StageTable Tabulate(const std::vector<StageTimings>& frames) {
  StageTable table;
  for (const StageTimings& frame : frames) {
    std::vector<std::optional<double>> row(table.stages.size()), cpu_row(table.stages.size());
    // A stage listed twice has a CPU time only when both entries have one.
    std::vector<bool> cpu_missing(table.stages.size(), false);
    for (std::size_t i = 0; i < frame.stages_ms.size(); ++i) {
      const auto& [stage, ms] = frame.stages_ms[i];
      std::size_t k = 0;
      while (k < table.stages.size() && table.stages[k] != stage) ++k;
      if (k == table.stages.size()) {
        table.stages.push_back(stage);
        row.emplace_back();
        cpu_row.emplace_back();
        cpu_missing.push_back(false);
      }
      AddTo(&row[k], ms);
      const double cpu = frame.CpuMs(i);
      if (std::isnan(cpu)) {
        cpu_missing[k] = true;
      } else {
        AddTo(&cpu_row[k], cpu);
      }
    }
    for (std::size_t k = 0; k < cpu_row.size(); ++k) {
      if (cpu_missing[k]) cpu_row[k].reset();
    }
    table.ms.push_back(std::move(row));
    table.cpu_ms.push_back(std::move(cpu_row));
  }
  for (auto& row : table.ms) row.resize(table.stages.size());
  for (auto& row : table.cpu_ms) row.resize(table.stages.size());
  return table;
}

}  // namespace

RuntimeResult SummariseRuntime(const std::vector<StageTimings>& frames, const MapperStats& stats,
                               std::int64_t peak_rss_bytes) {
  const StageTable table = Tabulate(frames);
  RuntimeResult result;
  result.num_frames = frames.size();
  for (std::size_t k = 0; k < table.stages.size(); ++k) {
    std::vector<double> values, cpu_values;
    for (std::size_t f = 0; f < table.ms.size(); ++f) {
      if (table.ms[f][k]) values.push_back(*table.ms[f][k]);
      if (table.cpu_ms[f][k]) cpu_values.push_back(*table.cpu_ms[f][k]);
    }
    StageRuntime stage;
    stage.stage = table.stages[k];
    stage.num_frames = values.size();
    stage.ms = ComputeDistributionStats(std::move(values));
    stage.cpu_ms = ComputeDistributionStats(std::move(cpu_values));
    result.stages.push_back(std::move(stage));
  }
  std::vector<double> totals, cpu_totals;
  for (const StageTimings& frame : frames) {
    totals.push_back(frame.TotalMs());
    const double cpu = frame.TotalCpuMs();
    if (!std::isnan(cpu)) cpu_totals.push_back(cpu);
  }
  result.frame_cpu_ms = ComputeDistributionStats(std::move(cpu_totals));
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

bool ResetPeakRss() {
#if defined(__GLIBC__)
  malloc_trim(0);
#endif
  std::ofstream clear_refs("/proc/self/clear_refs");
  if (!clear_refs) return false;
  clear_refs << "5";
  clear_refs.flush();
  return static_cast<bool>(clear_refs);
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
  out << ",total_ms";
  for (const std::string& stage : table.stages) out << ',' << stage << "_cpu_ms";
  out << ",total_cpu_ms\n";
  auto cells = [&out](const std::vector<std::optional<double>>& row) {
    for (const auto& cell : row) {
      out << ',';
      if (cell) out << *cell;
    }
  };
  for (std::size_t f = 0; f < frames.size(); ++f) {
    out << f;
    cells(table.ms[f]);
    out << ',' << frames[f].TotalMs();
    cells(table.cpu_ms[f]);
    out << ',';
    const double cpu = frames[f].TotalCpuMs();
    if (!std::isnan(cpu)) out << cpu;
    out << '\n';
  }
  return out.str();
}

void WriteTimingsCsv(const std::filesystem::path& file, const std::vector<StageTimings>& frames) {
  WriteFileAtomically(file, TimingsCsv(frames));
}

}  // namespace reefmap
