// The fused backend's side of PPO (model.backend = "fused", docs/ppo.md): the network
// forward of a rollout, and one minibatch step — the clipped PPO loss, its hand-derived
// gradient through fused::ActorCritic, the global-norm clip and Adam.
//
// Threads and determinism: a minibatch is cut into fixed chunks of kChunk samples; each
// chunk's gradient is computed on its own (by whichever thread) and the chunk gradients are
// summed in chunk order. The result is bit-identical for any thread count. Forward passes
// are row-independent, so any split of the rows gives the same values.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "counterswarm/common/thread_pool.h"
#include "counterswarm/fused/actor_critic.h"
#include "counterswarm/fused/adam.h"
#include "counterswarm/rl/ppo/ppo_math.h"

namespace counterswarm::rl::ppo {

class FusedLearner {
 public:
  static constexpr int64_t kChunk = 256;
  /// Forward splits its rows over the threads from this many rows per thread on.
  static constexpr int64_t kMinForwardRowsPerThread = 32;

  /// A network of `spec` (zero parameters: copy them in, nn/fused_bridge.h) and
  /// `threads` workers (including the caller).
  FusedLearner(const fused::NetSpec& spec, int threads);

  fused::ActorCritic& net() { return net_; }
  const fused::ActorCritic& net() const { return net_; }
  fused::Adam& adam() { return adam_; }
  const fused::Adam& adam() const { return adam_; }
  int threads() const { return static_cast<int>(workers_.size()); }

  /// μ (n × A) and V (n) of rows idx[0..n) (rows 0..n−1 when idx is null); either output
  /// may be null.
  void Forward(const fused::AcInput& in, const int64_t* idx, int64_t n, float* mu,
               float* value);

  /// The stored rollout a minibatch indexes (one row per agent sample).
  struct Rollout {
    fused::AcInput in;
    const float* action = nullptr;      // rows × A
    const float* old_logp = nullptr;    // rows
    const float* old_value = nullptr;   // rows
    const float* returns = nullptr;     // rows
    const float* advantages = nullptr;  // rows (normalised per minibatch here if asked)
  };
  struct Options {
    PpoLossOptions loss;
    bool normalize_advantages = true;
    double learning_rate = 1e-3, adam_eps = 1e-5, max_grad_norm = 0.5;
  };
  struct Stats {
    double policy = 0, value = 0, entropy = 0, approx_kl = 0, clip_fraction = 0;
  };
  /// One PPO step on rows idx[0..n) of `rollout`: loss, gradient, clip, Adam.
  Stats Step(const Rollout& rollout, const int64_t* idx, int64_t n, const Options& options);

  /// Floating-point operations of all Steps so far (forward + backward, counted as 3× the
  /// forward's: docs/performance.md).
  double update_flops() const { return update_flops_; }

  /// The gradient of the last Step before clipping (for tests), num_params floats.
  const std::vector<float>& last_gradient() const { return last_gradient_; }

 private:
  struct Worker {
    fused::Context ctx;
    std::vector<float> mu, value, dmu, dvalue;
    std::vector<int64_t> rows;
  };
  struct ChunkSums {
    double policy = 0, value = 0, kl = 0, clipped = 0, flops = 0;
  };
  // sorted_ = idx[0..n) in increasing order.
  void SortRows(const int64_t* idx, int64_t n);
  void RunChunk(Worker& w, const Rollout& r, const int64_t* idx, int64_t n, int64_t chunk,
                const Options& o);

  fused::ActorCritic net_;
  fused::Adam adam_;
  std::unique_ptr<ThreadPool> pool_;
  std::vector<Worker> workers_;
  std::vector<float> chunk_grads_, grad_, last_gradient_, adv_;
  std::vector<ChunkSums> chunk_sums_;
  double update_flops_ = 0;
  std::vector<int64_t> iota_, sorted_;
  std::vector<uint64_t> row_bits_;
};

}  // namespace counterswarm::rl::ppo
