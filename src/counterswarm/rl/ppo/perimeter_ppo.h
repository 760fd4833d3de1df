// Parameter-sharing PPO for the N-vs-N perimeter arena (issue 3; docs/ppo.md): the
// perimeter's adapter to the generic Ppo (ppo.h) and the `perimeter train | eval` pieces.
//
//  - TrainConfig: [run], [env] (the arena's PerimeterConfig), [model], [ppo].
//  - The centralized critic (MAPPO-style, `ppo.centralized_critic`, on by default): the
//    critic of defender i reads a global view (team features from CentralizedInput in place
//    of its own position, teammates and attackers in region-centred coordinates), which no
//    single defender can change by moving. The actor never does: execution stays
//    decentralized. With gae_lambda = 1 and rollouts longer than an episode, this cured the
//    "flee" collapse (docs/ppo.md).
//  - LearnedPolicy: decentralized execution of a trained policy on single arenas (eval,
//    replays); LoadPolicyCheckpoint rebuilds it from a checkpoint file.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include <torch/torch.h>

#include "counterswarm/common/rng.h"
#include "counterswarm/env/perimeter/perimeter_config.h"
#include "counterswarm/env/perimeter/perimeter_env.h"
#include "counterswarm/env/perimeter/perimeter_replay.h"
#include "counterswarm/nn/actor_critic.h"
#include "counterswarm/rl/core/trainer.h"
#include "counterswarm/rl/ppo/policy.h"
#include "counterswarm/rl/ppo/ppo.h"

namespace counterswarm::rl::ppo {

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

/// The sets of relative observations in region-centred coordinates (the observer's own
/// position, self[0:2], added to every entry's first two features; padding stays 0): what
/// the perimeter's centralized critic sees.
nn::SetBatch RegionCentredSets(const nn::SetBatch& obs);

/// The perimeter's PpoEnvAdapter (centralized critic input, region-centred critic sets).
PpoEnvAdapter PerimeterAdapter(const env::perimeter::PerimeterConfig& env);

/// PPO on a batch of perimeter arenas built from a TrainConfig.
class PerimeterPpo final : public Ppo {
 public:
  /// Builds the batch (E = ppo.num_envs arenas), the model and Adam (validates `config`).
  explicit PerimeterPpo(const TrainConfig& config);
  const TrainConfig& config() const { return config_; }

 private:
  TrainConfig config_;
};

/// A trained policy for decentralized execution on single arenas (eval, replays): writes
/// each defender's own observation and applies the deterministic mean action μ. Works for
/// any swarm size the embedding supports (concat throws a clear Error otherwise).
class LearnedPolicy {
 public:
  /// Deterministic execution (μ) by default; with `stochastic`, actions are sampled from
  /// N(μ, σ²) with noise from Rng(seed) (still decentralized: each defender's own noise).
  explicit LearnedPolicy(Policy policy, bool stochastic = false, uint64_t seed = 0)
      : policy_(std::move(policy)), stochastic_(stochastic), rng_(seed, 0x9e37ull) {}
  explicit LearnedPolicy(const nn::ActorCritic& model, bool stochastic = false, uint64_t seed = 0)
      : LearnedPolicy(Policy(model), stochastic, seed) {}
  /// Fills actions (D × 2) for `arena`.
  void Act(const env::perimeter::PerimeterArena& arena, float* actions);
  /// As a PerimeterPolicy (shares this object's buffers; not thread-safe).
  env::perimeter::PerimeterPolicy AsPolicy();

 private:
  Policy policy_;
  bool stochastic_ = false;
  Rng rng_;
  env::perimeter::PerimeterSpec shape_;  // of the arena the spec was made for
  env::EnvSpec spec_;
};

/// Rebuilds the model stored in a checkpoint file (for eval). Returns it with the run's
/// config. Throws Error naming the file on a missing or malformed checkpoint.
std::pair<nn::ActorCritic, TrainConfig> LoadPolicyCheckpoint(const std::filesystem::path& path);

/// Every metrics.csv column of a perimeter PPO run (docs/ppo.md).
std::vector<std::string> MetricColumns();

/// Trains into run directory `out` (config.toml, meta.json, metrics.csv, checkpoints/)
/// through the trainer loop (rl/core/trainer.h). With `resume`, continues from
/// out/checkpoints/latest.ckpt (the requested config must use the same embedding and arena
/// shapes) up to config.run.total_env_steps. Prints a progress line when `progress`.
using rl::TrainSummary;
TrainSummary Train(const TrainConfig& config, const std::filesystem::path& out, bool resume,
                   const std::string& command_line, bool progress);

}  // namespace counterswarm::rl::ppo
