#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <mutex>
#include <new>
#include <set>
#include <stdexcept>
#include <thread>
#include <vector>

#include <time.h>

#include <gtest/gtest.h>

#include "reefmap/core/parallelism.h"

namespace reefmap {
namespace {

// Distinct threads that ran chunks of a loop over `n` indices on `threads` threads.
std::size_t ThreadsUsed(int n, int threads) {
  std::mutex mutex;
  std::set<std::thread::id> ids;
  ParallelFor(0, n, 1, threads, [&](int) {
    // Long enough per index that a helper gets to take some.
    volatile double x = 0.0;
    for (int k = 0; k < 20000; ++k) x += std::sqrt(static_cast<double>(k));
    std::lock_guard<std::mutex> lock(mutex);
    ids.insert(std::this_thread::get_id());
  });
  return ids.size();
}

TEST(Parallelism, ConfiguresTheCallingThreadOnly) {
  int threads_in_worker = 0;
  std::size_t used_in_worker = 0;
  std::thread worker([&] {
    ConfigureParallelismForThisThread(1);
    threads_in_worker = MaxThreadsForThisThread();
    used_in_worker = ThreadsUsed(64, 0);
  });
  worker.join();
  EXPECT_EQ(threads_in_worker, 1);
  EXPECT_EQ(used_in_worker, 1u);
  // A thread that was not configured keeps the process default.
  int untouched = -1;
  std::thread other([&] { untouched = MaxThreadsForThisThread(); });
  other.join();
  EXPECT_EQ(untouched, MaxThreadsForThisThread());
  std::thread reset([&] {
    ConfigureParallelismForThisThread(3);
    ConfigureParallelismForThisThread(0);
    untouched = MaxThreadsForThisThread();
  });
  reset.join();
  EXPECT_EQ(untouched, MaxThreadsForThisThread());
}

// The jobs share the process default (the cores, or OMP_NUM_THREADS when it is set; the CLI test
// CliRun.ThreadsPerRun… sets it).
TEST(Parallelism, ThreadsPerJobShareTheProcessDefault) {
  ConfigureParallelismForThisThread(0);
  const int process_default = MaxThreadsForThisThread();
  const char* env = std::getenv("OMP_NUM_THREADS");
  EXPECT_EQ(process_default, env && std::atoi(env) > 0 ? std::atoi(env) : HardwareThreads());
  EXPECT_EQ(ThreadsPerJob(1), process_default);
  EXPECT_EQ(ThreadsPerJob(0), process_default);
  EXPECT_EQ(ThreadsPerJob(2), std::max(1, process_default / 2));
  EXPECT_EQ(ThreadsPerJob(process_default), 1);
  EXPECT_EQ(ThreadsPerJob(1000), 1);
}

// Every index exactly once, for ranges that are not a multiple of the grain, empty ranges,
// negative starts and more threads than indices.
TEST(ParallelFor, VisitsEveryIndexExactlyOnce) {
  for (int threads : {1, 2, 3, 8}) {
    for (int grain : {1, 3, 64}) {
      for (auto [begin, end] : {std::pair{0, 0}, std::pair{5, 4}, std::pair{0, 1},
                                std::pair{-7, 200}, std::pair{10, 1000}}) {
        std::vector<std::atomic<int>> visits(std::max(0, end - begin));
        ParallelFor(begin, end, grain, threads, [&](int i) { ++visits[i - begin]; });
        for (std::size_t i = 0; i < visits.size(); ++i) {
          ASSERT_EQ(visits[i].load(), 1) << "index " << begin + static_cast<int>(i) << ", threads "
                                         << threads << ", grain " << grain;
        }
      }
    }
  }
}

TEST(ParallelFor, ChunksAreConsecutiveGrainsOfTheRange) {
  std::mutex mutex;
  std::set<std::pair<int, int>> chunks;
  ParallelForChunks(3, 40, 8, 4, [&](int b, int e) {
    std::lock_guard<std::mutex> lock(mutex);
    chunks.insert({b, e});
  });
  const std::set<std::pair<int, int>> expected = {{3, 11}, {11, 19}, {19, 27}, {27, 35}, {35, 40}};
  EXPECT_EQ(chunks, expected);
}

TEST(ParallelFor, UsesHelpersWhenAskedAndOnlyTheCallerForOneThread) {
  EXPECT_EQ(ThreadsUsed(64, 1), 1u);
  // A helper joins when the machine lets it: the caller may finish every chunk alone, so the
  // loop is repeated until one does (at most a few tries on a loaded machine).
  std::size_t most = 0;
  for (int attempt = 0; attempt < 50 && most < 2; ++attempt) most = std::max(most, ThreadsUsed(64, 2));
  EXPECT_EQ(most, 2u);
}

// The caller works through the first half of the chunks in order and a helper starts at the
// second half's first chunk, so that loop after loop each thread touches the same part of the
// data (and keeps it in its own core's cache). A helper that joins late starts where the
// second half has got to; one that never joins leaves the caller every chunk.
TEST(ParallelFor, CallerTakesTheFirstHalfInOrderAndAHelperStartsTheSecond) {
  // An attempt shows the layout when the caller started at once (chunk 0) and a helper joined;
  // on a loaded machine either may be descheduled first, so some attempts show nothing.
  int shown = 0;
  for (int attempt = 0; attempt < 50 && shown < 3; ++attempt) {
    std::mutex mutex;
    std::vector<int> by_caller, by_helper;
    const std::thread::id caller = std::this_thread::get_id();
    ParallelForChunks(0, 20, 1, 2, [&](int b, int) {
      {
        std::lock_guard<std::mutex> lock(mutex);
        (std::this_thread::get_id() == caller ? by_caller : by_helper).push_back(b);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    });
    ASSERT_EQ(by_caller.size() + by_helper.size(), 20u);
    // Whatever the timing, the caller takes chunks in ascending order (its segment from the
    // front, then what is left of the helper's).
    EXPECT_TRUE(std::is_sorted(by_caller.begin(), by_caller.end())) << "attempt " << attempt;
    if (by_caller.empty() || by_caller.front() != 0 || by_helper.empty()) continue;
    ++shown;
    EXPECT_GE(by_helper.front(), 10) << "attempt " << attempt << ": the helper starts the second half";
  }
  EXPECT_GT(shown, 0) << "in 50 loops no helper joined while the caller ran";
}

// Loops started concurrently from several threads (runner workers) and loops nested in a chunk
// all complete, each index once.
TEST(ParallelFor, ConcurrentAndNestedLoopsComplete) {
  constexpr int kCallers = 4, kOuter = 16, kInner = 100;
  std::vector<std::vector<std::atomic<int>>> visits(kCallers);
  for (auto& v : visits) v = std::vector<std::atomic<int>>(kOuter * kInner);
  std::vector<std::thread> callers;
  for (int c = 0; c < kCallers; ++c) {
    callers.emplace_back([&, c] {
      for (int repeat = 0; repeat < 20; ++repeat) {
        ParallelFor(0, kOuter, 1, 3, [&](int o) {
          ParallelFor(0, kInner, 7, 2, [&](int i) { ++visits[c][o * kInner + i]; });
        });
      }
    });
  }
  for (auto& t : callers) t.join();
  for (int c = 0; c < kCallers; ++c) {
    for (const auto& v : visits[c]) ASSERT_EQ(v.load(), 20);
  }
}

// An exception thrown by the body on a helper thread reaches the caller (it used to end the
// process: an exception leaving a std::thread calls std::terminate), and the pool keeps working.
TEST(ParallelFor, ExceptionOnAHelperReachesTheCaller) {
  const std::thread::id caller = std::this_thread::get_id();
  bool helper_threw = false;
  for (int attempt = 0; attempt < 50 && !helper_threw; ++attempt) {
    std::atomic<bool> thrown{false};
    bool caught = false;
    try {
      ParallelFor(0, 64, 1, 2, [&](int) {
        volatile double x = 0.0;
        for (int k = 0; k < 20000; ++k) x += std::sqrt(static_cast<double>(k));
        if (std::this_thread::get_id() != caller) {
          thrown = true;
          throw std::bad_alloc();
        }
      });
    } catch (const std::bad_alloc&) {
      caught = true;
    }
    // Thrown exactly when a helper ran a chunk; never swallowed, never invented.
    ASSERT_EQ(caught, thrown.load()) << "attempt " << attempt;
    helper_threw = caught;
  }
  EXPECT_TRUE(helper_threw) << "no helper took part in 50 loops of 64 chunks";
  std::vector<std::atomic<int>> visits(1000);
  ParallelFor(0, 1000, 3, 2, [&](int i) { ++visits[i]; });
  for (const auto& v : visits) ASSERT_EQ(v.load(), 1);
}

// After a chunk throws, no further chunk starts on any thread: when a helper throws, the caller
// stops at its next chunk instead of running the rest of a long loop. On one thread the body's
// exception propagates directly.
TEST(ParallelFor, ThrowStopsHandingOutChunks) {
  std::atomic<int> visited{0};
  EXPECT_THROW(ParallelFor(0, 10000, 1, 1,
                           [&](int i) {
                             ++visited;
                             if (i == 3) throw std::runtime_error("fourth index");
                           }),
               std::runtime_error);
  EXPECT_EQ(visited.load(), 4);

  const std::thread::id caller = std::this_thread::get_id();
  for (int threads : {2, 4}) {
    bool helper_threw = false;
    for (int attempt = 0; attempt < 50 && !helper_threw; ++attempt) {
      std::atomic<int> visits{0};
      std::atomic<int> visits_at_throw{-1};
      try {
        ParallelFor(0, 10000, 1, threads, [&](int) {
          ++visits;
          volatile double x = 0.0;
          for (int k = 0; k < 2000; ++k) x += std::sqrt(static_cast<double>(k));
          if (std::this_thread::get_id() != caller) {
            int expected = -1;
            if (visits_at_throw.compare_exchange_strong(expected, visits.load())) {
              throw std::runtime_error("helper");
            }
          }
        });
      } catch (const std::runtime_error&) {
        helper_threw = true;
        // Only the chunks that started before the stop was seen: about one per thread, more when
        // the throwing helper loses its core between the throw and the stop (a loaded machine),
        // far fewer than the ~10,000 of a loop that goes on.
        EXPECT_LE(visits.load() - visits_at_throw.load(), 1000) << threads << " threads";
      }
    }
    EXPECT_TRUE(helper_threw) << "no helper took part in 50 loops, " << threads << " threads";
  }
}

double OwnThreadCpuMs() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

// ThreadCpuMs counts the helpers' work on the caller's loops: a loop that keeps two threads busy
// adds about its whole CPU time, not just the caller's share.
TEST(ParallelFor, HelperCpuTimeIsCountedForTheCaller) {
  auto busy_loop = [](int threads) {
    ParallelFor(0, 64, 1, threads, [](int) {
      volatile double x = 0.0;
      for (int k = 0; k < 200000; ++k) x += std::sqrt(static_cast<double>(k));
    });
  };
  const double own0 = OwnThreadCpuMs(), total0 = ThreadCpuMs();
  busy_loop(1);
  const double single_ms = ThreadCpuMs() - total0;
  EXPECT_NEAR(single_ms, OwnThreadCpuMs() - own0, 0.05 * single_ms + 0.5);
  // Repeat until a helper took part (see above), then compare with the caller's own time.
  for (int attempt = 0; attempt < 20; ++attempt) {
    const double own1 = OwnThreadCpuMs(), total1 = ThreadCpuMs();
    busy_loop(2);
    const double own = OwnThreadCpuMs() - own1, total = ThreadCpuMs() - total1;
    EXPECT_GE(total, own);
    if (total > own + 0.2 * single_ms) {
      // Caller and helper together did the work of the single-thread loop.
      EXPECT_NEAR(total, single_ms, 0.5 * single_ms);
      return;
    }
  }
  ADD_FAILURE() << "no helper took part in 20 loops of 64 chunks";
}

}  // namespace
}  // namespace reefmap
