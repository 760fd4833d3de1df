// Soft Actor-Critic on any registered env with continuous actions (docs/sac.md): the
// trainer-loop side (rl/core/trainer.h) around fused::SacLearner (the update) and a
// ReplayBuffer. The 1-vs-1 dogfight league (issue 11) trains its trainee with it.
//
// Agents. The env's agents of team 0 learn (their transitions fill the buffer and they act
// through the actor); agents of other teams are played by an OpponentFn (the league's
// frozen generations, batched over every env in one call) or, without one, hold zero
// actions. Each agent observes the concatenation of all spec fields (in spec order).
//
// One iteration = `ticks_per_iteration` ticks of all num_envs envs. Per tick:
//   1. learner actions: uniform in [−1, 1] while fewer than learning_starts transitions
//      are stored (the random warm-up), else tanh(μ + σ·ε) from the actor;
//   2. opponent actions from the OpponentFn; all actions are mapped from [−1, 1] to the
//      env's declared action range;
//   3. step the batch (auto-reset); each learner agent's (s, a, r, s', terminated) goes to
//      the buffer, s' being the final observation when its episode ended (so a time-out
//      bootstraps, a terminal does not);
//   4. once learning starts: gradient_steps_per_sample × (learner samples of the tick)
//      updates (fractional ratios carry over), each on a uniform batch of batch_size.
// Determinism: env e draws from Rng(seed, e); warm-up actions, policy noise and batch
// sampling from Rng(seed, stream) of this class; the same seed gives the same run.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "counterswarm/common/rng.h"
#include "counterswarm/env/core/batch_buffers.h"
#include "counterswarm/env/core/batched_env.h"
#include "counterswarm/fused/sac.h"
#include "counterswarm/rl/core/trainer.h"
#include "counterswarm/rl/sac/replay_buffer.h"

namespace counterswarm::rl::sac {

/// SAC hyper-parameters ([sac] section). Defaults are Stable-Baselines3's SAC (the thesis
/// trained with them); rationale in docs/sac.md.
struct SacConfig {
  int num_envs = 1;                 // parallel envs (SB3: one)
  int ticks_per_iteration = 50;     // ticks of all envs per trainer iteration
  int64_t buffer_size = 1'000'000;  // transitions kept
  int batch_size = 256;
  int64_t learning_starts = 100;    // random-action transitions before learning (SB3: 100)
  double gradient_steps_per_sample = 1.0;  // update-to-data ratio (SB3: train_freq 1, 1 step)
  int hidden = 256;                 // units per hidden layer (SB3: [256, 256])
  int hidden_layers = 2;
  double gamma = 0.99;
  double tau = 0.005;               // Polyak factor of the target critics
  double actor_lr = 3e-4, critic_lr = 3e-4, alpha_lr = 3e-4;  // SB3: 3e-4 for all
  bool autotune = true;             // entropy coefficient learned (SB3 ent_coef = "auto")
  double initial_alpha = 1.0;       // α at the start (SB3's "auto" starts at 1)
  double target_entropy_per_dim = -1.0;  // H̄ = this × action dim (SB3: −dim A)
  bool checkpoint_replay_buffer = true;  // the buffer goes into latest.ckpt (exact resume)
  int learner_threads = 0;  // threads of the update; 0 = all cores (same result for any)

  template <class V>
  void Visit(V& v) {
    v("num_envs", num_envs);
    v("ticks_per_iteration", ticks_per_iteration);
    v("buffer_size", buffer_size);
    v("batch_size", batch_size);
    v("learning_starts", learning_starts);
    v("gradient_steps_per_sample", gradient_steps_per_sample);
    v("hidden", hidden);
    v("hidden_layers", hidden_layers);
    v("gamma", gamma);
    v("tau", tau);
    v("actor_lr", actor_lr);
    v("critic_lr", critic_lr);
    v("alpha_lr", alpha_lr);
    v("autotune", autotune);
    v("initial_alpha", initial_alpha);
    v("target_entropy_per_dim", target_entropy_per_dim);
    v("checkpoint_replay_buffer", checkpoint_replay_buffer);
    v("learner_threads", learner_threads);
  }
  /// Throws Error naming the key and the expected range.
  void Validate() const;
};

/// Plays the non-learning agents: `obs` holds n observations (n × obs_dim, the same flat
/// layout as the learner's), `envs` the env index of each row; writes n × act_dim actions
/// in [−1, 1].
using OpponentFn = std::function<void(std::span<const float> obs, std::span<const int> envs,
                                      std::span<float> actions)>;

class Sac final : public Algorithm {
 public:
  /// Takes the batch (its envs' action must be continuous: a declared [low, high] range or
  /// none). Throws Error for a bad config or a spec without a team-0 agent.
  Sac(std::unique_ptr<env::BatchedEnv> batch, const SacConfig& config, uint64_t seed);

