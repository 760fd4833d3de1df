// `counterswarm perimeter baselines`: scripted defenders (random, greedy, Hungarian) in the
// perimeter arena over seeded episodes; prints win rate, team reward, interdictions and
// episode length per baseline, and optionally writes one sample replay per baseline.
#include <chrono>
#include <cstdio>
#include <filesystem>

#include "command.h"
#include "counterswarm/baselines/perimeter_baselines.h"
#include "counterswarm/common/config.h"
#include "counterswarm/env/perimeter/perimeter_replay.h"
#include "env_config.h"

namespace counterswarm::app {
namespace {

struct BaselinesOptions {
  ConfigOptions config;
  int defenders = -1;  // -1 = from the config (any other value is validated by the config)
  int attackers = -1;
  int episodes = 1000;
  uint64_t seed = 1;
  std::string strategy;
  std::vector<std::string> baselines = {"random", "greedy", "hungarian"};
  std::string replay_dir;
};

// The env of --config / --set in the layout every perimeter verb reads ([env], env.KEY).
env::perimeter::PerimeterConfig LoadEnv(const BaselinesOptions& o) {
  using env::perimeter::PerimeterConfig;
  std::vector<std::string> flags;
  if (o.defenders != -1) flags.push_back("env.num_defenders=" + std::to_string(o.defenders));
  if (o.attackers != -1) flags.push_back("env.num_attackers=" + std::to_string(o.attackers));
  if (!o.strategy.empty()) flags.push_back("env.attackers.strategy=\"" + o.strategy + "\"");
  std::vector<std::string> keys;
  for (const auto& [key, node] : config::ToTable(PerimeterConfig{})) keys.emplace_back(key.str());
  const EnvTable env_table = ReadEnvTable(o.config, flags, "perimeter", keys);
  PerimeterConfig cfg;
  config::Reader reader(env_table.table, env_table.source, "env.");
  cfg.Visit(reader);
  reader.Finish();
  cfg.Validate();
  return cfg;
}

void RunBaselines(const BaselinesOptions& o) {
  using namespace counterswarm::env::perimeter;
  const PerimeterConfig cfg = LoadEnv(o);
  ThrowUnless(o.episodes >= 1, "--episodes must be >= 1, got {}", o.episodes);
  for (const auto& b : o.baselines) baselines::MakeBaselinePolicy(b);  // validates names
  std::printf("perimeter baselines: %d v %d, strategy %s, %d episodes, seed %llu\n",
              cfg.num_defenders, cfg.num_attackers, cfg.attackers.strategy.c_str(), o.episodes,
              static_cast<unsigned long long>(o.seed));
  std::printf("%-10s %9s %9s %12s %9s %14s %9s %8s\n", "baseline", "win_rate", "loss_rate",
              "team_reward", "(std)", "interdictions", "length", "wall_s");
  for (const auto& b : o.baselines) {
    const auto t0 = std::chrono::steady_clock::now();
    const baselines::EvalResult r =
        baselines::EvaluatePolicy(cfg, o.episodes, o.seed, baselines::MakeBaselinePolicy(b, o.seed));
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("%-10s %9.3f %9.3f %12.1f %9.1f %14.2f %9.1f %8.2f\n", b.c_str(), r.win_rate,
                r.loss_rate, r.mean_team_reward, r.std_team_reward, r.mean_interdictions,
                r.mean_length, wall);
    std::fflush(stdout);
    if (!o.replay_dir.empty()) {
      std::filesystem::create_directories(o.replay_dir);
      const auto path = std::filesystem::path(o.replay_dir) / ("perimeter-" + b + ".json");
      const env::EpisodeStats s =
          RecordPerimeterReplay(cfg, o.seed, baselines::MakeBaselinePolicy(b, o.seed), path);
      std::printf("  replay %s (%s, %d ticks)\n", path.string().c_str(),
                  s.win ? "win" : (s.loss ? "loss" : "truncated"), s.length);
    }
  }
}

RegisterCommand reg("perimeter", "baselines",
                    "Scripted defenders (random, greedy, hungarian) over seeded episodes",
                    [](CLI::App& cmd) {
  auto o = std::make_shared<BaselinesOptions>();
  AddConfigOptions(cmd, &o->config, "env.attackers.strategy=swerve");
  const env::perimeter::PerimeterConfig defaults;
  cmd.add_option("--defenders", o->defenders, "defenders (env.num_defenders)")
      ->default_str(fmt::format("the config's ({})", defaults.num_defenders));
  cmd.add_option("--attackers", o->attackers, "attackers (env.num_attackers)")
      ->default_str(fmt::format("the config's ({})", defaults.num_attackers));
  cmd.add_option("--episodes", o->episodes, "seeded episodes per baseline");
  cmd.add_option("--seed", o->seed, "episode k resets from Rng(seed, k)")
      ->check(IntegerIn(0, INT64_MAX));
  cmd.add_option("--strategy", o->strategy,
                 "attacker strategy: straight | spread | swerve (env.attackers.strategy)")
      ->default_str(fmt::format("the config's ({})", defaults.attackers.strategy));
  AddListOption(cmd, "--baselines", &o->baselines, "baselines: random, greedy, hungarian");
  cmd.add_option("--replay", o->replay_dir, "write one sample replay per baseline into DIR")
      ->default_str("none");
  cmd.callback([o] { RunBaselines(*o); });
});

}  // namespace
}  // namespace counterswarm::app
