#include "reefmap/experiments/interrupt.h"

#include <atomic>
#include <csignal>

namespace reefmap {
namespace {

std::atomic<bool> g_requested{false};
static_assert(std::atomic<bool>::is_always_lock_free, "the signal handler needs a lock-free flag");

extern "C" void OnInterruptSignal(int) { g_requested.store(true, std::memory_order_relaxed); }

}  // namespace

void InstallInterruptHandlers() {
  struct sigaction action {};
  action.sa_handler = OnInterruptSignal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESETHAND;  // the second signal takes the default action: exit at once
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

bool InterruptRequested() { return g_requested.load(std::memory_order_relaxed); }

void ThrowIfInterrupted(const std::string& where) {
  if (InterruptRequested()) throw InterruptedError("interrupted " + where);
}

void RequestInterrupt() { g_requested.store(true); }
void ClearInterruptRequest() { g_requested.store(false); }

}  // namespace reefmap
