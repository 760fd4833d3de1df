// Parameter-sharing PPO on any registered env (docs/ppo.md): ONE actor-critic shared by
// every agent of every env of an env::BatchedEnv. A rollout steps the E envs for T ticks;
// each tick all E·A agents are evaluated in one batched forward pass, each on its own
// observation only. The E·A·T agent transitions are pooled, GAE is computed per agent on
// its own reward stream, and the shared parameters are updated with the clipped PPO
// objective over `epochs` passes of shuffled minibatches.
//
// The spec decides the network input (ObsLayout): the env's vector fields (concatenated)
// are the agent's own features; a set field of role "teammates" and one of role
// "opponents" (with their masks) feed the set embeddings (concat, mean, attention). An env
// with no set fields (a single drone) is learned by concat, which is then an MLP on the
// flat observation. What only one env knows (a centralized critic's global view) comes in
// through a PpoEnvAdapter; perimeter_ppo.h holds the perimeter's.
//
// Choices worth knowing (rationale in docs/ppo.md):
//  - Truncation (time limit) is NOT treated as terminal: the batch hands back the final
//    observation of finished episodes and its value is bootstrapped (r_T += γ·V(s_T)).
//  - Rewards are multiplied by `reward_scale` for learning only (metrics are in env units).
//  - Advantages are Monte-Carlo by default (gae_lambda = 1, rollouts longer than an episode).
//  - Determinism: env e of the batch draws from Rng(seed, e); exploration noise and the
//    minibatch shuffles from Rng(seed, iteration-derived streams); torch runs with a fixed
//    thread count. Same seed + same thread count → identical rollouts and updates; with
//    the fused backend (model.backend, fused_learner.h) any learner thread count gives the
//    same result.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>
#include <torch/torch.h>

#include "counterswarm/common/rng.h"
#include "counterswarm/common/thread_pool.h"
#include "counterswarm/env/core/batched_env.h"
#include "counterswarm/env/core/env_spec.h"
#include "counterswarm/nn/actor_critic.h"
#include "counterswarm/rl/core/trainer.h"
#include "counterswarm/rl/ppo/fused_learner.h"
#include "counterswarm/rl/ppo/ppo_math.h"

namespace counterswarm::rl::ppo {

/// PPO hyper-parameters ([ppo] section). Defaults and their rationale: docs/ppo.md.
struct PpoConfig {
  // Parallel arenas per rollout. 16 arenas × 10 defenders = 160 agents per forward.
  int num_envs = 16;
  // Ticks per arena per rollout: longer than an episode (≈ 150 ticks at 10 v 10), so most
  // returns are whole-episode Monte-Carlo returns and only each arena's last, unfinished
  // episode is bootstrapped from V. E·T = 8192 env steps (≈ 55 episodes) per update, ~49
  // updates in the 0.4 M-step budget. Short rollouts (64 ticks) bootstrap nearly every
  // sample and let the policy exploit critic errors: docs/ppo.md, "collapse".
  int rollout_steps = 512;
  // Passes over the rollout buffer per update.
  int epochs = 4;
  // Agent samples per minibatch (20 minibatches per epoch at 10 v 10 with the defaults).
  int minibatch_size = 4096;
  double gamma = 0.99;        // discount per tick (horizon ~100 ticks ≈ an approach leg)
  double gae_lambda = 1.0;    // GAE λ: 1 = Monte-Carlo advantages (RLlib's default; see collapse)
  double clip = 0.2;          // surrogate clip ε (standard)
  double value_clip = 0.0;    // 0 = plain value MSE (value clipping rarely helps; Andrychowicz 2021)
  double value_coef = 0.5;    // weight of the value loss
  double entropy_coef = 0.0;  // entropy bonus (0: Gaussian σ is learned; continuous control)
  double learning_rate = 1e-3;  // Adam step size (5e-4: ablation in docs/reproduction-fig3.2.md)
  bool lr_decay = true;       // linear decay of the step size to 10% over the run
  double adam_eps = 1e-5;     // Adam ε (PPO implementations use 1e-5, not 1e-8)
  double max_grad_norm = 0.5;  // global gradient-norm clip
  bool normalize_advantages = true;  // per minibatch, zero mean / unit std
  double reward_scale = 0.01;  // rewards × this for learning (win/loss ±100 → ±1)
  bool bootstrap_truncated = true;  // bootstrap V(s_T) at the time limit (else terminal)
  bool centralized_critic = true;   // MAPPO-style global-view critic (see header)

