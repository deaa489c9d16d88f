#pragma once
// Ctrl-C (SIGINT) and SIGTERM as a request to stop cleanly: the long loops (mapping frames,
// rendering frames, control steps, the runs of a sweep) check the request between steps and
// throw InterruptedError, so that staged folders are removed as the exception unwinds and
// complete results are kept. Both signals are handled alike.
//
// A process that does not reach a check soon (stuck in a long call into a library: a solver,
// a BVH build, a ray update) must still end: a second signal ends it at once (the default
// action), and a watchdog ends it `grace` seconds after the first signal (environment variable
// REEFMAP_STOP_GRACE_S, default kDefaultStopGraceSeconds) by re-raising that signal with its
// default action, after one line on stderr. What such a process leaves is what SIGKILL leaves:
// staging folders, which the next `reefmap run` removes; never a folder that looks complete.

#include <stdexcept>
#include <string>

namespace reefmap {

// Not an InputError: the input was fine, the user stopped the work (exit status 130).
class InterruptedError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

inline constexpr double kDefaultStopGraceSeconds = 10.0;
inline constexpr char kStopGraceEnvironmentVariable[] = "REEFMAP_STOP_GRACE_S";

// Installs the SIGINT and SIGTERM handlers and starts the watchdog (idempotent). Throws
// InputError when REEFMAP_STOP_GRACE_S is set but not a number of seconds >= 0.
void InstallInterruptHandlers();

// Whether a stop was requested (by a signal, or by RequestInterrupt).
bool InterruptRequested();

// Throws InterruptedError("interrupted " + where) when a stop was requested.
void ThrowIfInterrupted(const std::string& where);

// For tests and embedders: requests a stop, or clears the request (neither arms the watchdog).
void RequestInterrupt();
void ClearInterruptRequest();

}  // namespace reefmap
