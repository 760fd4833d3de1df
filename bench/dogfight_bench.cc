// `counterswarm bench dogfight`: 1-vs-1 dogfight arena throughput (issue 11, docs/dogfight.md),
// without a policy: zero actions (both drones hold their spawn set-points) or fixed
// pseudo-random actions (16 frames cycled), observations written every step, finished
// episodes reset (Reset's cost is in the figure). Counters:
//   env_steps/s    arena ticks per second (one tick = both drones, 10 physics substeps each)
//   agent_steps/s  2 × env_steps/s (trainee and trainer each observe, act, are rewarded)
//   substeps/s     drone physics substeps per second (20 × env_steps/s): compare with
//                  `counterswarm bench physics` (cascade) for the env's own overhead
//   episodes/s     episodes finished per second
// and the learner's side: Dogfight/sac_update/h<H> is one fused SAC gradient step
// (fused::SacLearner::Update: critic target, critic, actor, α, Polyak) at the arena's sizes
// (16 observations, 4 actions, 2 × H hidden, batch 256; H = 64 as in the presets, 256 as in
// SB3), on t1 or t2 learner threads (sac.learner_threads): counter updates/s
// (`counterswarm bench sac` compares it with libtorch).
// Thread count is part of the name (t1 = one core: rates over the thread's CPU time; t2:
// rates over wall-clock time). Issue 11's goal: >= 200 000 env steps/s per core.
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "bench_registry.h"
#include "counterswarm/common/rng.h"
#include "counterswarm/common/thread_pool.h"
#include "counterswarm/env/core/batch_buffers.h"
#include "counterswarm/env/core/batched_env.h"
#include "counterswarm/env/dogfight/dogfight_env.h"
#include "counterswarm/fused/sac.h"

