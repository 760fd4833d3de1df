// Parameter-sharing PPO for the N-vs-N perimeter arena (issue 3; docs/ppo.md).
//
// Centralized training, decentralized execution: ONE actor-critic (nn::ActorCritic) is
// shared by every defender of every arena. A rollout steps E arenas (PerimeterBatch) for T
// ticks; each tick all E·D defenders are evaluated in one batched forward pass, each on its
// own observation only. The E·D·T agent transitions are pooled into one buffer, GAE is
// computed per defender on its own reward stream, and the shared parameters are updated
// with the clipped PPO objective over `epochs` passes of shuffled minibatches.
//
// Choices worth knowing (rationale in docs/ppo.md):
//  - Truncation (time limit) is NOT treated as terminal: the batch hands back the final
//    observation of finished episodes and its value is bootstrapped (r_T += γ·V(s_T)).
//  - Rewards are multiplied by `reward_scale` for learning only (metrics are in env units):
//    ±100 team events make raw returns ~±100, which would swamp the value loss.
//  - Centralized critic (MAPPO-style, `centralized_critic`, on by default): the critic of
//    defender i reads a global view (team features from CentralizedInput in place of its
//    own position, teammates and attackers in region-centred coordinates), which no single
//    defender can change by moving. The actor never does: execution stays decentralized.
//  - Advantages are Monte-Carlo by default (gae_lambda = 1, rollouts longer than an
//    episode): with bootstrapped advantages the policy learned to exploit critic errors and
//    collapsed into fleeing the attackers (docs/ppo.md, "The flee collapse").
//  - Determinism: env e of the batch draws from Rng(seed, e); exploration noise and the
//    minibatch shuffles from Rng(seed, iteration-derived streams); torch runs with a fixed
//    thread count. Same seed + same thread count → identical rollouts and updates.
#pragma once

#include <cstdint>
#include <deque>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <torch/torch.h>

#include "counterswarm/common/rng.h"
#include "counterswarm/common/thread_pool.h"
#include "counterswarm/env/perimeter/perimeter_batch.h"
#include "counterswarm/env/perimeter/perimeter_config.h"
#include "counterswarm/env/perimeter/perimeter_replay.h"
#include "counterswarm/nn/actor_critic.h"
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

  template <class V>
  void Visit(V& v) {
    v("seed", seed);
    v("total_env_steps", total_env_steps);
    v("log_interval_env_steps", log_interval_env_steps);
    v("checkpoint_interval_env_steps", checkpoint_interval_env_steps);
    v("metrics_window_env_steps", metrics_window_env_steps);
    v("torch_threads", torch_threads);
    v("env_threads", env_threads);
  }
  void Validate() const;
};

/// The whole `perimeter train` config: [run], [env], [model], [ppo].
struct TrainConfig {
  RunConfig run;
  env::perimeter::PerimeterConfig env;
  nn::ModelConfig model;
  PpoConfig ppo;

  template <class V>
  void Visit(V& v) {
    v.Section("run", run);
    v.Section("env", env);
    v.Section("model", model);
    v.Section("ppo", ppo);
  }
  void Validate() const;
};

/// Observation dims of an arena spec, as the embeddings want them.
nn::SetDims DimsOf(const env::perimeter::PerimeterSpec& spec);

/// Caller-owned observation tensors for `rows` defenders, in the layout of PerimeterBuffers.
struct ObsTensors {
  torch::Tensor self, mates, mate_mask, foes, foe_mask;  // (rows × ...)
  static ObsTensors Zeros(int64_t rows, const env::perimeter::PerimeterSpec& spec);
  nn::SetBatch Batch() const { return {self, mates, mate_mask, foes, foe_mask}; }
};

/// Width of the centralized critic input for `spec` (self_dim + 3).
int CentralizedDim(const env::perimeter::PerimeterSpec& spec);
/// Centralized critic input (E·D × CentralizedDim) from observations of E envs × D
/// defenders (rows env-major), team means of: `self` (the team centroid), the live fraction
/// of attacker slots, the nearest live attacker's distance to the region centre and the
/// mean live attacker distance to the centre (scaled units; 0 when none is live). The last
/// two tell the critic how soon a loss can come, which a decentralized critic can only infer
/// from relative positions (docs/ppo.md, "collapse").
torch::Tensor CentralizedInput(const nn::SetBatch& obs, int64_t num_envs, int64_t defenders,
                               bool absolute_obs);

/// Statistics of one training iteration (rollout + update).
struct IterationStats {
  double policy_loss = 0, value_loss = 0, entropy = 0, approx_kl = 0, clip_fraction = 0;
  double explained_variance = 0;
  double learning_rate = 0;
  double rollout_seconds = 0, update_seconds = 0;
  int64_t env_steps = 0;    // env steps of this iteration (E·T)
  int64_t agent_steps = 0;  // agent samples of this iteration (E·T·D)
};

/// What a checkpoint holds besides tensors.
struct CheckpointInfo {
  std::string embedding;     // actor embedding kind
  std::string config_toml;   // the resolved TrainConfig of the run
  int64_t env_steps = 0;
  int64_t agent_steps = 0;
  int64_t iteration = 0;
  int64_t episodes = 0;
  double wall_seconds = 0;
};

/// Parameter-sharing PPO on a PerimeterBatch.
class PerimeterPpo {
 public:
  /// Builds the batch (E = ppo.num_envs arenas), the model and Adam. Sets the torch thread
  /// count to run.torch_threads.
  explicit PerimeterPpo(const TrainConfig& config);

