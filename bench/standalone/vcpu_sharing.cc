// Do the machine's two vCPUs have two cores' vector units? (docs/performance.md, "The two
// vCPUs".) Runs an FMA-bound loop and a scalar, latency-bound integer loop on 1 thread and
// on 2 threads at once, for several rounds, and prints the aggregate throughput of each.
// Two physical cores give ≈ 2× on both; two SMT siblings of one core give ≈ 1× on the FMA
// loop (they share its FMA pipes) and ≈ 2× on the scalar one (a dependency chain leaves
// the integer ALUs mostly idle). Build and run from the repository root:
//
//   g++ -std=c++20 -O2 -pthread bench/standalone/vcpu_sharing.cc -o /tmp/vcpu_sharing
//   /tmp/vcpu_sharing [rounds=6]
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <thread>
#include <vector>

#include "../fma_peak.h"

namespace {

constexpr int64_t kFmaIters = 20'000'000;
constexpr double kFmaFlops =
    2.0 * 16 * counterswarm::bench::kPeakChainsAvx512 * kFmaIters;  // 2 × lanes × chains

// A multiply-add and xorshift chain: bound by its latency, not by the ALUs' count.
uint64_t ScalarLoop(int64_t iters) {
  uint64_t x = 1, y = 2, z = 3;
  for (int64_t k = 0; k < iters; ++k) {
    x = x * 6364136223846793005ULL + 1;
    y ^= y << 13;
    y ^= y >> 7;
    z += x >> 3;
  }
  return x + y + z;
}
constexpr int64_t kScalarIters = 500'000'000;

// Work units per second summed over `threads` copies of `fn` run at once.
template <class Fn>
double Aggregate(int threads, double units, Fn fn) {
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<std::thread> others;
  for (int t = 1; t < threads; ++t) others.emplace_back(fn);
  fn();
  for (auto& t : others) t.join();
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return units * threads / s;
}

}  // namespace

int main(int argc, char** argv) {
  const int rounds = argc > 1 ? std::max(1, std::atoi(argv[1])) : 6;
  const bool avx512 = __builtin_cpu_supports("avx512f");
  volatile float fsink = 0;
  volatile uint64_t isink = 0;
  auto fma = [&] { fsink = static_cast<float>(counterswarm::bench::PeakAvx512(kFmaIters)); };
  auto scalar = [&] { isink = ScalarLoop(kScalarIters); };
  std::printf("round | FMA GFLOP/s 1 thread | 2 threads | ratio | scalar Gop/s 1 thread | 2 threads | ratio\n");
  for (int r = 0; r < rounds; ++r) {
    double f1 = 0, f2 = 0;
    if (avx512) {
      f1 = Aggregate(1, kFmaFlops, fma) / 1e9;
      f2 = Aggregate(2, kFmaFlops, fma) / 1e9;
    }
    const double s1 = Aggregate(1, kScalarIters, scalar) / 1e9;
    const double s2 = Aggregate(2, kScalarIters, scalar) / 1e9;
    std::printf("%5d | %20.1f | %9.1f | %5.2f | %21.2f | %9.2f | %5.2f\n", r + 1, f1, f2,
                avx512 ? f2 / f1 : 0.0, s1, s2, s2 / s1);
  }
  if (!avx512) std::printf("(no AVX-512 on this CPU: the FMA columns are 0)\n");
  return 0;
}
