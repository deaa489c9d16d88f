#include "reefmap/experiments/interrupt.h"

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <semaphore.h>
#include <sstream>
#include <string>
#include <thread>
#include <unistd.h>

#include "reefmap/core/status.h"

namespace reefmap {
namespace {

std::atomic<bool> g_requested{false};
std::atomic<int> g_signal{0};  // the first SIGINT or SIGTERM received
std::atomic<double> g_grace_s{kDefaultStopGraceSeconds};
static_assert(std::atomic<bool>::is_always_lock_free, "the signal handler needs a lock-free flag");
static_assert(std::atomic<int>::is_always_lock_free, "the signal handler needs a lock-free int");

// Posted by the handler (sem_post is async-signal-safe), waited on by the watchdog thread. Never
// destroyed: the thread may still wait on it while the process exits.
sem_t* Wakeup() {
  static sem_t* semaphore = [] {
    auto* s = new sem_t;
    sem_init(s, 0, 0);
    return s;
  }();
  return semaphore;
}

extern "C" void OnInterruptSignal(int signal_number) {
  const int saved_errno = errno;
  g_requested.store(true, std::memory_order_relaxed);
  int none = 0;
  if (g_signal.compare_exchange_strong(none, signal_number)) sem_post(Wakeup());
  errno = saved_errno;
}

void WriteToStderr(const std::string& text) {
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(STDERR_FILENO, text.data() + done, text.size() - done);
    if (n <= 0 && errno != EINTR) return;
    if (n > 0) done += static_cast<std::size_t>(n);
  }
}

// Runs on its own thread, not in the handler, so it may format and sleep. Waits for the first
// signal, then gives the process the grace period to stop cleanly; a process
// still alive after it is stuck where no check reaches (a long call into a library), and ends
// by the signal it was sent, as if it had no handler.
void Watchdog() {
  while (sem_wait(Wakeup()) != 0) {
  }
  const double grace_s = g_grace_s.load();
  std::this_thread::sleep_for(std::chrono::duration<double>(grace_s));
  const int signal_number = g_signal.load();
  std::ostringstream grace;
  grace << grace_s;
  WriteToStderr("reefmap: did not stop within " + grace.str() + " s of " +
                (signal_number == SIGTERM ? "SIGTERM" : "SIGINT") +
                "; ending now without cleaning up (the next `reefmap run` removes the unfinished "
                "folders)\n");
  std::signal(signal_number, SIG_DFL);
  std::raise(signal_number);
  std::_Exit(128 + signal_number);  // not reached unless the signal is blocked
}

double GraceFromEnvironment() {
  const char* text = std::getenv(kStopGraceEnvironmentVariable);
  if (text == nullptr || *text == '\0') return kDefaultStopGraceSeconds;
  char* end = nullptr;
  const double value = std::strtod(text, &end);
  if (end == text || *end != '\0' || !std::isfinite(value) || value < 0.0) {
    throw InputError(std::string(kStopGraceEnvironmentVariable) + "='" + text +
                     "': expected a number of seconds >= 0");
  }
  return value;
}

}  // namespace

void InstallInterruptHandlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    g_grace_s.store(GraceFromEnvironment());
    Wakeup();
    std::thread(Watchdog).detach();
    struct sigaction action {};
    action.sa_handler = OnInterruptSignal;
    sigemptyset(&action.sa_mask);
    action.sa_flags = SA_RESETHAND;  // the second signal takes the default action: exit at once
    sigaction(SIGINT, &action, nullptr);
    sigaction(SIGTERM, &action, nullptr);
  });
}

bool InterruptRequested() { return g_requested.load(std::memory_order_relaxed); }

void ThrowIfInterrupted(const std::string& where) {
  if (InterruptRequested()) throw InterruptedError("interrupted " + where);
}

void RequestInterrupt() { g_requested.store(true); }
void ClearInterruptRequest() { g_requested.store(false); }

}  // namespace reefmap
