#pragma once
// Watches the machine's load while frame times are measured: a run on a machine whose load
// average exceeds its core count records wall-clock frame times that include waiting for a core
// (the CPU time of the mapping threads does not; see StageLap in core/mapping/mapper.h).

#include <atomic>
#include <condition_variable>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

namespace reefmap {

// The one-line warning for a highest 1-minute load average of `max_load` on `cores` cores, or
// nullopt when the load stayed within the cores (or is unknown: negative or NaN).
std::optional<std::string> LoadWarning(double max_load, int cores);

// The 1-minute load average (getloadavg), or −1 where the system does not report it.
double OneMinuteLoadAverage();

// Samples OneMinuteLoadAverage() every `period_s` seconds on a background thread from
// construction to Stop() (or destruction) and keeps the highest value, including one sample at
// each end.
class LoadMonitor {
 public:
  explicit LoadMonitor(double period_s = 2.0);
  ~LoadMonitor();
  LoadMonitor(const LoadMonitor&) = delete;
  LoadMonitor& operator=(const LoadMonitor&) = delete;

  // Stops sampling (idempotent) and returns the highest load seen.
  double Stop();

 private:
  void Sample();

  double period_s_;
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stop_ = false;
  double max_load_ = -1.0;
  std::thread thread_;
};

}  // namespace reefmap
