#include "reefmap/experiments/progress.h"

#include <cstdio>
#include <unistd.h>

namespace reefmap {

ProgressBar::ProgressBar(std::string label, std::size_t total, bool enabled)
    : label_(std::move(label)),
      total_(total),
      enabled_(enabled),
      tty_(isatty(fileno(stderr)) != 0),
      start_(std::chrono::steady_clock::now()),
      last_draw_(start_) {}

ProgressBar::~ProgressBar() {
  std::lock_guard<std::mutex> lock(mutex_);
  Draw(true);
}

void ProgressBar::SetTotal(std::size_t total) {
  std::lock_guard<std::mutex> lock(mutex_);
  total_ = total;
}

void ProgressBar::Advance(std::size_t steps) {
  std::lock_guard<std::mutex> lock(mutex_);
  done_ += steps;
  Draw(false);
}

void ProgressBar::Draw(bool final) {
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double fraction = total_ ? static_cast<double>(done_) / static_cast<double>(total_) : 1.0;
  const int decile = static_cast<int>(fraction * 10.0);
  if (!final) {
    if (tty_ && now - last_draw_ < std::chrono::milliseconds(100)) return;
    if (!tty_ && (decile == last_decile_ || done_ >= total_)) return;  // the final line says 100 %
  }
  last_draw_ = now;
  last_decile_ = decile;
  const double rate = elapsed > 0.0 ? static_cast<double>(done_) / elapsed : 0.0;
  const double eta = rate > 0.0 && total_ > done_ ? static_cast<double>(total_ - done_) / rate : 0.0;
  constexpr int kWidth = 28;
  const int filled = static_cast<int>(fraction * kWidth + 0.5);
  std::string bar(static_cast<std::size_t>(filled), '#');
  bar.resize(kWidth, '.');
  std::fprintf(stderr, "%s%s [%s] %zu/%zu  %.1f/s  %s %.0fs%s", tty_ ? "\r" : "", label_.c_str(),
               bar.c_str(), done_, total_, rate, final ? "took" : "eta", final ? elapsed : eta,
               tty_ && !final ? "" : "\n");
  std::fflush(stderr);
}

}  // namespace reefmap
