#pragma once
// Clocks every mapper uses to fill StageTimings: wall time (steady_clock) and the CPU time of the
// mapping thread(s) (ThreadCpuMs, core/parallelism.h).

#include <chrono>

#include "reefmap/core/mapping/mapper.h"
#include "reefmap/core/parallelism.h"

namespace reefmap {

using StageClock = std::chrono::steady_clock;

// Milliseconds elapsed since `start`.
inline double MsSince(StageClock::time_point start) {
  return std::chrono::duration<double, std::milli>(StageClock::now() - start).count();
}

// Successive laps: each Lap() returns the wall and CPU milliseconds since the previous one (or
// since construction). Use it on the thread that runs the stages.
class Stopwatch {
 public:
  StageLap Lap() {
    const auto now = StageClock::now();
    const double cpu = ThreadCpuMs();
    StageLap lap;
    lap.wall_ms = std::chrono::duration<double, std::milli>(now - last_).count();
    lap.cpu_ms = cpu - last_cpu_ms_;
    last_ = now;
    last_cpu_ms_ = cpu;
    return lap;
  }
  double LapMs() { return Lap().wall_ms; }

 private:
  StageClock::time_point last_ = StageClock::now();
  double last_cpu_ms_ = ThreadCpuMs();
};

}  // namespace reefmap
