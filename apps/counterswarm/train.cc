// `counterswarm train --env NAME` and `counterswarm eval RUN_DIR`: PPO on any registered
// env (rl/ppo/env_ppo.h; docs/ppo.md, "Any env"). `perimeter train | eval` stay the
// perimeter's own verbs with its swarm-size flags and scenario matrix.
#include "command.h"

#if defined(COUNTERSWARM_HAVE_TORCH) && __has_include("counterswarm/rl/ppo/env_ppo.h")

#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "counterswarm/common/check.h"
#include "counterswarm/common/config.h"
#include "counterswarm/env/registry/env_registry.h"
#include "counterswarm/eval/wilson_interval.h"
#include "counterswarm/io/atomic_file.h"
#include "counterswarm/rl/ppo/env_ppo.h"
#include "out_dir.h"

namespace counterswarm::app {
namespace {

namespace fs = std::filesystem;

struct TrainOptions {
  ConfigOptions config;
  std::string env;
  int64_t steps = 0;
  int64_t seed = 0;
  std::string out;
  bool resume = false;
  bool force = false;
  bool quiet = false;
};

void RunTrain(const TrainOptions& o, CLI::App& cmd) {
  ThrowUnless(!(o.resume && o.force), "give --resume (continue the run in --out) or --force "
              "(replace it), not both");
  // Precedence: defaults < --config (or the run's own config.toml on --resume) < --set < flags.
  const std::string base = TrainConfigBase(o.config, o.out, o.resume);
  toml::table t = base.empty() ? toml::table{} : config::ParseTomlFile(base);
  for (const auto& s : o.config.overrides) config::ApplyOverride(&t, s);
  if (cmd.count("--env")) config::ApplyOverride(&t, "env.name=\"" + o.env + "\"");
  if (cmd.count("--steps")) config::ApplyOverride(&t, fmt::format("run.total_env_steps={}", o.steps));
  if (cmd.count("--seed")) config::ApplyOverride(&t, fmt::format("run.seed={}", o.seed));
  const auto c = rl::ppo::LoadEnvTrainConfig(t, base.empty() ? "--set" : base);
  if (!o.resume) PrepareOutDir(o.out, o.force, /*resume_hint=*/true);
  const auto s = rl::ppo::TrainEnv(c, o.out, o.resume, CommandLine(), !o.quiet);
  std::printf("train %s: %lld env steps, team reward %.2f, win rate %.2f (latest %lld env "
              "steps), %.1f s -> %s\nnext: counterswarm eval %s\n",
              c.env_name.c_str(), static_cast<long long>(s.env_steps), s.final_team_reward,
              s.final_win_rate, static_cast<long long>(c.run.metrics_window_env_steps),
              s.wall_seconds, o.out.c_str(), o.out.c_str());
}

RegisterCommand train_command("", "train", "Train PPO on any registered env (counterswarm env list)",
                              [](CLI::App& cmd) {
  auto o = std::make_shared<TrainOptions>();
  AddConfigOptions(cmd, &o->config, "env.reward.alive=0.1 --set ppo.num_envs=32");
  const rl::ppo::RunConfig run;
  cmd.add_option("--env", o->env, "env name (env.name; counterswarm env list)")
      ->default_str("the config's env.name (required)");
  cmd.add_option("--steps", o->steps, "env steps to train for (run.total_env_steps; rounded up "
                 "to whole rollouts of ppo.num_envs x ppo.rollout_steps)")
      ->check(IntegerIn(1, int64_t{1} << 50))
      ->default_str(fmt::format("the config's ({})", run.total_env_steps));
  cmd.add_option("--seed", o->seed, "seed (run.seed)")
      ->check(IntegerIn(0, INT64_MAX))
      ->default_str(fmt::format("the config's ({})", run.seed));
  cmd.add_option("--out", o->out, "run directory (a non-empty one is refused unless --resume "
                 "or --force)")->required();
  cmd.add_flag("--resume", o->resume, "continue the run in --out from checkpoints/latest.ckpt");
  AddForceFlag(cmd, &o->force);
  cmd.add_flag("--quiet", o->quiet, "no progress line");
  cmd.footer("Example: counterswarm train --env flight --config configs/flight-ppo.toml "
             "--seed 1 --out runs/flight-s1");
  cmd.callback([o, &cmd] { RunTrain(*o, cmd); });
});

struct EvalOptions {
  std::string run_dir, checkpoint;
  int episodes = 200;
  uint64_t seed = 12345;
};

void RunEval(const EvalOptions& o) {
  ThrowUnless(o.episodes >= 1, "--episodes must be >= 1, got {}", o.episodes);
  const fs::path run(o.run_dir);
  const fs::path ckpt = o.checkpoint.empty() ? rl::FindLatestCheckpoint(run) : fs::path(o.checkpoint);
  auto policy = rl::ppo::Policy::Load(ckpt);
  const auto episodes = rl::ppo::EvaluateEnvPolicy(policy, o.episodes, o.seed);
  const auto& spec_stats = policy.trained_spec().episode_stats;
  double reward = 0, win = 0, loss = 0, len = 0;
  std::vector<double> extra(spec_stats.size(), 0.0);
  for (const auto& e : episodes) {
    reward += e.team_reward;
    win += e.win;
    loss += e.loss;
    len += e.length;
    for (size_t k = 0; k < extra.size(); ++k) extra[k] += e.extra[k];
  }
  const double n = static_cast<double>(episodes.size());
  const auto [lo, hi] = eval::WilsonInterval(win, n);
  nlohmann::json j = {{"checkpoint", ckpt.string()}, {"env", policy.env_name()},
                      {"episodes", episodes.size()}, {"seed", o.seed},
                      {"mode", "deterministic"},     {"mean_team_reward", reward / n},
                      {"win_rate", win / n},         {"win_low", lo},
                      {"win_high", hi},              {"loss_rate", loss / n},
                      {"mean_length", len / n}};
  std::string csv = "episode,team_reward,length,win,loss";
  for (const auto& s : spec_stats) csv += "," + s;
  csv += "\n";
  for (size_t i = 0; i < episodes.size(); ++i) {
    const auto& e = episodes[i];
    csv += fmt::format("{},{:.4f},{},{},{}", i, e.team_reward, e.length, int(e.win), int(e.loss));
    for (size_t k = 0; k < extra.size(); ++k) csv += fmt::format(",{:.6g}", e.extra[k]);
    csv += "\n";
  }
  std::printf("eval %s: %zu episodes (deterministic mean actions, env k seeded Rng(%llu, k))\n",
              policy.env_name().c_str(), episodes.size(),
              static_cast<unsigned long long>(o.seed));
  std::printf("  win rate %.3f [95%% CI %.3f, %.3f]   loss rate %.3f   team reward %.3f   "
              "length %.1f\n",
              win / n, lo, hi, loss / n, reward / n, len / n);
  for (size_t k = 0; k < extra.size(); ++k) {
    j["mean_" + spec_stats[k]] = extra[k] / n;
    std::printf("  mean %s %.4g\n", spec_stats[k].c_str(), extra[k] / n);
  }
  io::AtomicWriteFile(run / "eval.json", j.dump(2) + "\n");
  io::AtomicWriteFile(run / "eval_episodes.csv", csv);
  std::printf("wrote %s and %s\n", (run / "eval.json").c_str(), (run / "eval_episodes.csv").c_str());
}

RegisterCommand eval_command("", "eval", "Evaluate a `counterswarm train` run on its env",
                             [](CLI::App& cmd) {
  auto o = std::make_shared<EvalOptions>();
  cmd.add_option("run_dir", o->run_dir, "run directory written by counterswarm train")->required();
  cmd.add_option("--checkpoint", o->checkpoint, "checkpoint file")
      ->default_str("RUN_DIR/checkpoints/latest.ckpt");
  cmd.add_option("--episodes", o->episodes, "episodes (env k of the batch plays episode k)");
  cmd.add_option("--seed", o->seed, "seed of the evaluation episodes")
      ->check(IntegerIn(0, INT64_MAX));
  cmd.callback([o] { RunEval(*o); });
});

}  // namespace
}  // namespace counterswarm::app

#else  // built without libtorch

#include "counterswarm/common/check.h"

namespace counterswarm::app {
namespace {
RegisterCommand train_command("", "train", "Train PPO on any env (needs libtorch)",
                              NeedsTorch("train/eval"));
RegisterCommand eval_command("", "eval", "Evaluate a train run (needs libtorch)",
                             NeedsTorch("train/eval"));
}  // namespace
}  // namespace counterswarm::app

#endif
