#include "reefmap/core/parallelism.h"

#include <omp.h>

#include <algorithm>

namespace reefmap {

void ConfigureParallelismForThisThread(int max_threads) {
  if (max_threads > 0) omp_set_num_threads(max_threads);
}

int ThreadsPerJob(int jobs) {
  return std::max(1, omp_get_num_procs() / std::max(1, jobs));
}

}  // namespace reefmap
