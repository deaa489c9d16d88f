#pragma once
// How OpenMP regions started from a thread may use the machine.
//
// reefmap's parallel loops are short (a few milliseconds per frame, several parallel regions
// each), so their barriers dominate when a team member is descheduled: on a machine whose
// cores are busy with other work (another run, a compile, a second `--jobs` worker), libgomp's
// spinning threads made the surfel mapper 14× slower (88 ms instead of 6 ms per 320×240 frame,
// measured on 2 cores at load 2). Dynamic teams (OpenMP's dyn-var) let libgomp shrink a team to
// the cores the load average leaves free; on an idle machine nothing changes.

namespace reefmap {

// For OpenMP regions encountered by the calling thread (ICVs are per thread, so call it at the
// start of main() and of every worker thread): dynamic team sizes, and at most `max_threads`
// threads per region when > 0.
void ConfigureParallelismForThisThread(int max_threads = 0);

// Threads per region for each of `jobs` concurrent workers on this machine: ⌊cores / jobs⌋, ≥ 1.
int ThreadsPerJob(int jobs);

}  // namespace reefmap
