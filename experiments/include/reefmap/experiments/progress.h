#pragma once
// A progress bar with rate and ETA on stderr. On a terminal it redraws one line; otherwise
// (CI logs, files) it prints a line at every 10 % so logs stay short.

#include <chrono>
#include <cstddef>
#include <mutex>
#include <string>

namespace reefmap {

class ProgressBar {
 public:
  ProgressBar(std::string label, std::size_t total, bool enabled = true);
  ~ProgressBar();  // finishes the line
  void Advance(std::size_t steps = 1);
  void SetTotal(std::size_t total);

 private:
  void Draw(bool final);

  std::string label_;
  std::size_t total_, done_ = 0;
  bool enabled_, tty_;
  int last_decile_ = -1;
  std::chrono::steady_clock::time_point start_, last_draw_;
  std::mutex mutex_;
};

}  // namespace reefmap
