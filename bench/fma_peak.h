// Single-precision FMA peak loops, shared by `counterswarm bench ppo` (its peak context
// lines) and bench/standalone/vcpu_sharing.cc: `iters` rounds of FMAs on independent
// accumulators held in named registers (an array would be spilled to the stack between
// iterations and measure store forwarding instead), enough of them to cover the FMA latency
// on every pipe. FLOPs per round: AVX-512 2 × 16 lanes × 16 chains, AVX2 2 × 8 × 12.
// Header-only, so the standalone probe builds with a plain g++ command.
#pragma once

#include <cstdint>

namespace counterswarm::bench {

constexpr int kPeakChainsAvx512 = 16, kPeakChainsAvx2 = 12;

#define CS_FMA(x) x = x * m + c;
[[gnu::target("avx512f,avx512vl,fma")]] inline double PeakAvx512(int64_t iters) {
  using V = float __attribute__((vector_size(64)));
  V a0 = V{} + 1, a1 = a0 + 1, a2 = a0 + 2, a3 = a0 + 3, a4 = a0 + 4, a5 = a0 + 5, a6 = a0 + 6,
    a7 = a0 + 7, a8 = a0 + 8, a9 = a0 + 9, a10 = a0 + 10, a11 = a0 + 11, a12 = a0 + 12,
    a13 = a0 + 13, a14 = a0 + 14, a15 = a0 + 15;
  const V m = V{} + 0.999999f, c = V{} + 1e-7f;
  for (int64_t k = 0; k < iters; ++k) {
    CS_FMA(a0) CS_FMA(a1) CS_FMA(a2) CS_FMA(a3) CS_FMA(a4) CS_FMA(a5) CS_FMA(a6) CS_FMA(a7)
    CS_FMA(a8) CS_FMA(a9) CS_FMA(a10) CS_FMA(a11) CS_FMA(a12) CS_FMA(a13) CS_FMA(a14) CS_FMA(a15)
    asm volatile("" : "+v"(a0), "+v"(a1), "+v"(a2), "+v"(a3), "+v"(a4), "+v"(a5), "+v"(a6),
                 "+v"(a7));
    asm volatile("" : "+v"(a8), "+v"(a9), "+v"(a10), "+v"(a11), "+v"(a12), "+v"(a13),
                 "+v"(a14), "+v"(a15));
  }
  const V s = a0 + a1 + a2 + a3 + a4 + a5 + a6 + a7 + a8 + a9 + a10 + a11 + a12 + a13 + a14 + a15;
  return s[0];
}
[[gnu::target("avx2,fma")]] inline double PeakAvx2(int64_t iters) {
  using V = float __attribute__((vector_size(32)));
  V a0 = V{} + 1, a1 = a0 + 1, a2 = a0 + 2, a3 = a0 + 3, a4 = a0 + 4, a5 = a0 + 5, a6 = a0 + 6,
    a7 = a0 + 7, a8 = a0 + 8, a9 = a0 + 9, a10 = a0 + 10, a11 = a0 + 11;
  const V m = V{} + 0.999999f, c = V{} + 1e-7f;
  for (int64_t k = 0; k < iters; ++k) {
    CS_FMA(a0) CS_FMA(a1) CS_FMA(a2) CS_FMA(a3) CS_FMA(a4) CS_FMA(a5) CS_FMA(a6) CS_FMA(a7)
    CS_FMA(a8) CS_FMA(a9) CS_FMA(a10) CS_FMA(a11)
    asm volatile("" : "+x"(a0), "+x"(a1), "+x"(a2), "+x"(a3), "+x"(a4), "+x"(a5));
    asm volatile("" : "+x"(a6), "+x"(a7), "+x"(a8), "+x"(a9), "+x"(a10), "+x"(a11));
  }
  const V s = a0 + a1 + a2 + a3 + a4 + a5 + a6 + a7 + a8 + a9 + a10 + a11;
  return s[0];
}
#undef CS_FMA

}  // namespace counterswarm::bench
