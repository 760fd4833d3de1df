// Soft Actor-Critic on the fused kernels (docs/performance.md, "Fused networks"): the
// update of CleanRL's sac_continuous_action.py for small MLPs, one gradient step per call,
// with the gradients derived by hand instead of recorded by autograd. The 1-vs-1 dogfight
// trains with one update per env step on batches of 256 (`counterswarm bench sac` measures
// this update against the same one in libtorch).
//
// Networks (all plain MLPs with ReLU hidden layers, libtorch names as
// torch::nn::Sequential(Linear, ReLU, Linear, ..., Linear) registers them):
//   actor  "actor.<2l>.weight|bias":  obs → hidden×L → 2·A = [μ | log σ]
//   critic "qf1.…", "qf2.…":          obs ⊕ action → hidden×L → 1
//   target critics: a second buffer with the critics' layout (Polyak-averaged copies).
//
// Policy: u = μ + σ·ε (ε from the caller, so a test can feed libtorch the same noise),
// a = tanh(u), log σ clamped to [−20, 2] (SB3's clamp: the gradient is 0 where clamped;
// CleanRL instead squashes log σ with tanh into [−5, 2]), and
//   log π(a|s) = Σ_k [log N(u_k; μ_k, σ_k) − log(1 − tanh(u_k)² + 1e−6)]
// (the form of CleanRL and SB3: the 1e−6 keeps the log finite where tanh saturates).
//
// Update(batch, ε', ε), in CleanRL's order, with one actor step per critic step (CleanRL's
// policy_frequency = 1; its default 2 skips the actor every other step and then takes two):
//   1. critic target  y = r + γ(1 − d)(min_j Q_targ,j(s', a') − α log π(a'|s')), a' ~ π(·|s')
//      with ε' (no gradient);
//   2. critic loss    L_Q = mean_i (Q1(s,a)_i − y_i)² + mean_i (Q2(s,a)_i − y_i)², one Adam
//      step on both critics (one optimizer over both, as CleanRL's q_optimizer);
//   3. actor loss     L_π = mean_i (α log π(ã_i|s_i) − min(Q1, Q2)(s_i, ã_i)), ã ~ π(·|s)
//      with ε, through the just-updated critics; the gradient reaches the actor through ã
//      (dQ/dã from the critics' input gradient; the critics' parameters are not touched);
//      one Adam step on the actor;
//   4. alpha loss     L_α = mean_i (−log α · (log π(ã_i|s_i) + H̄)), with the log π of step 3
//      (detached) and H̄ = target entropy (−A by default): SB3's form, on log α itself
//      (CleanRL's script multiplies by exp(log α) instead and draws a fresh ã after the
//      actor step); one Adam step on log α;
//   5. targets ← τ·critics + (1 − τ)·targets.
// α = exp(log α) is read once at the start of the update and used in steps 1 and 3.
//
// Chunks and threads (as the PPO update's, docs/performance.md): stages 1–3 work on chunks of
// kChunk rows, each chunk's forward, loss and backward in one thread's scratch arena, and
// the chunks' gradients and loss sums are added in chunk order, so the result is
// bit-identical for any `threads`. Adam, the temperature and the Polyak step run on the
// caller. Memory: after the first update at a batch size nothing is allocated (a larger
// batch grows the buffers once).
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "counterswarm/common/thread_pool.h"
#include "counterswarm/fused/adam.h"
#include "counterswarm/fused/arena.h"
#include "counterswarm/fused/mlp.h"
#include "counterswarm/fused/params.h"

namespace counterswarm::fused {

struct SacConfig {
  int obs_dim = 16;
  int act_dim = 4;
  int hidden = 256;
  int hidden_layers = 2;
  double gamma = 0.99;
  double tau = 0.005;
  double actor_lr = 3e-4, critic_lr = 1e-3, alpha_lr = 1e-3;  // CleanRL's defaults
  double adam_eps = 1e-8;                                     // torch.optim.Adam's
  double initial_log_alpha = 0.0;
  bool autotune = true;  // false: α stays exp(initial_log_alpha)
  std::optional<double> target_entropy;  // H̄; unset: −act_dim
  int threads = 1;  // learner threads including the caller (the result is the same for any)
};

/// One batch from the replay buffer, n rows each (row-major, batch-major).
struct SacBatch {
  int64_t n = 0;
  const float* obs = nullptr;       // n × obs_dim
  const float* action = nullptr;    // n × act_dim (in [−1, 1])
  const float* reward = nullptr;    // n
  const float* next_obs = nullptr;  // n × obs_dim
  const float* done = nullptr;      // n (1 = terminal: no bootstrap)
};

/// The losses of one update (before its steps) and the α they used.
struct SacStats {
  double qf1_loss = 0, qf2_loss = 0, critic_loss = 0;  // critic_loss = qf1 + qf2
  double actor_loss = 0, alpha_loss = 0;  // alpha_loss: 0 without autotune
  double alpha = 0;      // exp(log α) used in this update
  double log_pi = 0;     // mean log π(ã|s) of the actor step
  double qf1_mean = 0;   // mean Q1(s, a) of the batch
};

class SacLearner {
 public:
  static constexpr int64_t kChunk = 128;

  /// Zero parameters: copy them in (then RefreshCopies()) or call InitParams. Throws Error
  /// for sizes out of range.
  explicit SacLearner(const SacConfig& config);

  const SacConfig& config() const { return config_; }
  double target_entropy() const { return target_entropy_; }

  /// torch::nn::Linear's default initialisation (weights and biases U(±1/√in)) from
  /// `seed`; the targets start as copies of the critics.
  void InitParams(uint64_t seed);

