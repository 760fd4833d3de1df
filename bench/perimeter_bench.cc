// `counterswarm bench perimeter`: perimeter-arena throughput (issue 3, docs/perimeter.md).
//
// Each benchmark steps a batch of E perimeter envs (env::BatchedEnv) with fixed pseudo-random
// actions (auto-reset included, observations written every step) and reports:
//   agent_steps/s : defender-steps per second (one defender observing, acting and being
//                   rewarded once = one agent-step; what a learner consumes),
//   all_agents/s  : (defenders + attackers) simulated per second,
//   env_steps/s   : arena ticks per second.
// Thread count is part of the name (t1 = one core: the "per core" figure, rates over the
// thread's CPU time; t2: rates over wall-clock time).
#include <memory>
#include <vector>

#include <benchmark/benchmark.h>

#include "bench_registry.h"
#include "counterswarm/common/rng.h"
#include "counterswarm/common/thread_pool.h"
#include "counterswarm/env/core/batch_buffers.h"
#include "counterswarm/env/perimeter/perimeter_env.h"

namespace counterswarm::bench {
namespace {

using env::perimeter::PerimeterConfig;

struct Case {
  int n;              // defenders = attackers
  int envs;
  double sensing_m;   // 0 = full observation
  int k;              // k-nearest per set (0 = all)
  int threads;
};

void BM_PerimeterBatch(benchmark::State& state, Case c) {
  PerimeterConfig cfg;
  cfg.num_defenders = cfg.num_attackers = c.n;
  cfg.observation.sensing_radius_m = c.sensing_m;
  cfg.observation.max_mates = c.k;
  cfg.observation.max_foes = c.k;
  std::unique_ptr<ThreadPool> pool;
  if (c.threads > 1) pool = std::make_unique<ThreadPool>(c.threads);
  env::BatchedEnv batch = env::perimeter::MakePerimeterBatch(cfg, c.envs, 1, pool.get());
  const auto s = env::perimeter::MakeSpec(cfg);
  const size_t E = c.envs, D = s.num_defenders;
  env::BatchStorage storage(batch.spec(), c.envs, false);
  const env::BatchBuffers& out = storage.buffers();
  batch.Reset(out);
  // 16 action frames cycled: mostly outward, like defenders heading to meet the swarm.
  Rng rng(7);
  std::vector<std::vector<float>> actions(16, std::vector<float>(E * D * 2));
  for (auto& a : actions)
    for (auto& x : a) x = static_cast<float>(rng.Uniform(-1.0, 1.0));
  size_t t = 0;
  for (auto _ : state) {
    batch.Step(actions[t++ & 15], out);
    benchmark::DoNotOptimize(out.reward.data());
    benchmark::ClobberMemory();
  }
  const double steps = static_cast<double>(state.iterations()) * E;
  state.counters["agent_steps/s"] = benchmark::Counter(steps * D, benchmark::Counter::kIsRate);
  state.counters["all_agents/s"] =
      benchmark::Counter(steps * (D + s.num_attackers), benchmark::Counter::kIsRate);
  state.counters["env_steps/s"] = benchmark::Counter(steps, benchmark::Counter::kIsRate);
  state.counters["obs_floats"] = static_cast<double>(s.flat_obs_dim());
  state.SetItemsProcessed(static_cast<int64_t>(steps * D));
}

void Register() {
  const Case cases[] = {
      {10, 256, 0.0, 0, 1},   {10, 256, 0.0, 0, 2},  {100, 16, 0.0, 0, 1},
      {100, 16, 3.0, 16, 1},  {1000, 2, 3.0, 16, 1}, {1000, 2, 3.0, 16, 2},
      {1000, 2, 0.0, 16, 1},
  };
  for (const Case& c : cases) {
    const std::string name = "PerimeterBatch/" + std::to_string(c.n) + "v" + std::to_string(c.n) +
                             "/E" + std::to_string(c.envs) +
                             (c.sensing_m > 0 ? "/r" + std::to_string(static_cast<int>(c.sensing_m)) : "/full") +
                             (c.k > 0 ? "/k" + std::to_string(c.k) : "") + "/t" +
                             std::to_string(c.threads);
    auto* b = benchmark::RegisterBenchmark(name.c_str(), BM_PerimeterBatch, c)
                  ->Unit(benchmark::kMicrosecond);
    // One thread: rates over this thread's CPU time (the per-core figure, robust to other
    // processes on a shared machine). Several threads: rates over wall-clock time.
    if (c.threads > 1) b->UseRealTime();
  }
}

RegisterSuite suite("perimeter",
                    "perimeter arena agent-steps/s at 10 v 10, 100 v 100, 1000 v 1000 (sensing "
                    "radius + k-nearest), 1 and 2 threads",
                    Register);

}  // namespace
}  // namespace counterswarm::bench