  template <class V>
  void Visit(V& v) {
    v("num_envs", num_envs);
    v("rollout_steps", rollout_steps);
    v("epochs", epochs);
    v("minibatch_size", minibatch_size);
    v("gamma", gamma);
    v("gae_lambda", gae_lambda);
    v("clip", clip);
    v("value_clip", value_clip);
    v("value_coef", value_coef);
    v("entropy_coef", entropy_coef);
    v("learning_rate", learning_rate);
    v("lr_decay", lr_decay);
    v("adam_eps", adam_eps);
    v("max_grad_norm", max_grad_norm);
    v("normalize_advantages", normalize_advantages);
    v("reward_scale", reward_scale);
    v("bootstrap_truncated", bootstrap_truncated);
    v("centralized_critic", centralized_critic);
  }
  void Validate() const;
};

/// Run-level settings ([run] section).
struct RunConfig {
  uint64_t seed = 1;                  // everything random derives from it
  int64_t total_env_steps = 400000;   // env steps (= ticks of one arena) to train for
  int64_t log_interval_env_steps = 4096;    // a metrics.csv row at least this often
  int64_t checkpoint_interval_env_steps = 100000;  // periodic checkpoints (latest: every log)
  int64_t metrics_window_env_steps = 4000;  // episodes finished in the latest N env steps
  int torch_threads = 1;  // libtorch intra-op threads (1 is fastest on 2 cores: docs/ppo.md)
  int env_threads = 1;    // threads stepping the arenas (1 = inline, no pool)
  // Threads of the fused backend's forward passes and updates; results are bit-identical
  // for any count (fused_learner.h). 0 = all cores (COUNTERSWARM_THREADS or the hardware).
  int learner_threads = 0;

  template <class V>
  void Visit(V& v) {
    v("seed", seed);
    v("total_env_steps", total_env_steps);
    v("log_interval_env_steps", log_interval_env_steps);
    v("checkpoint_interval_env_steps", checkpoint_interval_env_steps);
    v("metrics_window_env_steps", metrics_window_env_steps);
    v("torch_threads", torch_threads);
    v("env_threads", env_threads);
    v("learner_threads", learner_threads);
  }
  void Validate() const;
};

/// Which spec fields feed the network (see the header comment).
struct ObsLayout {
  std::vector<int> vector_fields;    // concatenated into `self`
  int mates = -1, mate_mask = -1;    // the "teammates" set and its mask (-1: none)
  int foes = -1, foe_mask = -1;      // the "opponents" set and its mask (-1: none)
  nn::SetDims dims;                  // what the embeddings are built for
  /// From `spec`; throws Error for a spec PPO cannot embed (no vector field, two sets of
  /// one role, a set without a role).
  static ObsLayout Of(const env::EnvSpec& spec);
};

/// Observation tensors for `rows` agents, one per spec field (rows × per-agent shape).
struct ObsTensors {
  std::vector<torch::Tensor> fields;
  static ObsTensors Zeros(int64_t rows, const env::EnvSpec& spec);
  /// The embedding input: `self` = the vector fields (one tensor, or concatenated), the
  /// sets (empty rows × 0 × 1 tensors when the env has none).
  nn::SetBatch Batch(const ObsLayout& layout) const;
  /// Spans over the fields' data (for env::BatchBuffers).
  std::vector<std::span<float>> Spans() const;
};

/// What PPO needs from one env beyond its spec.
struct PpoEnvAdapter {
  // Width of the centralized critic input; 0 = the env declares none (then
  // ppo.centralized_critic has no effect).
  int critic_extra_dim = 0;
  // Centralized critic input (rows × critic_extra_dim) from an observation batch of
  // `envs` envs × `agents` agents (rows env-major).
  std::function<torch::Tensor(const nn::SetBatch& obs, int64_t envs, int64_t agents)> critic_input;
  // The sets as the centralized critic sees them (ActorCritic::CriticView); unset = as
  // observed.
  nn::ActorCriticImpl::CriticSetsFn critic_sets;
};

/// Statistics of one training iteration (rollout + update).
struct IterationStats {
  double policy_loss = 0, value_loss = 0, entropy = 0, approx_kl = 0, clip_fraction = 0;
  double explained_variance = 0;
  double learning_rate = 0;
  double rollout_seconds = 0, update_seconds = 0;
  int64_t env_steps = 0;    // env steps of this iteration (E·T)
  int64_t agent_steps = 0;  // agent samples of this iteration (E·T·A)
};

/// What a checkpoint holds besides tensors.
struct CheckpointInfo {
  std::string embedding;     // actor embedding kind
  std::string config_toml;   // the resolved train config of the run
  int64_t env_steps = 0;
  int64_t agent_steps = 0;
  int64_t iteration = 0;
  int64_t episodes = 0;
};

/// Everything a Ppo is built from.
struct PpoSetup {
  RunConfig run;
  nn::ModelConfig model;
  PpoConfig ppo;
  std::string config_toml;  // the run's resolved config (stored in checkpoints)
  // Builds the E = ppo.num_envs envs, env e seeded Rng(seed, e), stepped on `pool`.
  std::function<env::BatchedEnv(uint64_t seed, ThreadPool* pool)> make_batch;
  PpoEnvAdapter adapter;
};

/// Parameter-sharing PPO on a batched env; an rl::Algorithm for the trainer loop.
class Ppo : public rl::Algorithm {
 public:
  /// Builds the batch, the model and Adam. Sets the torch thread count to
  /// run.torch_threads. Throws Error for configs or specs that cannot work together.
  explicit Ppo(PpoSetup setup);