  // Parameters: one buffer per network group, ParamTable layout (names above).
  const ParamTable& actor_table() const { return actor_table_; }
  const ParamTable& critic_table() const { return critic_table_; }  // also the targets'
  float* actor_params() { return actor_params_.data(); }
  float* critic_params() { return critic_params_.data(); }
  float* target_params() { return target_params_.data(); }
  const float* actor_params() const { return actor_params_.data(); }
  const float* critic_params() const { return critic_params_.data(); }
  const float* target_params() const { return target_params_.data(); }
  float log_alpha() const { return log_alpha_; }
  void set_log_alpha(float v) { log_alpha_ = v; }
  /// Call after writing actor or critic parameters from outside.
  void RefreshCopies();

  /// Multiplies all three learning rates of the following updates (a schedule's factor;
  /// 1 = the config's rates). Throws Error outside [0, 1].
  void set_lr_scale(double scale);
  double lr_scale() const { return lr_scale_; }

  Adam& actor_adam() { return actor_adam_; }
  Adam& critic_adam() { return critic_adam_; }
  Adam& alpha_adam() { return alpha_adam_; }

  /// One SAC step (see the top of this file). eps_next and eps_cur are n × act_dim
  /// standard-normal draws for the next-state and the current-state policy samples.
  SacStats Update(const SacBatch& batch, const float* eps_next, const float* eps_cur);

  /// Actions of n observations (n × act_dim): tanh(μ + σ·ε), or tanh(μ) when eps is null
  /// (the deterministic evaluation action).
  void Act(const float* obs, int64_t n, const float* eps, float* action);

  /// Multiply-adds ×2 of one Update at batch n (forwards and backwards).
  double UpdateFlops(int64_t n) const;

  /// The gradients of the last Update's critic and actor steps (before Adam; for tests).
  const std::vector<float>& critic_grad() const { return critic_grad_; }
  const std::vector<float>& actor_grad() const { return actor_grad_; }
  /// Floats of scratch reserved (constant after the first update at a batch size).
  size_t scratch_capacity() const;

 private:
  struct Worker {
    Arena<float> arena;
  };
  // The learner's own pool; a copy of the learner (tests copy it) gets a fresh one.
  class OwnPool {
   public:
    explicit OwnPool(int threads = 1)
        : pool_(threads > 1 ? std::make_unique<ThreadPool>(threads) : nullptr) {}
    OwnPool(const OwnPool& o) : OwnPool(o.pool_ ? o.pool_->num_threads() : 1) {}
    OwnPool& operator=(const OwnPool& o) {
      if (this != &o) pool_ = OwnPool(o).Release();
      return *this;
    }
    OwnPool(OwnPool&&) = default;
    OwnPool& operator=(OwnPool&&) = default;
    ThreadPool* get() const { return pool_.get(); }

   private:
    std::unique_ptr<ThreadPool> Release() { return std::move(pool_); }
    std::unique_ptr<ThreadPool> pool_;
  };
  // Loss sums of one chunk (added in chunk order).
  struct ChunkSums {
    double l1 = 0, l2 = 0, qsum = 0, actor = 0, logp = 0;
  };
  // Policy sample of the actor's output `out` (n × 2A) with noise eps: writes a (n × A,
  // row stride lda) and log π (n), and σ (n × A) for the backward when `sigma` is non-null.
  void Sample(const float* out, const float* eps, int64_t n, float* a, int64_t lda,
              float* logp, float* sigma) const;
  // ∂L/∂x of an MLP for ∂L/∂y (overwritten), without its parameter gradients; adds to dx.
  void InputGrad(const Mlp& mlp, const float* copies, const Mlp::Tape& tape, float* dy,
                 float* dx, int64_t lddx, bool accumulate, Arena<float>& arena) const;
  void Reserve(int64_t n);
  // fn(chunk, worker) for every chunk of n rows; chunk c runs on worker c mod threads.
  void ForChunks(int64_t n, const std::function<void(int64_t, Worker&)>& fn);
  // The three stages of one chunk (rows [c·kChunk, …) of the batch of n rows).
  void TargetChunk(const SacBatch& b, const float* eps_next, float alpha, int64_t c,
                   Arena<float>& arena);
  void CriticChunk(const SacBatch& b, int64_t c, Arena<float>& arena);
  void ActorChunk(const SacBatch& b, const float* eps_cur, float alpha, int64_t c,
                  Arena<float>& arena);
  // out = the sum of the chunks' gradients (each `size` floats), in chunk order.
  void SumChunkGradients(int64_t chunks, size_t size, float* out) const;

  SacConfig config_;
  double target_entropy_ = 0;
  ParamTable actor_table_, critic_table_;
  Mlp actor_, qf1_, qf2_;
  size_t actor_copies_n_ = 0, critic_copies_n_ = 0;
  std::vector<float> actor_params_, critic_params_, target_params_;
  std::vector<float> actor_copies_, critic_copies_;
  std::vector<float> actor_grad_, critic_grad_;
  float log_alpha_ = 0;
  double lr_scale_ = 1.0;
  Adam actor_adam_, critic_adam_, alpha_adam_;
  OwnPool pool_;
  std::vector<Worker> workers_;
  // Per-row and per-chunk state that outlives a stage (sized to the largest batch seen).
  int64_t capacity_ = 0, batch_n_ = 0;
  std::vector<float> y_, logp_, sigma_, chunk_grads_;
  std::vector<ChunkSums> chunk_sums_;
};

}  // namespace counterswarm::fused
