#include "reefmap/experiments/load_monitor.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace reefmap {

std::optional<std::string> LoadWarning(double max_load, int cores) {
  if (!(max_load >= 0.0) || cores < 1 || max_load <= cores) return std::nullopt;
  char line[256];
  std::snprintf(line, sizeof line,
                "warning: the load average reached %.1f on %d cores while frame times were "
                "measured; wall-clock frame times include waiting for a core, quote 'frame CPU "
                "time'",
                max_load, cores);
  return std::string(line);
}

double OneMinuteLoadAverage() {
  double load[1];
  return getloadavg(load, 1) == 1 ? load[0] : -1.0;
}

LoadMonitor::LoadMonitor(double period_s) : period_s_(period_s) {
  Sample();
  thread_ = std::thread([this] {
    std::unique_lock<std::mutex> lock(mutex_);
    while (!stop_) {
      wake_.wait_for(lock, std::chrono::duration<double>(period_s_));
      if (stop_) break;
      lock.unlock();
      Sample();
      lock.lock();
    }
  });
}

LoadMonitor::~LoadMonitor() { Stop(); }

double LoadMonitor::Stop() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (stop_) return max_load_;
    stop_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
  Sample();
  std::lock_guard<std::mutex> lock(mutex_);
  return max_load_;
}

void LoadMonitor::Sample() {
  const double load = OneMinuteLoadAverage();
  std::lock_guard<std::mutex> lock(mutex_);
  if (load > max_load_) max_load_ = load;
}

}  // namespace reefmap