  /// One rollout of T ticks on all envs, then one PPO update.
  IterationStats Iterate();

  // rl::Algorithm
  std::vector<std::string> MetricColumns() const override;
  rl::IterationInfo Iterate(io::MetricsRow* row) override;
  int64_t env_steps() const override { return env_steps_; }
  int64_t agent_steps() const override { return agent_steps_; }
  int64_t iteration() const override { return iteration_; }
  int64_t episodes() const override { return episodes_; }
  std::vector<std::pair<int64_t, env::EpisodeStats>> TakeFinishedEpisodes() override;
  /// Section "ppo": the torch archive of CheckpointBytes.
  void SaveTo(io::Checkpoint* checkpoint) const override;
  /// From section "ppo" (or a legacy bare torch archive); see LoadCheckpointBytes.
  void LoadFrom(const io::Checkpoint& checkpoint, const std::string& what) override;

  const env::EnvSpec& spec() const { return batch_->spec(); }
  const ObsLayout& layout() const { return layout_; }
  /// The network (with the fused backend, a libtorch mirror of its parameters, updated
  /// after every iteration).
  nn::ActorCritic model() const { return model_; }
  /// The fused backend's learner (null with model.backend = "torch").
  FusedLearner* fused_learner() const { return fused_.get(); }

  /// Serialises model + optimizer + config + embedding + counters + the step-size schedule
  /// (torch archive bytes).
  std::string CheckpointBytes() const;
  /// Restores a checkpoint written by CheckpointBytes. Throws Error if its embedding or
  /// observation shapes differ from this trainer's (naming both). The step-size schedule
  /// continues from the checkpoint's rate: with a larger run.total_env_steps it decays
  /// linearly from there to the final 10 % at the new total (no jump back up).
  void LoadCheckpointBytes(const std::string& bytes);
  /// Hash of the model parameters (determinism tests).
  double ParameterChecksum() const;
  /// Hash of the env batch state.
  uint64_t EnvStateHash() const { return batch_->StateHash(); }
  /// Fraction of the step-size decay done at `env_steps` (0 → learning_rate, 1 → 10 %).
  double LrProgress(int64_t env_steps) const;

  // --- the last rollout, for tests ---
  /// (T × E·A) rewards as learned from (scaled, with truncation bootstraps added).
  const torch::Tensor& rollout_rewards() const { return store_reward_; }
  /// (T × E·A) 1 where the step ended an episode.
  const torch::Tensor& rollout_dones() const { return store_done_; }
  /// Final observations of the episodes that ended most recently (E·A rows).
  nn::SetBatch final_observations() const { return final_obs_.Batch(layout_); }

