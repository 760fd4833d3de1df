// A fixed pool of worker threads for batched envs, trials and rollouts.
//
// ParallelFor splits [0, n) into contiguous chunks in a fixed way that depends only on n and
// the chunk count, so work that writes per-index results is deterministic for any thread
// count (results never depend on which thread ran a chunk).
#pragma once

#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace counterswarm {

class ThreadPool {
 public:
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
  const std::function<void(int64_t, int64_t)>* job_ = nullptr;
  int64_t job_n_ = 0;
  int64_t generation_ = 0;
  int pending_ = 0;
  bool stop_ = false;
  std::exception_ptr error_;
};

}  // namespace counterswarm
