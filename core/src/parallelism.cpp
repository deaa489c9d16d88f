#include "reefmap/core/parallelism.h"

#include <time.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <cstdlib>
#include <deque>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

namespace reefmap {
namespace {

// Threads per loop asked for by ConfigureParallelismForThisThread; 0 = the process default.
thread_local int t_max_threads = 0;
// Nanoseconds of helper CPU time spent on loops this thread started.
thread_local std::int64_t t_helper_cpu_ns = 0;

// How long an idle helper keeps looking for the next loop before it sleeps, and how long a
// caller whose chunks are done spins before it sleeps until the helpers' last chunks end. Loops
// of one frame follow each other within microseconds; between frames the helpers sleep.
constexpr auto kHelperSpin = std::chrono::microseconds(50);
constexpr auto kCallerSpin = std::chrono::microseconds(20);
constexpr int kMaxHelpers = 255;

std::int64_t ThreadCpuNs() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000 + ts.tv_nsec;
}

void CpuRelax() {
#if defined(__x86_64__) || defined(__i386__)
  _mm_pause();
#else
  std::this_thread::yield();
#endif
}

int ProcessDefaultThreads() {
  static const int threads = [] {
    if (const char* env = std::getenv("OMP_NUM_THREADS")) {
      char* end = nullptr;
      const long n = std::strtol(env, &end, 10);
      if (end != env && n > 0) return static_cast<int>(std::min<long>(n, kMaxHelpers + 1));
    }
    return HardwareThreads();
  }();
  return threads;
}

// One parallel loop, owned by the calling thread's stack frame. The chunks are split into one
// contiguous segment per participant (the caller and each helper it asked for): participant i
// works through segment i first, front to back, and then takes chunks from the other segments.
// Loops of one frame mostly cover the image top to bottom, so the caller keeps the top part and
// a helper the same lower part loop after loop, and their data stays in their own core's cache;
// a helper that never starts costs nothing, as its segment is taken over. Which thread runs a
// chunk never changes the chunks themselves. Fields below `segments` are guarded by the pool's
// mutex.
struct Job {
  struct alignas(64) Segment {
    std::atomic<std::int64_t> next{0};
    std::int64_t end = 0;
  };

  parallel_internal::ChunkFn fn;
  const void* body;
  int grain;
  std::vector<Segment> segments;
  int helpers_wanted = 0;  // helpers that may still join
  int helpers_joined = 0;  // helpers that joined, in order: helper j works segment j first
  int helpers_active = 0;  // helpers inside RunChunks
  bool withdrawn = false;  // the caller has no chunks left and waits for helpers_active == 0
  std::int64_t helper_cpu_ns = 0;
  std::condition_variable helpers_done;
  // The first exception a chunk threw (on any thread); the caller rethrows it once every helper
  // has left the job, since the body lives on the caller's stack.
  std::mutex error_mutex;
  std::exception_ptr error;

  void Split(std::int64_t begin, std::int64_t end, int participants) {
    const std::int64_t chunks = (end - begin + grain - 1) / grain;
    segments = std::vector<Segment>(static_cast<std::size_t>(participants));
    for (int i = 0; i < participants; ++i) {
      segments[i].next.store(begin + chunks * i / participants * grain, std::memory_order_relaxed);
      segments[i].end = std::min(end, begin + chunks * (i + 1) / participants * grain);
    }
  }

  // Runs chunks, its own segment's first, until none is left, or until a chunk throws: then no
  // further chunk starts on any thread (chunks already running finish) and the exception is kept
  // for the caller.
  void RunChunks(int participant) {
    const int n = static_cast<int>(segments.size());
    for (int i = 0; i < n; ++i) {
      Segment& segment = segments[static_cast<std::size_t>((participant + i) % n)];
      for (;;) {
        const std::int64_t b = segment.next.fetch_add(grain, std::memory_order_relaxed);
        if (b >= segment.end) break;
        try {
          fn(body, static_cast<int>(b), static_cast<int>(std::min(segment.end, b + grain)));
        } catch (...) {
          // First: no thread starts another chunk.
          for (Segment& s : segments) s.next.store(s.end, std::memory_order_relaxed);
          std::lock_guard<std::mutex> lock(error_mutex);
          if (!error) error = std::current_exception();
          return;
        }
      }
    }
  }
};

class Pool {
 public:
  static Pool& Instance() {
    static Pool pool;
    return pool;
  }

  ~Pool() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    work_.notify_all();
    for (std::thread& t : workers_) t.join();
  }

