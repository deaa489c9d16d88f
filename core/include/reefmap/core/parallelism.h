#pragma once
// How OpenMP regions started from a thread may use the machine.
//
// reefmap's parallel loops are short (a few milliseconds per frame, several parallel regions
// each), so their barriers dominate when a team member is descheduled: with more busy threads
// than cores (a second `--jobs` worker, a compile), libgomp's spinning threads made the surfel
// mapper 14× slower (88 ms instead of 6 ms per 320×240 frame, 2 cores at load 2). Each runner
// worker therefore gets ⌊cores / jobs⌋ threads. OpenMP's dynamic teams are not used: libgomp
// sizes them from the 15-minute load average, which includes reefmap's own threads, so a long
// run would throttle itself to one thread. On a machine shared with other work, run with
// OMP_WAIT_POLICY=passive (measured 6.1 ms per frame at load 2).

namespace reefmap {

// For OpenMP regions encountered by the calling thread (ICVs are per thread, so call it at the
// start of every worker thread): at most `max_threads` threads per region when > 0.
void ConfigureParallelismForThisThread(int max_threads = 0);

// Threads per region for each of `jobs` concurrent workers on this machine: ⌊cores / jobs⌋, ≥ 1.
int ThreadsPerJob(int jobs);

}  // namespace reefmap
