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
//     arithmetic limit the update runs; peak_gflops_per_s_two_threads is the same loop on
//     two threads at once (≈ one core's on SMT siblings, ≈ twice on two physical cores).
// OpenBLAS's core type is reported in the context (OPENBLAS_CORETYPE).
#if defined(COUNTERSWARM_HAVE_TORCH) && __has_include("counterswarm/rl/ppo/perimeter_ppo.h")

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

#include <benchmark/benchmark.h>
#include <fmt/format.h>

#include "bench_registry.h"
#include "fma_peak.h"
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

// The FMA peak of `threads` threads running the loop at once (GFLOP/s summed over them).
// With 2 threads this tells two physical cores (≈ 2× one) from two SMT siblings of one core
// (≈ 1×: they share its vector units), which bounds what a second learner thread can give
// FMA-bound code (docs/performance.md, "The two vCPUs").
double MeasurePeakGflops(int threads) {
  const auto isa = fused::ActiveIsa();
  if (isa == fused::Isa::kBaseline) return 0;
  const int lanes = isa == fused::Isa::kAvx512 ? 16 : 8;
  const int chains = isa == fused::Isa::kAvx512 ? kPeakChainsAvx512 : kPeakChainsAvx2;
  const int64_t iters = 20'000'000;
  auto loop = [&] {
    const double sink = isa == fused::Isa::kAvx512 ? PeakAvx512(iters) : PeakAvx2(iters);
    benchmark::DoNotOptimize(sink);
  };
  double best = 0;
  for (int round = 0; round < 3; ++round) {  // the best of three: the first one warms up
    const auto t0 = std::chrono::steady_clock::now();
    std::vector<std::thread> others;
    for (int t = 1; t < threads; ++t) others.emplace_back(loop);
    loop();
    for (auto& t : others) t.join();
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    best = std::max(best, 2.0 * lanes * chains * static_cast<double>(iters) * threads / s / 1e9);
  }
  return best;
}

void AddContext() {
  const char* core = std::getenv("OPENBLAS_CORETYPE");
  benchmark::AddCustomContext("OPENBLAS_CORETYPE", core ? core : "(unset)");
  benchmark::AddCustomContext("fused_isa", fused::IsaName(fused::ActiveIsa()));
  benchmark::AddCustomContext("peak_gflops_per_s_one_core",
                              fmt::format("{:.1f}", MeasurePeakGflops(1)));
  benchmark::AddCustomContext("peak_gflops_per_s_two_threads",
                              fmt::format("{:.1f}", MeasurePeakGflops(2)));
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