namespace counterswarm::bench {
namespace {

using env::dogfight::DogfightConfig;
using env::dogfight::DogfightEnv;

constexpr int kDim = env::dogfight::kNumAgents * env::dogfight::kDogfightActionDim;

void SetCounters(benchmark::State& state, double env_steps, double episodes) {
  state.counters["env_steps/s"] = benchmark::Counter(env_steps, benchmark::Counter::kIsRate);
  state.counters["agent_steps/s"] = benchmark::Counter(2 * env_steps, benchmark::Counter::kIsRate);
  state.counters["substeps/s"] = benchmark::Counter(
      env_steps * 2 * DogfightConfig{}.physics.substeps_per_tick, benchmark::Counter::kIsRate);
  state.counters["episodes/s"] = benchmark::Counter(episodes, benchmark::Counter::kIsRate);
  state.SetItemsProcessed(static_cast<int64_t>(env_steps));
}

std::vector<std::vector<float>> ActionFrames(size_t n, bool random) {
  Rng rng(7);
  std::vector<std::vector<float>> frames(16, std::vector<float>(n, 0.f));
  if (random) {
    for (auto& f : frames)
      for (auto& x : f) x = static_cast<float>(rng.Uniform(-1.0, 1.0));
  }
  return frames;
}

// One arena stepped directly (the Env interface, no batch).
void BM_DogfightSingle(benchmark::State& state, bool random) {
  DogfightEnv env{DogfightConfig{}};
  std::vector<std::vector<float>> obs;
  env::ObsView view;
  for (const auto& f : env.spec().obs) obs.emplace_back(static_cast<size_t>(2 * f.size()));
  view.num_fields = static_cast<int>(obs.size());
  for (size_t f = 0; f < obs.size(); ++f) view.field[f] = obs[f];
  Rng rng(1, 0);
  env.Reset(rng);
  const auto frames = ActionFrames(kDim, random);
  size_t t = 0;
  double episodes = 0;
  for (auto _ : state) {
    env.Step(frames[t++ & 15]);
    env.WriteObservation(view);
    if (env.done()) {
      env.Reset(rng);
      ++episodes;
    }
    benchmark::DoNotOptimize(obs[0].data());
    benchmark::ClobberMemory();
  }
  SetCounters(state, static_cast<double>(state.iterations()), episodes);
}

// E arenas in a BatchedEnv (auto-reset, spec-laid-out buffers), on `threads` threads.
void BM_DogfightBatch(benchmark::State& state, int envs, int threads, bool random) {
  std::unique_ptr<ThreadPool> pool;
  if (threads > 1) pool = std::make_unique<ThreadPool>(threads);
  std::vector<std::unique_ptr<env::Env>> list;
  for (int e = 0; e < envs; ++e) list.push_back(std::make_unique<DogfightEnv>(DogfightConfig{}));
  env::BatchedEnv batch(std::move(list), 1, pool.get());
  env::BatchStorage storage(batch.spec(), envs, false);
  const env::BatchBuffers& out = storage.buffers();
  batch.Reset(out);
  const auto frames = ActionFrames(static_cast<size_t>(envs) * kDim, random);
  size_t t = 0;
  double episodes = 0;
  for (auto _ : state) {
    batch.Step(frames[t++ & 15], out);
    benchmark::DoNotOptimize(out.reward.data());
    benchmark::ClobberMemory();
    if ((t & 255) == 0) episodes += static_cast<double>(batch.TakeFinishedEpisodes().size());
  }
  episodes += static_cast<double>(batch.TakeFinishedEpisodes().size());
  SetCounters(state, static_cast<double>(state.iterations()) * envs, episodes);
}

// One fused SAC update on a fixed random batch (the data do not change the cost).
void BM_DogfightSacUpdate(benchmark::State& state, int hidden, int threads) {
  constexpr int64_t kBatch = 256;
  fused::SacConfig c;
  c.obs_dim = 2 * env::dogfight::kDroneObsDim;
  c.act_dim = env::dogfight::kDogfightActionDim;
  c.hidden = hidden;
  c.hidden_layers = 2;
  c.threads = threads;
  fused::SacLearner sac(c);
  sac.InitParams(2);
  Rng rng(3);
  auto normal = [&](int64_t n) {
    std::vector<float> v(static_cast<size_t>(n));
    for (auto& x : v) x = static_cast<float>(rng.Normal());
    return v;
  };
  const std::vector<float> obs = normal(kBatch * c.obs_dim), next = normal(kBatch * c.obs_dim);
  const std::vector<float> reward = normal(kBatch), en = normal(kBatch * c.act_dim),
                           ec = normal(kBatch * c.act_dim);
  std::vector<float> action = normal(kBatch * c.act_dim), done(kBatch, 0.f);
  for (auto& a : action) a = std::tanh(a);
  for (int64_t i = 0; i < kBatch; i += 20) done[i] = 1.f;
  fused::SacBatch b{kBatch, obs.data(), action.data(), reward.data(), next.data(), done.data()};
  sac.Update(b, en.data(), ec.data());  // warm-up: sizes the scratch
  for (auto _ : state) {
    auto r = sac.Update(b, en.data(), ec.data());
    benchmark::DoNotOptimize(r);
  }
  state.counters["updates/s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void Register() {
  benchmark::RegisterBenchmark("Dogfight/single/zero", BM_DogfightSingle, false)
      ->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("Dogfight/single/random", BM_DogfightSingle, true)
      ->Unit(benchmark::kMicrosecond);
  struct Case {
    int envs, threads;
    bool random;
  };
  const Case cases[] = {{1, 1, true},   {16, 1, true},  {64, 1, true},
                        {256, 1, true}, {256, 1, false}, {256, 2, true}};
  for (const Case& c : cases) {
    const std::string name = "DogfightBatch/E" + std::to_string(c.envs) + "/" +
                             (c.random ? "random" : "zero") + "/t" + std::to_string(c.threads);
    auto* b = benchmark::RegisterBenchmark(name.c_str(), BM_DogfightBatch, c.envs, c.threads,
                                           c.random)
                  ->Unit(benchmark::kMicrosecond);
    if (c.threads > 1) b->UseRealTime();
  }
  for (int hidden : {64, 256}) {
    for (int threads : {1, 2}) {
      const std::string name = "Dogfight/sac_update/h" + std::to_string(hidden) + "/t" +
                               std::to_string(threads);
      benchmark::RegisterBenchmark(name.c_str(), BM_DogfightSacUpdate, hidden, threads)
          ->Unit(benchmark::kMicrosecond)
          ->UseRealTime();
    }
  }
}

RegisterSuite suite("dogfight",
                    "1-vs-1 dogfight arena env steps/s (no policy: zero or random actions), one "
                    "arena and BatchedEnv over 1-256 arenas, 1 and 2 threads; fused SAC "
                    "updates/s at the arena's sizes (hidden 64 and 256)",
                    Register);

}  // namespace
}  // namespace counterswarm::bench
