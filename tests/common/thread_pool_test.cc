#include "counterswarm/common/thread_pool.h"

#include <atomic>
#include <chrono>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "counterswarm/common/check.h"

namespace counterswarm {
namespace {

TEST(ThreadPool, CoversEveryIndexOnce) {
  for (int threads : {1, 2, 3}) {
    ThreadPool pool(threads);
    for (int64_t n : {1, 2, 7, 1000}) {
      std::vector<std::atomic<int>> hits(n);
      pool.ParallelFor(n, [&](int64_t b, int64_t e) {
        for (int64_t i = b; i < e; ++i) hits[i]++;
      });
      for (auto& h : hits) EXPECT_EQ(h.load(), 1);
    }
  }
}

TEST(ThreadPool, RethrowsWorkerException) {
  ThreadPool pool(2);
  EXPECT_THROW(pool.ParallelFor(10,
                                [](int64_t b, int64_t) {
                                  if (b > 0) throw Error("boom");
                                }),
               Error);
  // Still usable afterwards.
  std::atomic<int> sum{0};
  pool.ParallelFor(4, [&](int64_t b, int64_t e) { sum += static_cast<int>(e - b); });
  EXPECT_EQ(sum.load(), 4);
}

// Jobs back to back (the workers catch each while still polling) and jobs after pauses
// longer than the poll (the workers have gone to sleep and must be woken): every chunk of
// every job runs exactly once, and the caller returns only after all of them.
TEST(ThreadPool, BackToBackAndAfterSleepingJobs) {
  for (int threads : {2, 3}) {
    ThreadPool pool(threads);
    int64_t expected = 0;
    std::atomic<int64_t> total{0};
    for (int job = 0; job < 2000; ++job) {
      if (job % 500 == 499) std::this_thread::sleep_for(ThreadPool::kSpin * 5);
      const int64_t n = 1 + job % 5;
      std::vector<int> hits(n, 0);  // plain ints: ParallelFor must order the writes
      pool.ParallelFor(n, [&](int64_t b, int64_t e) {
        for (int64_t i = b; i < e; ++i) hits[i] += 1;
        total += e - b;
      });
      expected += n;
      for (int h : hits) ASSERT_EQ(h, 1) << "job " << job;
      ASSERT_EQ(total.load(), expected) << "job " << job;
    }
  }
}

}  // namespace
}  // namespace counterswarm
