#include <omp.h>

#include <thread>

#include <gtest/gtest.h>

#include "reefmap/core/parallelism.h"

namespace reefmap {
namespace {

TEST(Parallelism, ConfiguresTheCallingThreadOnly) {
  int threads_in_worker = 0, team = 0;
  std::thread worker([&] {
    ConfigureParallelismForThisThread(1);
    threads_in_worker = omp_get_max_threads();
#pragma omp parallel
    {
#pragma omp single
      team = omp_get_num_threads();
    }
  });
  worker.join();
  EXPECT_EQ(threads_in_worker, 1);
  EXPECT_EQ(team, 1);
  // A thread that was not configured keeps the process default.
  int untouched = -1;
  std::thread other([&] { untouched = omp_get_max_threads(); });
  other.join();
  EXPECT_EQ(untouched, omp_get_max_threads());
}

TEST(Parallelism, ThreadsPerJobShareTheCores) {
  EXPECT_EQ(ThreadsPerJob(1), omp_get_num_procs());
  EXPECT_EQ(ThreadsPerJob(0), omp_get_num_procs());
  EXPECT_EQ(ThreadsPerJob(omp_get_num_procs()), 1);
  EXPECT_EQ(ThreadsPerJob(1000), 1);
}

}  // namespace
}  // namespace reefmap
