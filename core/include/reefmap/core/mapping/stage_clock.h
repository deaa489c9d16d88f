#pragma once
// Wall-clock helpers every mapper uses to fill StageTimings.

#include <chrono>

namespace reefmap {

using StageClock = std::chrono::steady_clock;

// Milliseconds elapsed since `start`.
inline double MsSince(StageClock::time_point start) {
  return std::chrono::duration<double, std::milli>(StageClock::now() - start).count();
}

// Successive laps: each LapMs() returns the milliseconds since the previous one (or since
// construction).
class Stopwatch {
 public:
  double LapMs() {
    const auto now = StageClock::now();
    const double ms = std::chrono::duration<double, std::milli>(now - last_).count();
    last_ = now;
    return ms;
  }

 private:
  StageClock::time_point last_ = StageClock::now();
};

}  // namespace reefmap
