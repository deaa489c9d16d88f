#pragma once
// Ctrl-C (SIGINT) and SIGTERM as a request to stop cleanly: the long loops (mapping frames,
// rendering frames, control steps, the runs of a sweep) check the request between steps and
// throw InterruptedError, so that staged folders are removed as the exception unwinds and
// complete results are kept. A second signal ends the process at once (the default action).

#include <stdexcept>
#include <string>

namespace reefmap {

// Not an InputError: the input was fine, the user stopped the work (exit status 130).
class InterruptedError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Installs the SIGINT and SIGTERM handlers (idempotent).
void InstallInterruptHandlers();

// Whether a stop was requested (by a signal, or by RequestInterrupt).
bool InterruptRequested();

// Throws InterruptedError("interrupted " + where) when a stop was requested.
void ThrowIfInterrupted(const std::string& where);

// For tests and embedders: requests a stop, or clears the request.
void RequestInterrupt();
void ClearInterruptRequest();

}  // namespace reefmap
