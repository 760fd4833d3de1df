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
// 12 independent accumulator chains of 16-float FMAs (enough to cover the FMA latency).
[[gnu::target("avx512f,avx512vl,fma")]] double PeakAvx512(int64_t iters) {
  using V = float __attribute__((vector_size(64)));
  V acc[12];
  for (int i = 0; i < 12; ++i) acc[i] = V{} + 1.0f + i * 1e-3f;
  const V a = V{} + 0.999999f, b = V{} + 1e-7f;
  for (int64_t k = 0; k < iters; ++k) {
    for (auto& x : acc) {
      x = x * a + b;
      asm volatile("" : "+v"(x));
    }
  }
  double s = 0;
  for (const auto& x : acc) s += x[0];
  return s;
}
[[gnu::target("avx2,fma")]] double PeakAvx2(int64_t iters) {
  using V = float __attribute__((vector_size(32)));
  V acc[12];
  for (int i = 0; i < 12; ++i) acc[i] = V{} + 1.0f + i * 1e-3f;
  const V a = V{} + 0.999999f, b = V{} + 1e-7f;
  for (int64_t k = 0; k < iters; ++k) {
    for (auto& x : acc) {
      x = x * a + b;
      asm volatile("" : "+x"(x));
    }
  }
  double s = 0;
  for (const auto& x : acc) s += x[0];
  return s;
}

double MeasurePeakGflops() {
  const auto isa = fused::ActiveIsa();
  if (isa == fused::Isa::kBaseline) return 0;
  const int lanes = isa == fused::Isa::kAvx512 ? 16 : 8;
  const int64_t iters = 20'000'000;
  const auto t0 = std::chrono::steady_clock::now();
  const double sink = isa == fused::Isa::kAvx512 ? PeakAvx512(iters) : PeakAvx2(iters);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  benchmark::DoNotOptimize(sink);
  return 2.0 * lanes * 12 * static_cast<double>(iters) / s / 1e9;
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
    state.counters["update_gflops_per_s"] = (ppo.fused_learner()->update_flops() - flops0) / update / 1e9;
    state.counters["update_mflop_per_sample"] =
        (ppo.fused_learner()->update_flops() - flops0) / static_cast<double>(samples) / 1e6;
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
