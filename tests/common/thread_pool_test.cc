#include "counterswarm/common/thread_pool.h"

#include <atomic>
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

}  // namespace
}  // namespace counterswarm