  void Run(Job* job, int helpers) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      while (static_cast<int>(workers_.size()) < std::min(helpers, kMaxHelpers)) {
        workers_.emplace_back([this] { WorkerLoop(); });
      }
      job->helpers_wanted = helpers;
      queue_.push_back(job);
      pending_.fetch_add(1, std::memory_order_release);
      if (sleeping_ > 0) {
        if (helpers >= sleeping_) {
          work_.notify_all();
        } else {
          for (int i = 0; i < helpers; ++i) work_.notify_one();
        }
      }
    }
    job->RunChunks(0);
    // Helpers already inside the job finish the chunks they took; usually within microseconds.
    const auto spin_until = std::chrono::steady_clock::now() + kCallerSpin;
    std::unique_lock<std::mutex> lock(mutex_);
    for (;;) {
      if (!job->withdrawn) {
        job->withdrawn = true;
        if (job->helpers_wanted > 0) Remove(job);
      }
      if (job->helpers_active == 0) break;
      if (std::chrono::steady_clock::now() < spin_until) {
        lock.unlock();
        for (int i = 0; i < 64; ++i) CpuRelax();
        lock.lock();
        continue;
      }
      job->helpers_done.wait(lock, [job] { return job->helpers_active == 0; });
    }
    t_helper_cpu_ns += job->helper_cpu_ns;
    lock.unlock();
    if (job->error) std::rethrow_exception(job->error);
  }

 private:
  void Remove(Job* job) {
    for (auto it = queue_.begin(); it != queue_.end(); ++it) {
      if (*it == job) {
        queue_.erase(it);
        pending_.fetch_sub(1, std::memory_order_relaxed);
        return;
      }
    }
  }

  void WorkerLoop() {
    t_max_threads = 1;  // loops started inside a chunk run on this helper alone
    std::unique_lock<std::mutex> lock(mutex_);
    for (;;) {
      if (stop_) return;
      if (queue_.empty()) {
        // Spin without the lock for the next loop, then sleep.
        lock.unlock();
        const auto spin_until = std::chrono::steady_clock::now() + kHelperSpin;
        bool found = false;
        while (!found && std::chrono::steady_clock::now() < spin_until) {
          for (int i = 0; i < 32 && !found; ++i) {
            found = pending_.load(std::memory_order_acquire) > 0;
            if (!found) CpuRelax();
          }
        }
        lock.lock();
        if (queue_.empty() && !stop_) {
          ++sleeping_;
          work_.wait(lock, [this] { return stop_ || !queue_.empty(); });
          --sleeping_;
        }
        continue;
      }
      Job* job = queue_.front();
      if (--job->helpers_wanted == 0) {
        queue_.pop_front();
        pending_.fetch_sub(1, std::memory_order_relaxed);
      }
      ++job->helpers_active;
      const int participant = ++job->helpers_joined;
      lock.unlock();
      const std::int64_t cpu_start = ThreadCpuNs();
      job->RunChunks(participant);
      const std::int64_t cpu_ns = ThreadCpuNs() - cpu_start;
      lock.lock();
      job->helper_cpu_ns += cpu_ns;
      if (--job->helpers_active == 0 && job->withdrawn) job->helpers_done.notify_one();
    }
  }

  std::mutex mutex_;
  std::condition_variable work_;
  std::deque<Job*> queue_;
  std::atomic<int> pending_{0};  // queue_.size(), readable without the lock
  std::vector<std::thread> workers_;
  int sleeping_ = 0;
  bool stop_ = false;
};

}  // namespace

void ConfigureParallelismForThisThread(int max_threads) {
  t_max_threads = std::max(0, max_threads);
}

int MaxThreadsForThisThread() {
  return t_max_threads > 0 ? t_max_threads : ProcessDefaultThreads();
}

int HardwareThreads() {
  return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

int ThreadsPerJob(int jobs) { return std::max(1, ProcessDefaultThreads() / std::max(1, jobs)); }

double ThreadCpuMs() { return (ThreadCpuNs() + t_helper_cpu_ns) * 1e-6; }

namespace parallel_internal {

void RunParallel(int begin, int end, int grain, int num_threads, ChunkFn fn, const void* body) {
  const int threads = num_threads > 0 ? num_threads : MaxThreadsForThisThread();
  const std::int64_t chunks = (static_cast<std::int64_t>(end) - begin + grain - 1) / grain;
  const int helpers = static_cast<int>(std::min<std::int64_t>(threads - 1, chunks - 1));
  if (helpers <= 0) {
    for (std::int64_t b = begin; b < end; b += grain) {
      fn(body, static_cast<int>(b), static_cast<int>(std::min<std::int64_t>(end, b + grain)));
    }
    return;
  }
  Job job;
  job.fn = fn;
  job.body = body;
  job.grain = grain;
  job.Split(begin, end, helpers + 1);
  Pool::Instance().Run(&job, helpers);
}

}  // namespace parallel_internal
}  // namespace reefmap