 private:
  void CollectRollout(IterationStats* stats);
  void Update(IterationStats* stats);
  env::BatchBuffers Buffers();
  torch::Tensor CriticInput(const nn::SetBatch& obs, int64_t envs) const;
  // The flat rollout as the fused learner reads it: the tensors it points into (kept alive
  // here) and the pointer view.
  struct FusedRollout {
    nn::SetBatch actor, critic;
    std::vector<torch::Tensor> tensors;
    FusedLearner::Rollout view;
  };
  FusedRollout FusedRolloutOf(const nn::SetBatch& flat, const torch::Tensor& extra_flat,
                              const torch::Tensor& adv, const torch::Tensor& ret,
                              const torch::Tensor& act, const torch::Tensor& logp,
                              const torch::Tensor& value);
  // μ and V of `batch` (rows; V only where mu is null) with the fused network.
  void FusedForward(const nn::SetBatch& batch, const torch::Tensor& extra, const int64_t* idx,
                    int64_t n, float* mu, float* value);

  PpoSetup setup_;
  bool central_ = false;  // a centralized critic input is in use
  ObsLayout layout_;
  int64_t num_envs_ = 0, agents_ = 0, rows_ = 0;  // rows = E·A
  std::unique_ptr<ThreadPool> pool_;
  std::unique_ptr<env::BatchedEnv> batch_;
  nn::ActorCritic model_{nullptr};
  std::unique_ptr<torch::optim::Adam> optimizer_;
  std::unique_ptr<FusedLearner> fused_;  // model.backend = "fused"

  // Live env buffers (E·A rows) and the final observations of finished episodes.
  ObsTensors obs_, final_obs_;
  torch::Tensor reward_;  // (E·A)
  std::vector<uint8_t> terminated_, truncated_;
  std::vector<float> mean_;  // the rollout tick's action means (E·A × A)

  // Rollout storage (T × E·A × ...).
  ObsTensors store_obs_;
  torch::Tensor store_extra_, store_action_, store_logp_, store_value_, store_reward_,
      store_done_, last_value_;
  torch::Tensor critic_mates_, critic_foes_;  // the fused update's critic-view sets

  int64_t env_steps_ = 0, agent_steps_ = 0, iteration_ = 0, episodes_ = 0;
  // Step-size schedule: linear in env steps from (lr_anchor_steps_, lr_anchor_progress_) to
  // progress 1 at run.total_env_steps; (0, 0) for a run that started from scratch.
  int64_t lr_anchor_steps_ = 0;
  double lr_anchor_progress_ = 0;
  Rng rng_;  // exploration noise and minibatch shuffles
  std::vector<std::pair<int64_t, env::EpisodeStats>> finished_;
};

/// The network-shaping keys that must match for stored parameters to load.
std::string ArchitectureOf(const nn::ModelConfig& model, bool centralized);

/// The PPO archive of a checkpoint file (section "ppo", or a legacy bare torch archive).
const std::string& PpoSection(const io::Checkpoint& checkpoint, const std::string& what);

/// Loads a checkpoint file's info (embedding, config, counters) without building a model.
CheckpointInfo ReadCheckpointInfo(const std::filesystem::path& path);

/// Rebuilds the actor-critic stored in `ppo_archive` for observation dims `dims` (eval);
/// `what` names the file in errors.
nn::ActorCritic LoadModel(const std::string& ppo_archive, const nn::ModelConfig& model,
                          const nn::SetDims& dims, int action_dim, int critic_extra_dim,
                          const nn::ActorCriticImpl::CriticSetsFn& critic_sets,
                          const std::string& what);

/// The trainer loop's options for a PPO run: intervals from `run`, checkpoint kind "ppo".
rl::TrainerOptions PpoTrainerOptions(const RunConfig& run, std::string label,
                                     std::vector<std::string> episode_stats, bool show_progress);

/// One PPO training run into run directory `out` (both train verbs; the caller has checked
/// the directory with rl::CheckRunDirectory before building `ppo`): with `resume`, restores
/// the latest checkpoint; writes config.toml (`config_toml`) and meta.json (`meta` plus
/// seed, torch threads, the resumed step count and, at the end, the summary), then runs
/// the trainer loop.
TrainSummary TrainPpoRun(Ppo& ppo, const rl::TrainerOptions& options, const RunConfig& run,
                         const std::string& config_toml, const nlohmann::json& meta,
                         const std::filesystem::path& out, bool resume,
                         const std::string& command_line);

}  // namespace counterswarm::rl::ppo
