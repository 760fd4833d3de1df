// `counterswarm bench ppo`: parameter-sharing PPO throughput at 10 v 10 per embedding.
//   BM_PpoIteration/<embedding>  one iteration with the training defaults, as training runs
//     it: rollout (env step + batched forward of E·D = 160 defenders + sampling + storage,
//     16 arenas × 512 ticks = 81 920 samples), then the update (4 epochs × minibatches of
//     4096). Counters: env steps/s (= samples/s / 10), rollout_samples_per_s,
//     update_samples_per_s.
// Thread counts are the training defaults (1 torch thread, env inline); OpenBLAS's core
// type is reported in the context (OPENBLAS_CORETYPE, set by the binary's re-exec).
#if defined(COUNTERSWARM_HAVE_TORCH) && __has_include("counterswarm/rl/ppo/perimeter_ppo.h")

#include <cstdlib>
#include <string>

#include <benchmark/benchmark.h>

#include "bench_registry.h"
#include "counterswarm/rl/ppo/perimeter_ppo.h"

namespace counterswarm::bench {
namespace {

rl::ppo::TrainConfig BenchConfig(const std::string& embedding) {
  rl::ppo::TrainConfig c;
  c.model.embedding.kind = embedding;
  c.run.torch_threads = 1;
  c.run.seed = 1;
  return c;
}

void AddContext() {
  const char* core = std::getenv("OPENBLAS_CORETYPE");
  benchmark::AddCustomContext("OPENBLAS_CORETYPE", core ? core : "(unset)");
  benchmark::AddCustomContext("torch_threads", "1");
}

void BM_PpoIteration(benchmark::State& state, std::string embedding) {
  rl::ppo::PerimeterPpo ppo(BenchConfig(embedding));
  ppo.Iterate();  // warm-up
  double rollout = 0, update = 0;
  int64_t samples = 0;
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
}

}  // namespace

static RegisterSuite suite("ppo", "PS-PPO samples/s (rollout, update) per embedding at 10 v 10",
                           [] {
                             AddContext();
                             for (const char* e : {"concat", "mean", "attention"}) {
                               benchmark::RegisterBenchmark(
                                   (std::string("BM_PpoIteration/") + e).c_str(),
                                   BM_PpoIteration, std::string(e))
                                   ->Unit(benchmark::kMillisecond)
                                   ->MinTime(5.0)
                                   ->UseRealTime();
                             }
                           });

}  // namespace counterswarm::bench

#endif