  /// One rollout of T ticks on all arenas, then one PPO update.
  IterationStats Iterate();

  /// Episodes finished since the last call (env units), each with the env-step count at
  /// which it finished; then cleared.
  std::vector<std::pair<int64_t, env::perimeter::EpisodeStats>> TakeFinishedEpisodes();

  int64_t env_steps() const { return env_steps_; }
  int64_t agent_steps() const { return agent_steps_; }
  int64_t iteration() const { return iteration_; }
  int64_t episodes() const { return episodes_; }
  const TrainConfig& config() const { return config_; }
  nn::ActorCritic model() const { return model_; }

  /// Serialises model + optimizer + config + embedding + counters (torch archive bytes).
  std::string CheckpointBytes() const;
  /// Restores a checkpoint written by CheckpointBytes. Throws Error if its embedding or
  /// observation shapes differ from this trainer's (naming both).
  void LoadCheckpointBytes(const std::string& bytes);
  /// Hash of the model parameters (determinism tests).
  double ParameterChecksum() const;
  /// Hash of the env batch state.
  uint64_t EnvStateHash() const { return batch_->StateHash(); }

 private:
  void CollectRollout(IterationStats* stats);
  void Update(IterationStats* stats);
  env::perimeter::PerimeterBuffers Buffers();

  TrainConfig config_;
  env::perimeter::PerimeterSpec spec_;
  int64_t num_envs_, defenders_, rows_;  // rows = E·D
  std::unique_ptr<ThreadPool> pool_;
  std::unique_ptr<env::perimeter::PerimeterBatch> batch_;
  nn::ActorCritic model_{nullptr};
  std::unique_ptr<torch::optim::Adam> optimizer_;

  // Live env buffers (E·D rows) and the final observations of finished episodes.
  ObsTensors obs_, final_obs_;
  torch::Tensor reward_;  // (E·D)
  std::vector<uint8_t> terminated_, truncated_;
  std::vector<float> noise_;

  // Rollout storage (T × E·D × ...).
  ObsTensors store_obs_;
  torch::Tensor store_extra_, store_action_, store_logp_, store_value_, store_reward_,
      store_done_, last_value_;

  int64_t env_steps_ = 0, agent_steps_ = 0, iteration_ = 0, episodes_ = 0;
  double wall_seconds_ = 0;  // training wall time so far (carried through checkpoints)
  Rng rng_;                  // exploration noise and minibatch shuffles
  std::vector<std::pair<int64_t, env::perimeter::EpisodeStats>> finished_;

 public:
  /// Wall time of previous sessions of this run (from a resumed checkpoint), s.
  double wall_seconds() const { return wall_seconds_; }
  void set_wall_seconds(double s) { wall_seconds_ = s; }
};

/// Loads a checkpoint file's info (embedding, config, counters) without building a model.
CheckpointInfo ReadCheckpointInfo(const std::filesystem::path& path);

/// A trained policy for decentralized execution on single arenas (eval, replays): writes
/// each defender's own observation and applies the deterministic mean action μ. Works for
/// any swarm size the embedding supports (concat throws a clear Error otherwise).
class LearnedPolicy {
 public:
  /// Deterministic execution (μ) by default; with `stochastic`, actions are sampled from
  /// N(μ, σ²) with noise from Rng(seed) (still decentralized: each defender's own noise).
  explicit LearnedPolicy(nn::ActorCritic model, bool stochastic = false, uint64_t seed = 0)
      : model_(std::move(model)), stochastic_(stochastic), rng_(seed, 0x9e37ull) {}
  /// Fills actions (D × 2) for `arena`.
  void Act(const env::perimeter::PerimeterArena& arena, float* actions);
  /// Deterministic actions (rows × A) for a batch of observations.
  torch::Tensor ActBatch(const nn::SetBatch& obs);
  /// As a PerimeterPolicy (shares this object's buffers; not thread-safe).
  env::perimeter::PerimeterPolicy AsPolicy();

 private:
  nn::ActorCritic model_;
  bool stochastic_ = false;
  Rng rng_;
  ObsTensors obs_;
  int64_t rows_ = -1, mates_ = -1, foes_ = -1;
};

/// Rebuilds the model stored in a checkpoint file (for eval). Returns it with the run's
/// config. Throws Error naming the file on a missing or malformed checkpoint.
std::pair<nn::ActorCritic, TrainConfig> LoadPolicyCheckpoint(const std::filesystem::path& path);

/// Metric columns of metrics.csv (docs/ppo.md).
const std::vector<std::string>& MetricColumns();

/// Trains into run directory `out` (config.toml, meta.json, metrics.csv, checkpoints/).
/// With `resume`, continues from out/checkpoints/latest.pt (the requested config must use
/// the same embedding and arena shapes) up to config.run.total_env_steps. Prints a progress
/// line when `progress`. Returns the final metrics row as name → value.
struct TrainSummary {
  int64_t env_steps = 0;
  double wall_seconds = 0;
  double final_team_reward = 0;  // mean team reward over the latest metrics window
  double final_win_rate = 0;
};
TrainSummary Train(const TrainConfig& config, const std::filesystem::path& out, bool resume,
                   const std::string& command_line, bool progress);

}  // namespace counterswarm::rl::ppo
