// `counterswarm bench ppo`: parameter-sharing PPO throughput at 10 v 10 per embedding and
// backend, side by side in one run.
//   BM_PpoIteration/<embedding>/<backend>/threads:<n>  one iteration with the training
//     defaults, as training runs it: rollout (env step + batched forward of E·D = 160
//     defenders + sampling + storage, 16 arenas × 512 ticks = 81 920 samples), then the
//     update (4 epochs × minibatches of 4096). backend torch = libtorch autograd with n
//     torch threads; fused = fused/ with n learner threads.
//   Counters: env_steps_per_s (= samples/s / 10), rollout_samples_per_s,
//     update_samples_per_s and, for fused, update_gflops_per_s (the FLOPs the update
//     computes, FusedLearner::update_flops, per second of update) and peak_gflops_per_s
//     (this core's measured FMA peak, BM context), whose ratio says how close to the
//     arithmetic limit the update runs.
// OpenBLAS's core type is reported in the context (OPENBLAS_CORETYPE).
#if defined(COUNTERSWARM_HAVE_TORCH) && __has_include("counterswarm/rl/ppo/perimeter_ppo.h")

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <string>

#include <benchmark/benchmark.h>
#include <fmt/format.h>

#include "bench_registry.h"
#include "counterswarm/fused/kernels.h"
#include "counterswarm/rl/ppo/perimeter_ppo.h"

namespace counterswarm::bench {
namespace {

rl::ppo::TrainConfig BenchConfig(const std::string& embedding, const std::string& backend,
                                 int threads) {
  rl::ppo::TrainConfig c;
  c.model.embedding.kind = embedding;
  c.model.backend = backend;
  c.run.torch_threads = backend == "torch" ? threads : 1;
  c.run.learner_threads = threads;
  c.run.seed = 1;
  return c;
}

// Single-precision FMA peak of one core with the fused kernels' widest instruction set:
// independent accumulators held in named registers (an array would be spilled to the
// stack between iterations and measure store forwarding instead), enough of them to cover
// the FMA latency on every pipe.
#define CS_FMA(x) x = x * m + c;
[[gnu::target("avx512f,avx512vl,fma")]] double PeakAvx512(int64_t iters) {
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
[[gnu::target("avx2,fma")]] double PeakAvx2(int64_t iters) {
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

double MeasurePeakGflops() {
  const auto isa = fused::ActiveIsa();
  if (isa == fused::Isa::kBaseline) return 0;
  const int lanes = isa == fused::Isa::kAvx512 ? 16 : 8;
  const int chains = isa == fused::Isa::kAvx512 ? 16 : 12;
  const int64_t iters = 20'000'000;
  double best = 0;
  for (int round = 0; round < 3; ++round) {  // the best of three: the first one warms up
    const auto t0 = std::chrono::steady_clock::now();
    const double sink = isa == fused::Isa::kAvx512 ? PeakAvx512(iters) : PeakAvx2(iters);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    benchmark::DoNotOptimize(sink);
    best = std::max(best, 2.0 * lanes * chains * static_cast<double>(iters) / s / 1e9);
  }
  return best;
}

void AddContext() {
  const char* core = std::getenv("OPENBLAS_CORETYPE");
  benchmark::AddCustomContext("OPENBLAS_CORETYPE", core ? core : "(unset)");
  benchmark::AddCustomContext("fused_isa", fused::IsaName(fused::ActiveIsa()));
  benchmark::AddCustomContext("peak_gflops_per_s_one_core",
                              fmt::format("{:.1f}", MeasurePeakGflops()));
}

void BM_PpoIteration(benchmark::State& state, std::string embedding, std::string backend,
                     int threads) {
  rl::ppo::PerimeterPpo ppo(BenchConfig(embedding, backend, threads));
  ppo.Iterate();  // warm-up
  double rollout = 0, update = 0;
  int64_t samples = 0;
  const double flops0 = ppo.fused_learner() ? ppo.fused_learner()->update_flops() : 0;
  for (auto _ : state) {
    const auto st = ppo.Iterate();
    rollout += st.rollout_seconds;
    update += st.update_seconds;
    samples += st.agent_steps;
  }
  state.SetItemsProcessed(samples);
  state.counters["rollout_samples_per_s"] = samples / rollout;
  state.counters["update_samples_per_s"] = samples / update;
  state.counters["env_steps_per_s"] =
      benchmark::Counter(static_cast<double>(samples) / 10.0, benchmark::Counter::kIsRate);
  if (ppo.fused_learner()) {
    const double flops = ppo.fused_learner()->update_flops() - flops0;
    state.counters["update_gflops_per_s"] = flops / update / 1e9;
    state.counters["update_mflop_per_sample"] = flops / static_cast<double>(samples) / 1e6;
  }
}

}  // namespace

static RegisterSuite suite(
    "ppo", "PS-PPO samples/s (rollout, update) per embedding and backend at 10 v 10", [] {
      AddContext();
      for (const char* e : {"concat", "mean", "attention"}) {
        for (const auto& [backend, threads] :
             {std::pair{"torch", 1}, std::pair{"fused", 1}, std::pair{"fused", 2}}) {
          benchmark::RegisterBenchmark(
              fmt::format("BM_PpoIteration/{}/{}/threads:{}", e, backend, threads).c_str(),
              BM_PpoIteration, std::string(e), std::string(backend), threads)
              ->Unit(benchmark::kMillisecond)
              ->MinTime(5.0)
              ->UseRealTime();
        }
      }
    });

}  // namespace counterswarm::bench

#endif
