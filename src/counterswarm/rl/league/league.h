// The competitive self-play league of the 1-vs-1 dogfight (thesis §2.3; docs/dogfight.md,
// "League"): generations of SAC trainees, each trained against a pool of frozen past
// generations, with generational hyperparameter scaling (the env's generation table).
//
//   generation n = 1..G, trainee j = 0..k−1:
//     start from generation n−1's trainee j (networks; Adam and the buffer fresh), or from
//     scratch at n = 1;
//     train steps_per_generation env steps on num_envs dogfight arenas set to generation n
//     (table row, shaping schedule); each episode's trainer is drawn by the
//     OpponentSampler (generation g of [⌊δ(n−1)⌋, n−1], 0 = the uniform random actor; for
//     g >= 1 one of its k trainees, uniformly), and all arenas' trainers act in one batched
//     call per frozen policy per tick;
//     freeze it: generations/g<n>[t<j>]/policy.ckpt joins the pool.
//
// Run directory: config.toml, meta.json, league.json (the pool so far, rewritten
// atomically after every generation), generations/<name>/ (each a trainer run: metrics.csv,
// checkpoints/latest.ckpt, policy.ckpt once finished). --resume skips finished
// generations and resumes the current one from its latest checkpoint (kill -9 included).
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "counterswarm/env/dogfight/dogfight_config.h"
#include "counterswarm/rl/sac/sac.h"

namespace counterswarm::rl::league {

/// The league's own keys ([league]).
struct LeagueOptions {
  int generations = 5;                        // G (thesis: 5)
  int64_t steps_per_generation = 2'000'000;   // env steps per trainee (thesis: 2 M)
  double delta = 0.0;                         // δ: opponent window start ⌊δ(n−1)⌋ (thesis: 0)
  int trainees = 1;                           // k independent trainees per generation
  std::string opponent_sampling = "uniform";  // uniform | pfsp (opponent_sampler.h)
  bool opponent_deterministic = false;        // frozen opponents act tanh(μ) (else sample)
  double latest_share = 0.0;                  // share of episodes against generation n−1 (opponent_sampler.h)
  // Generation n >= 2 starts from n−1's networks and its entropy coefficient α (true), or
  // from sac.initial_alpha (false: the exploration of a fresh start on inherited networks).
  bool inherit_alpha = true;
  // Beyond the thesis: the scripted pilot (baselines/) joins generation 0 beside the random
  // actor as a training opponent (generation 0 is then either, equally often).
  bool scripted_opponent = false;
  // Beyond the thesis (constant rates, SB3's default): the SAC learning rates fall linearly
  // over each generation's steps from sac.*_lr to this fraction of them (1 = constant).
  double final_lr_fraction = 1.0;
  int64_t metrics_every_episodes = 100;       // a metrics row every this many episodes
  int64_t checkpoint_interval_env_steps = 200'000;  // periodic checkpoints (latest: every row)
  int env_threads = 1;                        // threads stepping the arenas

  template <class V>
  void Visit(V& v) {
    v("generations", generations);
    v("steps_per_generation", steps_per_generation);
    v("delta", delta);
    v("trainees", trainees);
    v("opponent_sampling", opponent_sampling);
    v("opponent_deterministic", opponent_deterministic);
    v("latest_share", latest_share);
    v("inherit_alpha", inherit_alpha);
    v("scripted_opponent", scripted_opponent);
    v("final_lr_fraction", final_lr_fraction);
    v("metrics_every_episodes", metrics_every_episodes);
    v("checkpoint_interval_env_steps", checkpoint_interval_env_steps);
    v("env_threads", env_threads);
  }
  void Validate() const;
};

/// The whole config of `counterswarm dogfight train`.
struct LeagueConfig {
  uint64_t seed = 1;
  LeagueOptions league;
  sac::SacConfig sac;
  env::dogfight::DogfightConfig env;

  template <class V>
  void Visit(V& v) {
    v("seed", seed);
    v.Section("league", league);
    v.Section("sac", sac);
    v.Section("env", env);
  }
  void Validate() const;
};

/// Name of trainee j of generation n in the pool and under generations/: "g<n>" when the
/// league has one trainee per generation, else "g<n>t<j>".
std::string TraineeName(int generation, int trainee, int trainees);

/// What a finished (or interrupted) league reports.
struct LeagueSummary {
  int generations_done = 0;
  double wall_seconds = 0;
  std::vector<std::string> pool;  // names of the frozen trainees, in order
  std::vector<double> final_win_rates;  // per trainee: the win rate of its last metrics window
};

/// Trains the league into `out` (see the header). `resolved_toml` is what config.toml
/// holds. Throws Error for a bad config, a non-empty `out` without `resume`, or a `resume`
/// without a league in `out`.
LeagueSummary RunLeague(const LeagueConfig& config, const std::filesystem::path& out, bool resume,
                        const std::string& command_line, bool progress);

/// The pool of a league run directory: (name, generation, policy file) in training order.
struct PoolEntry {
  std::string name;
  int generation = 0;
  std::filesystem::path policy;
};
/// Reads `run_dir`/league.json. Throws Error naming the file when it is missing or corrupt.
std::vector<PoolEntry> ReadPool(const std::filesystem::path& run_dir);

}  // namespace counterswarm::rl::league
