// `counterswarm dogfight train | eval | play`: the 1-vs-1 dogfight league (rl/league/,
// docs/dogfight.md): SAC generations in competitive self-play, the round-robin tournament
// of a finished league, and single matches with replays.
#include "command.h"

#if defined(COUNTERSWARM_HAVE_TORCH) && __has_include("counterswarm/rl/league/league.h")

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include <fmt/format.h>

#include "counterswarm/common/check.h"
#include "counterswarm/common/config.h"
#include "counterswarm/env/dogfight/dogfight_env.h"
#include "counterswarm/io/atomic_file.h"
#include "counterswarm/rl/league/league.h"
#include "counterswarm/rl/league/match_replay.h"
#include "counterswarm/rl/league/player.h"
#include "counterswarm/rl/league/tournament.h"
#include "out_dir.h"

namespace counterswarm::app {
namespace {

namespace fs = std::filesystem;
using rl::league::LeagueConfig;

struct TrainCli {
  ConfigOptions config;
  std::string out;
  int64_t seed = 0;
  bool resume = false, force = false, quiet = false;
};

LeagueConfig LoadLeagueConfig(const TrainCli& o, CLI::App& cmd) {
  // Precedence: defaults < --config (or the run's own config.toml on --resume) < --set < flags.
  const std::string base = TrainConfigBase(o.config, o.out, o.resume);
  toml::table t = base.empty() ? toml::table{} : config::ParseTomlFile(base);
  for (const auto& s : o.config.overrides) config::ApplyOverride(&t, s);
  if (cmd.count("--seed")) config::ApplyOverride(&t, fmt::format("seed={}", o.seed));
  return config::FromTable<LeagueConfig>(t, base.empty() ? "--set" : base);
}

void RunTrainCommand(const TrainCli& o, CLI::App& cmd) {
  ThrowUnless(!(o.resume && o.force), "give --resume (continue the league in --out) or --force "
              "(replace it), not both");
  const LeagueConfig c = LoadLeagueConfig(o, cmd);
  if (!o.resume) PrepareOutDir(o.out, o.force, /*resume_hint=*/true);
  const auto s = rl::league::RunLeague(c, o.out, o.resume, CommandLine(), !o.quiet);
  std::printf("dogfight train: %d generation(s) of %lld env steps, pool %s, %.1f s -> %s\n"
              "next: counterswarm dogfight eval %s\n",
              s.generations_done, static_cast<long long>(c.league.steps_per_generation),
              fmt::format("{}", fmt::join(s.pool, ", ")).c_str(), s.wall_seconds, o.out.c_str(),
              o.out.c_str());
}

// The league config of a run directory (its config.toml).
LeagueConfig RunConfig(const fs::path& run) {
  const fs::path file = run / "config.toml";
  ThrowUnless(fs::exists(file), "{}: not a dogfight run directory (no config.toml)", run.string());
  return config::FromFile<LeagueConfig>(file);
}

struct EvalCli {
  std::string run;
  int episodes = 40;
  int64_t seed = 1;
  int generation = 0;
  bool scripted = true;
  bool sampled = false;
};

void RunEvalCommand(const EvalCli& o) {
  const fs::path run(o.run);
  const LeagueConfig c = RunConfig(run);
  const auto pool = rl::league::ReadPool(run);
  ThrowUnless(!pool.empty(), "{}: the league has no finished generation yet", run.string());
  const env::EnvSpec spec = env::dogfight::MakeEnvSpec(c.env);
  int od = 0;
  for (const auto& f : spec.obs) od += static_cast<int>(f.size());
  std::vector<std::unique_ptr<rl::league::Player>> owned;
  owned.push_back(rl::league::MakeRandomPlayer());
  if (o.scripted) owned.push_back(rl::league::MakeScriptedPlayer(c.env));
  const int first_gen = static_cast<int>(owned.size());
  int last_generation = 1;
  for (const auto& p : pool) {
    // Deterministic (tanh μ) actions: the tournament measures each policy, not its noise;
    // --sampled plays them as training's opponents do.
    owned.push_back(
        rl::league::LoadActorPlayer(run / p.policy, od, spec.action.dim, !o.sampled, p.name));
    last_generation = std::max(last_generation, p.generation);
  }
  std::vector<rl::league::Player*> players;
  for (auto& p : owned) players.push_back(p.get());
  // Generation n's "past": the random actor and every trainee of generations < n.
  std::vector<std::vector<int>> past(players.size());
  for (size_t i = first_gen; i < players.size(); ++i) {
    past[i].push_back(0);
    for (size_t j = first_gen; j < players.size(); ++j) {
      if (pool[j - first_gen].generation < pool[i - first_gen].generation) past[i].push_back(j);
    }
  }
  rl::league::TournamentOptions t;
  t.episodes_per_pair = o.episodes;
  t.seed = static_cast<uint64_t>(o.seed);
  t.generation = o.generation > 0 ? o.generation : last_generation;
  std::printf("dogfight eval: %zu players, %d episodes per ordered pair, arena of generation %d, "
              "%s actions\n",
              players.size(), t.episodes_per_pair, t.generation,
              o.sampled ? "sampled" : "deterministic");
  const auto r = rl::league::RunTournament(players, past, c.env, t);
  std::printf("\n%-10s %8s %17s %8s %14s %6s %13s %10s\n", "player", "elo", "elo 95%", "score",
              "vs past (thesis)", "kills", "from behind", "evasive m");
  const std::string players_csv = r.PlayersCsv();
  for (size_t i = 0; i < players.size(); ++i) {
    std::printf("%-10s %8.0f %8.0f..%-8.0f %8.3f %14s %6lld %13s %10s\n", r.players[i].c_str(), r.elo[i],
                r.elo_low[i], r.elo_high[i], r.score[i],
                std::isnan(r.vs_past_win_rate[i]) ? "-"
                                                  : fmt::format("{:.3f}", r.vs_past_win_rate[i]).c_str(),
                static_cast<long long>(r.kills[i]),
                std::isnan(r.kills_from_behind[i]) ? "-"
                                                   : fmt::format("{:.2f}", r.kills_from_behind[i]).c_str(),
                std::isnan(r.evasive_range_m[i]) ? "-"
                                                 : fmt::format("{:.1f}", r.evasive_range_m[i]).c_str());
  }
  // The succession: each generation against its predecessor, and the thesis's number, in
  // the generation's own arena (the one it was trained in).
  std::vector<int> generation(players.size(), 0);
  for (size_t i = first_gen; i < players.size(); ++i) generation[i] = pool[i - first_gen].generation;
  const auto succession = rl::league::RunSuccession(players, generation, past, c.env, t);
  if (!succession.rows.empty()) {
    std::printf("\nsuccession, each generation in its own arena (%d episodes per seat):\n",
                t.episodes_per_pair);
    std::printf("%-10s %-12s %6s %8s %18s %18s\n", "player", "predecessor", "arena", "score",
                "vs predecessor", "vs past (thesis)");
    for (const auto& w : succession.rows) {
      std::printf("%-10s %-12s %6d %8.3f %18.3f %18.3f\n", w.player.c_str(), w.predecessor.c_str(),
                  w.generation, w.score, w.vs_predecessor_win_rate, w.vs_past_win_rate);
    }
  }
  const std::string folder = o.sampled ? "eval_sampled" : "eval";
  const fs::path dir = run / folder;
  fs::create_directories(dir);
  nlohmann::json json = r.ToJson();
  json["succession"] = succession.ToJson();
  io::AtomicWriteFile(dir / "tournament.json", json.dump(2) + "\n");
  io::AtomicWriteFile(dir / "pairs.csv", r.PairsCsv());
  io::AtomicWriteFile(dir / "players.csv", players_csv);
  io::AtomicWriteFile(dir / "succession.csv", succession.Csv());
  std::printf("\nwrote %s/%s/{tournament.json,pairs.csv,players.csv,succession.csv}\n",
              run.c_str(), folder.c_str());
}

struct PlayCli {
  std::string a, b, run, out = "runs/dogfight-play";
  int episodes = 2;
  int64_t seed = 1;
  int generation = 0;
  bool force = false;
};

std::unique_ptr<rl::league::Player> PlayerFor(const std::string& spec, const PlayCli& o,
                                              const LeagueConfig& c, int od, int ad) {
  if (spec == "random") return rl::league::MakeRandomPlayer();
  if (spec == "scripted") return rl::league::MakeScriptedPlayer(c.env);
  fs::path file(spec);
  if (!o.run.empty() && !fs::exists(file)) {
    for (const auto& p : rl::league::ReadPool(o.run)) {
      if (p.name == spec) file = fs::path(o.run) / p.policy;
    }
  }
  ThrowUnless(fs::exists(file),
              "player '{}': not random, scripted, a generation of --run ({}) or a policy file",
              spec, o.run.empty() ? "none given" : o.run);
  return rl::league::LoadActorPlayer(file, od, ad, true, fs::path(spec).stem().string());
}

void RunPlayCommand(const PlayCli& o) {
  ThrowUnless(o.episodes >= 1 && o.episodes <= 10000, "--episodes must be in [1, 10000], got {}",
              o.episodes);
  const LeagueConfig c = o.run.empty() ? LeagueConfig{} : RunConfig(o.run);
  const env::EnvSpec spec = env::dogfight::MakeEnvSpec(c.env);
  int od = 0;
  for (const auto& f : spec.obs) od += static_cast<int>(f.size());
  auto a = PlayerFor(o.a, o, c, od, spec.action.dim);
  auto b = PlayerFor(o.b, o, c, od, spec.action.dim);
  env::dogfight::DogfightConfig ec = c.env;
  if (o.generation > 0) ec.generation = o.generation;
  PrepareOutDir(o.out, o.force);
  fs::create_directories(fs::path(o.out) / "replays");
  std::printf("dogfight play: %s (trainee) vs %s (trainer), %d episode(s)\n", a->name().c_str(),
              b->name().c_str(), o.episodes);
  int wins = 0;
  for (int k = 0; k < o.episodes; ++k) {
    const fs::path path = fs::path(o.out) / "replays" / fmt::format("episode_{:04d}.json", k);
    const auto outcome = rl::league::WriteMatchReplay(*a, *b, ec, HashCombine(o.seed, k),
                                                      k % 2 == 1, path);
    wins += outcome["winner"] == "trainee";
    std::printf("  episode %d: %s wins (%s, %d ticks) -> %s\n", k,
                outcome["winner"] == "trainee" ? a->name().c_str() : b->name().c_str(),
                outcome["case_name"].get<std::string>().c_str(), outcome["ticks"].get<int>(),
                path.c_str());
  }
  std::printf("%s won %d of %d (training rules: time-outs and separations go to the trainer)\n",
              a->name().c_str(), wins, o.episodes);
}

RegisterCommand train_command("dogfight", "train",
                              "Train the 1-vs-1 dogfight league (SAC, competitive self-play)",
                              [](CLI::App& cmd) {
  auto o = std::make_shared<TrainCli>();
  AddConfigOptions(cmd, &o->config, "league.generations=3 --set sac.num_envs=4");
  cmd.add_option("--seed", o->seed, "seed (seed)")
      ->check(IntegerIn(0, INT64_MAX))
      ->default_str("the config's (1)");
  cmd.add_option("--out", o->out, "run directory (a non-empty one is refused unless --resume "
                 "or --force)")->required();
  cmd.add_flag("--resume", o->resume, "continue the league in --out (finished generations are "
               "kept, the current one resumes from its latest checkpoint)");
  AddForceFlag(cmd, &o->force);
  cmd.add_flag("--quiet", o->quiet, "no progress line");
  cmd.footer("Example: counterswarm dogfight train --config configs/dogfight-quick.toml "
             "--out runs/dogfight-quick");
  cmd.callback([o, &cmd] { RunTrainCommand(*o, cmd); });
});

RegisterCommand eval_command("dogfight", "eval",
                             "Round-robin tournament of a dogfight league (Elo, win matrix)",
                             [](CLI::App& cmd) {
  auto o = std::make_shared<EvalCli>();
  cmd.add_option("run", o->run, "league run directory")->required()->check(CLI::ExistingDirectory);
  cmd.add_option("--episodes", o->episodes, "episodes per ordered pair (even: half with the "
                 "spawn sides swapped)")->check(IntegerIn(2, 100000));
  cmd.add_option("--seed", o->seed, "tournament seed")->check(IntegerIn(0, INT64_MAX));
  cmd.add_option("--generation", o->generation, "arena of this generation's table row")
      ->check(IntegerIn(1, 1000))
      ->default_str("the last trained generation");
  cmd.add_flag("!--no-scripted", o->scripted, "leave the scripted pilot out");
  cmd.add_flag("--sampled", o->sampled, "generations sample their actions, as the opponents of "
               "training do (default: tanh of the mean); writes RUN/eval_sampled/");
  cmd.callback([o] { RunEvalCommand(*o); });
});

RegisterCommand play_command("dogfight", "play", "Pit two dogfight policies and write replays",
                             [](CLI::App& cmd) {
  auto o = std::make_shared<PlayCli>();
  cmd.add_option("a", o->a, "trainee: random, scripted, a generation name of --run (g3) or a "
                 "policy.ckpt")->required();
  cmd.add_option("b", o->b, "trainer: the same choices")->required();
  cmd.add_option("--run", o->run, "league run directory (its arena config and generations)")
      ->check(CLI::ExistingDirectory);
  cmd.add_option("--episodes", o->episodes, "episodes (odd ones with swapped spawn sides)")
      ->check(IntegerIn(1, 10000));
  cmd.add_option("--seed", o->seed, "seed")->check(IntegerIn(0, INT64_MAX));
  cmd.add_option("--generation", o->generation, "arena of this generation's table row")
      ->check(IntegerIn(1, 1000))
      ->default_str("the config's env.generation (1)");
  cmd.add_option("--out", o->out, "run directory for replays/");
  AddForceFlag(cmd, &o->force);
  cmd.callback([o] { RunPlayCommand(*o); });
});

}  // namespace
}  // namespace counterswarm::app

#else  // built without libtorch: the verbs exist and say why they cannot run

#include "counterswarm/common/check.h"

namespace counterswarm::app {
namespace {
RegisterCommand train_command("dogfight", "train", "Train the dogfight league (needs rl/)",
                              NeedsTorch("dogfight train/eval/play"));
RegisterCommand eval_command("dogfight", "eval", "Dogfight tournament (needs rl/)",
                             NeedsTorch("dogfight train/eval/play"));
RegisterCommand play_command("dogfight", "play", "Dogfight match (needs rl/)",
                             NeedsTorch("dogfight train/eval/play"));
}  // namespace
}  // namespace counterswarm::app

#endif
