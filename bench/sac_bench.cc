// `counterswarm bench sac`: one Soft Actor-Critic gradient step at the 1-vs-1 dogfight's
// sizes (16 observations, 4 actions, 2 × 256 hidden ReLU, batch 256), libtorch against the
// fused backend.
//   BM_SacUpdate/torch/threads:n  the reference update of bench/sac_torch_reference.h
//                       (autograd, torch::optim::Adam: the one tests/nn/fused_sac_test.cc
//                       checks the fused update against), n torch and n OpenBLAS threads;
//   BM_SacUpdate/fused/threads:n  fused::SacLearner::Update with n learner threads (the
//                       batch in chunks of 128 rows; the same result for any n).
// An iteration is one whole update (critic target, critic step, actor step, α step, Polyak)
// on the same batch and noise each time (the data do not change the cost).
// Counters: updates_per_s; for fused also gflops_per_s (SacLearner::UpdateFlops per second).
#if defined(COUNTERSWARM_HAVE_TORCH)

#include <dlfcn.h>
#include <malloc.h>

#include <string>

#include <benchmark/benchmark.h>
#include <fmt/format.h>
#include <torch/torch.h>

#include "bench_registry.h"
#include "counterswarm/fused/kernels.h"
#include "counterswarm/fused/sac.h"
#include "sac_torch_reference.h"

namespace counterswarm::bench {
namespace {

constexpr int64_t kBatch = 256;

// libtorch as training runs it (rl/ppo/ppo.cc does the same; its helpers are private to
// it): one torch thread *and* one OpenBLAS thread (OpenBLAS keeps its own pool, which
// torch::set_num_threads does not reach), and glibc's mmap threshold raised so the step's
// temporaries stay on the heap instead of being mmapped and faulted in every time.
void TorchAsTrainingRunsIt(int threads) {
  torch::set_num_threads(threads);
  using Fn = void (*)(int);
  if (auto fn = reinterpret_cast<Fn>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads"))) fn(threads);
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
}

fused::SacConfig DogfightConfig() {
  fused::SacConfig c;
  c.obs_dim = 16;
  c.act_dim = 4;
  c.hidden = 256;
  c.hidden_layers = 2;
  return c;
}

struct BenchBatch {
  torch::Tensor obs, action, reward, next_obs, done, eps_next, eps_cur;
};

BenchBatch MakeBatch(const fused::SacConfig& c) {
  torch::manual_seed(1);
  BenchBatch b;
  b.obs = torch::randn({kBatch, c.obs_dim});
  b.next_obs = b.obs + 0.1 * torch::randn({kBatch, c.obs_dim});
  b.action = torch::tanh(torch::randn({kBatch, c.act_dim}));
  b.reward = torch::randn({kBatch});
  b.done = (torch::rand({kBatch}) < 0.05).to(torch::kFloat32);
  b.eps_next = torch::randn({kBatch, c.act_dim});
  b.eps_cur = torch::randn({kBatch, c.act_dim});
  return b;
}

void BM_SacTorch(benchmark::State& state, int threads) {
  const auto c = DogfightConfig();
  TorchAsTrainingRunsIt(threads);
  torch::manual_seed(2);
  TorchSac sac(c);
  const BenchBatch b = MakeBatch(c);
  sac.Update(b.obs, b.action, b.reward, b.next_obs, b.done, b.eps_next, b.eps_cur);  // warm-up
  for (auto _ : state) {
    auto r = sac.Update(b.obs, b.action, b.reward, b.next_obs, b.done, b.eps_next, b.eps_cur);
    benchmark::DoNotOptimize(r);
  }
  state.counters["updates_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["torch_threads"] = torch::get_num_threads();
}

void BM_SacFused(benchmark::State& state, int threads) {
  auto c = DogfightConfig();
  c.threads = threads;
  fused::SacLearner sac(c);
  sac.InitParams(2);
  const BenchBatch b = MakeBatch(c);
  fused::SacBatch batch;
  batch.n = kBatch;
  batch.obs = b.obs.data_ptr<float>();
  batch.action = b.action.data_ptr<float>();
  batch.reward = b.reward.data_ptr<float>();
  batch.next_obs = b.next_obs.data_ptr<float>();
  batch.done = b.done.data_ptr<float>();
  const float* en = b.eps_next.data_ptr<float>();
  const float* ec = b.eps_cur.data_ptr<float>();
  sac.Update(batch, en, ec);  // warm-up: sizes the scratch
  for (auto _ : state) {
    auto r = sac.Update(batch, en, ec);
    benchmark::DoNotOptimize(r);
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["updates_per_s"] = benchmark::Counter(n, benchmark::Counter::kIsRate);
  state.counters["gflops_per_s"] =
      benchmark::Counter(n * sac.UpdateFlops(kBatch) / 1e9, benchmark::Counter::kIsRate);
}

}  // namespace

static RegisterSuite suite(
    "sac", "SAC update/s at the dogfight's sizes (16 obs, 4 act, 2x256, batch 256): torch vs "
    "fused", [] {
      benchmark::AddCustomContext("fused_isa", fused::IsaName(fused::ActiveIsa()));
      for (const char* backend : {"torch", "fused"}) {
        for (int threads : {1, 2}) {
          auto* fn = std::string(backend) == "torch" ? BM_SacTorch : BM_SacFused;
          benchmark::RegisterBenchmark(
              fmt::format("BM_SacUpdate/{}/threads:{}", backend, threads).c_str(), fn, threads)
              ->Unit(benchmark::kMillisecond)
              ->MinTime(3.0)
              ->UseRealTime();
        }
      }
    });

}  // namespace counterswarm::bench

#endif
