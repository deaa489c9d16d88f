#pragma once
// The built `reefmap` CLI as a background process, for the tests that signal it (SIGKILL,
// SIGINT), race two of them on one folder, or run it with a resource limit of the kernel.

#include <functional>
#include <filesystem>
#include <string>
#include <sys/types.h>
#include <vector>

namespace reefmap::testing {

struct CliOptions {
  std::filesystem::path cwd;             // working folder (empty: the test's)
  std::vector<std::string> env;          // extra "NAME=value" entries
  long file_size_limit_bytes = -1;       // RLIMIT_FSIZE (SIGXFSZ ignored: writes fail with EFBIG)
};

class CliProcess {
 public:
  // Starts the CLI with `args`; stdout and stderr go to `log`.
  CliProcess(const std::vector<std::string>& args, const std::filesystem::path& log,
             const CliOptions& options = {});
  ~CliProcess();  // SIGKILLs and reaps a process still running
  CliProcess(const CliProcess&) = delete;
  CliProcess& operator=(const CliProcess&) = delete;

  pid_t pid() const { return pid_; }
  void Signal(int signal_number) const;
  // Whether it still runs (reaps it when it has ended).
  bool Running();
  // Waits for the end: the exit code, or 128 + the signal that ended it.
  int Wait();

 private:
  pid_t pid_ = -1;
  int status_ = -1;
};

// Polls `condition` every 2 ms until it holds or `timeout_s` passes; returns whether it held.
bool WaitFor(const std::function<bool()>& condition, double timeout_s);

// Runs the CLI to the end with `options`; returns the exit code (128 + signal when killed) and
// the output.
int RunCliWith(const std::vector<std::string>& args, const CliOptions& options, std::string* output);

}  // namespace reefmap::testing
