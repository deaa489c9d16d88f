// SIGINT and SIGTERM as a stop request, in a process of its own (death tests fork): the first
// signal only sets the request; a process that never reaches a check — stuck in a library call —
// is ended by the watchdog after the grace, by the signal it was sent; a second signal ends it at
// once; a malformed grace is an error.

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <thread>

#include <gtest/gtest.h>

#include "reefmap/core/status.h"
#include "reefmap/experiments/interrupt.h"

namespace reefmap {
namespace {

// A call that does not return to reefmap's checks for 20 s (100 times the grace these tests
// give): sleep_for resumes after the handler has run. Without the watchdog the child exits 3.
[[noreturn]] void StuckInALibraryCall() {
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (std::chrono::steady_clock::now() < until) std::this_thread::sleep_until(until);
  std::_Exit(3);
}

TEST(InterruptDeathTest, FirstSignalOnlyRequestsAStop) {
  EXPECT_EXIT(
      {
        setenv("REEFMAP_STOP_GRACE_S", "600", 1);
        InstallInterruptHandlers();
        std::raise(SIGTERM);
        try {
          ThrowIfInterrupted("in the test");
        } catch (const InterruptedError&) {
          std::_Exit(130);  // what the CLI does after cleaning up
        }
        std::_Exit(1);
      },
      ::testing::ExitedWithCode(130), "");
}

class StuckProcess : public ::testing::TestWithParam<int> {};

TEST_P(StuckProcess, EndsByTheSignalItWasSentAfterTheGrace) {
  const int signal_number = GetParam();
  EXPECT_EXIT(
      {
        setenv("REEFMAP_STOP_GRACE_S", "0.2", 1);
        InstallInterruptHandlers();
        std::raise(signal_number);
        if (!InterruptRequested()) std::_Exit(1);
        StuckInALibraryCall();
      },
      ::testing::KilledBySignal(signal_number),
      std::string("did not stop within 0.2 s of ") + (signal_number == SIGTERM ? "SIGTERM" : "SIGINT"));
}

INSTANTIATE_TEST_SUITE_P(InterruptDeathTest, StuckProcess, ::testing::Values(SIGINT, SIGTERM),
                         [](const ::testing::TestParamInfo<int>& info) {
                           return std::string(info.param == SIGINT ? "SIGINT" : "SIGTERM");
                         });

TEST(InterruptDeathTest, ASecondSignalEndsAStuckProcessAtOnce) {
  EXPECT_EXIT(
      {
        setenv("REEFMAP_STOP_GRACE_S", "600", 1);
        InstallInterruptHandlers();
        std::raise(SIGTERM);
        std::raise(SIGTERM);
        std::_Exit(1);
      },
      ::testing::KilledBySignal(SIGTERM), "");
}

TEST(InterruptDeathTest, AMalformedGraceIsAnErrorNamingTheVariable) {
  for (const char* bad : {"soon", "-1", "nan", "5s"}) {
    SCOPED_TRACE(bad);
    EXPECT_EXIT(
        {
          setenv("REEFMAP_STOP_GRACE_S", bad, 1);
          try {
            InstallInterruptHandlers();
          } catch (const InputError& e) {
            std::fprintf(stderr, "%s\n", e.what());
            std::_Exit(2);
          }
          std::_Exit(0);
        },
        ::testing::ExitedWithCode(2), "REEFMAP_STOP_GRACE_S='.*': expected a number of seconds");
  }
}

}  // namespace
}  // namespace reefmap