  void set_opponent(OpponentFn fn) { opponent_ = std::move(fn); }
  /// Called with the env index whenever an env's episode ended in a tick (after the
  /// transitions are stored, before the next tick), e.g. to draw that env's next opponent.
  void set_on_episode_end(std::function<void(int env)> fn) { on_episode_end_ = std::move(fn); }

  // Algorithm.
  std::vector<std::string> MetricColumns() const override;
  IterationInfo Iterate(io::MetricsRow* row) override;
  int64_t env_steps() const override { return env_steps_; }
  int64_t agent_steps() const override { return agent_steps_; }
  int64_t iteration() const override { return iteration_; }
  int64_t episodes() const override { return episodes_; }
  std::vector<std::pair<int64_t, env::EpisodeStats>> TakeFinishedEpisodes() override;
  void SaveTo(io::Checkpoint* checkpoint) const override;
  void LoadFrom(const io::Checkpoint& checkpoint, const std::string& what) override;

  /// Runs `ticks` ticks (the body of Iterate, for callers that drive SAC tick by tick, such
  /// as the league) ...
  void RunTicks(int ticks);
  /// ... and writes the algorithm's columns (update means since the last call) into `row`.
  void WriteMetrics(io::MetricsRow* row);
  /// Starts from another learner's networks (actor, critics, targets, log α; the Adam
  /// states and the buffer stay fresh): a league generation from its predecessor. Throws
  /// Error when the network sizes differ.
  void LoadNetworks(const fused::SacLearner& from);
  /// Sets α back to sac.initial_alpha (league.inherit_alpha = false).
  void ResetAlpha();

  /// Deterministic (tanh μ) or sampled actions of n flat observations, in [−1, 1].
  void Act(std::span<const float> obs, int64_t n, bool deterministic, std::span<float> actions);
  int obs_dim() const { return obs_dim_; }
  int act_dim() const { return act_dim_; }
  int64_t updates() const { return updates_; }
  const ReplayBuffer& replay() const { return replay_; }
  fused::SacLearner& learner() { return learner_; }
  env::BatchedEnv& batch() { return *batch_; }
  /// The flat observation of every agent of the batch's current state (rows × obs_dim).
  const std::vector<float>& observations() const { return flat_obs_; }

 private:
  void Flatten(const std::vector<std::span<float>>& fields, std::vector<float>* out) const;
  void Tick();

  std::unique_ptr<env::BatchedEnv> batch_;
  SacConfig config_;
  uint64_t seed_;
  int agents_ = 0, obs_dim_ = 0, act_dim_ = 0;
  std::vector<int> learner_agents_, opponent_agents_;
  std::vector<float> act_low_, act_high_;  // the env's range per component (empty: [−1, 1])
  fused::SacLearner learner_;
  ReplayBuffer replay_;
  Rng rng_;
  env::BatchStorage storage_;
  std::vector<float> flat_obs_, flat_final_;  // (E·A) × obs_dim
  std::vector<float> l_obs_, l_act_, eps_;    // learner rows
  std::vector<float> o_obs_, o_act_;          // opponent rows
  std::vector<int> o_env_;
  std::vector<float> env_actions_;            // E × A × act_dim
  std::vector<float> eps_next_, eps_cur_;
  OpponentFn opponent_;
  std::function<void(int)> on_episode_end_;
  double update_credit_ = 0;
  int64_t env_steps_ = 0, agent_steps_ = 0, iteration_ = 0, episodes_ = 0, updates_ = 0;
  std::vector<std::pair<int64_t, env::EpisodeStats>> finished_;
  // Sums of the update statistics since the last metrics row.
  double s_critic_ = 0, s_actor_ = 0, s_alpha_ = 0, s_alpha_loss_ = 0, s_logp_ = 0, s_q_ = 0;
  int64_t s_n_ = 0;
};

/// Builds the learner config of `config` for an env's dimensions.
fused::SacConfig LearnerConfig(const SacConfig& config, int obs_dim, int act_dim);

/// A learner with the networks (sizes and parameters, log α) of a checkpoint's "sac"
/// section, e.g. to play a frozen generation. Throws Error naming `what` for a checkpoint
/// without a valid SAC section.
std::unique_ptr<fused::SacLearner> LearnerFromCheckpoint(const io::Checkpoint& checkpoint,
                                                         const std::string& what);

}  // namespace counterswarm::rl::sac
