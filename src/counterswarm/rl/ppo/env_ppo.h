// PPO on any registered env by name: `counterswarm train --env NAME` and
// `counterswarm eval RUN_DIR` (docs/ppo.md, "Any env"). The config is the perimeter
// trainer's, with the env's own table under [env] and its registry name as env.name:
//
//   [env]
//   name = "flight"         # counterswarm env list
//   ...                     # the env's keys (counterswarm env describe NAME)
//   [run] [model] [ppo]     # as for perimeter train
//
// An env without set fields (one drone) defaults to model.embedding = "concat" with
// model.critic_embedding = "same": an MLP actor and critic on the flat observation.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <toml++/toml.h>

#include "counterswarm/env/core/env.h"
#include "counterswarm/rl/core/trainer.h"
#include "counterswarm/rl/ppo/policy.h"
#include "counterswarm/rl/ppo/ppo.h"

namespace counterswarm::rl::ppo {

struct EnvTrainConfig {
  std::string env_name;  // [env] name
  toml::table env;       // [env] without `name`: the env's own config table
  RunConfig run;
  nn::ModelConfig model;
  PpoConfig ppo;

  /// The resolved config (the env table with its defaults filled in) as TOML.
  std::string ResolvedToml() const;
};

/// Reads a train config (see the header) from `table`; `source` names it in errors. Throws
/// Error for a missing or unknown env name, unknown keys or bad values.
EnvTrainConfig LoadEnvTrainConfig(const toml::table& table, const std::string& source);

/// The adapter PPO uses for env `name` (the perimeter's centralized critic; none otherwise).
PpoEnvAdapter AdapterFor(const std::string& name, const toml::table& env_table,
                         const std::string& source);

/// Trains into run directory `out` (config.toml, meta.json, metrics.csv, checkpoints/) with
/// the trainer loop; `resume` continues from out/checkpoints/latest.ckpt.
TrainSummary TrainEnv(const EnvTrainConfig& config, const std::filesystem::path& out, bool resume,
                      const std::string& command_line, bool progress);

/// Plays `episodes` episodes of the policy's trained env, deterministic (mean) actions: env
/// k of a batch of `episodes` envs seeded Rng(seed, k) plays episode k. Returns them in env
/// order. `policy` must come from Policy::Load (it names its env).
std::vector<env::EpisodeStats> EvaluateEnvPolicy(Policy& policy, int episodes, uint64_t seed);

}  // namespace counterswarm::rl::ppo
