#pragma once
// Parallel loops that never make a frame slower than running it on one thread.
//
// reefmap's parallel loops are short (a few hundred microseconds each, several per frame), so
// how a loop waits decides its speed on a shared machine. With OpenMP's barriers every team
// member must arrive: when one is descheduled (a second `--jobs` worker, a compile, any busy
// process on a 2-core machine) the others spin or sleep until it runs again, and the surfel
// mapper took 60–100 ms instead of 6 ms per frame. ParallelFor instead cuts the range into one
// contiguous segment of chunks per thread, each handed out one chunk at a time from its own
// counter; the calling thread works through the first segment, a helper through the next, and a
// thread whose segment is done takes chunks from the others'. A helper that has not started yet
// is simply not waited for, so a loop is never slower than the calling thread doing it alone,
// plus the chunks already running on helpers. The loops of one frame mostly walk the image top
// to bottom, so each thread handles the same part of it loop after loop, and the data stays in
// that core's cache: on a 2-core machine this took SLIC from 1.32x to 1.57x faster than one
// thread, where a single shared counter scattered the chunks over both cores. Helpers are
// a small persistent pool that sleeps on a condition variable (after a spin of a few
// microseconds, which catches the next loop of the same frame).
//
// Results never depend on the thread count: each index is processed exactly once, by a body
// that must not depend on which thread runs it or on the order of chunks (per-index outputs, or
// per-chunk partial results combined in index order by the caller).
//
// CPU time: helpers add the thread CPU time they spend on a loop to the calling thread's
// account, so ThreadCpuMs() below is the CPU time of "the mapping thread(s)" — the calling
// thread plus the helper time spent on its loops — which stays meaningful when other processes
// compete for the cores, where wall time does not.

#include <algorithm>

namespace reefmap {

// For parallel loops started by the calling thread: at most `max_threads` threads per loop when
// > 0; 0 restores the process default (the OMP_NUM_THREADS environment variable when it is a
// positive number, else the machine's hardware threads). Call it at the start of every worker
// thread that should use fewer threads.
void ConfigureParallelismForThisThread(int max_threads = 0);

// Threads a loop started by the calling thread uses when it asks for 0 (the default), ≥ 1.
int MaxThreadsForThisThread();

// Hardware threads of the machine (std::thread::hardware_concurrency), ≥ 1.
int HardwareThreads();

// Threads per loop for each of `jobs` concurrent workers of this process: ⌊threads / jobs⌋, ≥ 1,
// of the process default's threads (OMP_NUM_THREADS when set, else the machine's cores).
int ThreadsPerJob(int jobs);

// CPU time in milliseconds of the calling thread, plus what pool helpers spent on the loops it
// started (CLOCK_THREAD_CPUTIME_ID of each thread).
double ThreadCpuMs();

namespace parallel_internal {
using ChunkFn = void (*)(const void* body, int begin, int end);
void RunParallel(int begin, int end, int grain, int num_threads, ChunkFn fn, const void* body);
}  // namespace parallel_internal

// Calls body(chunk_begin, chunk_end) for consecutive chunks of `grain` indices (the last one may
// be shorter) covering [begin, end), on up to `num_threads` threads (0 = MaxThreadsForThisThread();
// 1 runs on the calling thread only). Returns when every chunk is done. When the body throws
// (std::bad_alloc in a large map, say), no further chunk starts, the chunks already running on
// other threads finish, and the first exception is rethrown on the calling thread; which indices
// were processed before it is then unspecified.
template <typename Body>
void ParallelForChunks(int begin, int end, int grain, int num_threads, const Body& body) {
  if (end <= begin) return;
  grain = std::max(1, grain);
  parallel_internal::RunParallel(
      begin, end, grain, num_threads,
      [](const void* b, int chunk_begin, int chunk_end) {
        (*static_cast<const Body*>(b))(chunk_begin, chunk_end);
      },
      &body);
}

// Calls body(i) for every i in [begin, end) (see ParallelForChunks).
template <typename Body>
void ParallelFor(int begin, int end, int grain, int num_threads, const Body& body) {
  ParallelForChunks(begin, end, grain, num_threads, [&body](int chunk_begin, int chunk_end) {
    for (int i = chunk_begin; i < chunk_end; ++i) body(i);
  });
}

}  // namespace reefmap
