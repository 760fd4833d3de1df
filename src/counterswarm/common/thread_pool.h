// A fixed pool of worker threads for batched envs, trials and rollouts.
//
// ParallelFor splits [0, n) into contiguous chunks in a fixed way that depends only on n and
// the chunk count, so work that writes per-index results is deterministic for any thread
// count (results never depend on which thread ran a chunk).
//
// Waiting spins briefly before it blocks (as OpenMP runtimes do): the trainers call
// ParallelFor hundreds of times a second on jobs of ~0.1 ms (a rollout tick's forward), where
// a condition-variable wake-up alone costs tens of µs. A worker that finished a job polls for
// the next one for up to kSpin before it sleeps, and the caller polls for the workers' end
// for as long before it sleeps; both yield the CPU while polling, so an oversubscribed
// machine loses at most that much per wait.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace counterswarm {

class ThreadPool {
 public:
  /// How long a waiting thread polls before it blocks.
  static constexpr std::chrono::microseconds kSpin{200};

  /// `num_threads` workers including the caller: 1 means everything runs inline.
  explicit ThreadPool(int num_threads = 1);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  int num_threads() const { return static_cast<int>(workers_.size()) + 1; }

  /// Calls fn(begin, end) over a partition of [0, n) and waits for all chunks.
  /// The caller thread takes part. Exceptions in fn are rethrown here (the first one).
  void ParallelFor(int64_t n, const std::function<void(int64_t, int64_t)>& fn);

  /// The default worker count: COUNTERSWARM_THREADS if set, else hardware concurrency.
  static int DefaultThreads();

 private:
  void WorkerLoop(int index);

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable start_cv_, done_cv_;
  // Written before generation_ is bumped (release), read after it is seen (acquire).
  const std::function<void(int64_t, int64_t)>* job_ = nullptr;
  int64_t job_n_ = 0;
  std::atomic<int64_t> generation_{0};
  std::atomic<int> pending_{0};
  std::atomic<bool> stop_{false};
  std::exception_ptr error_;  // guarded by mutex_
};

}  // namespace counterswarm
