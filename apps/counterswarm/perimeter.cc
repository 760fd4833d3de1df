// `counterswarm perimeter train` and `counterswarm perimeter eval`: parameter-sharing PPO
// defenders for the N-vs-N perimeter arena (issue 3; docs/ppo.md).
//
//   counterswarm perimeter train --embedding attention --defenders 10 --attackers 10
//       --steps 400000 --seed 1 --out runs/perimeter-attention-s1 [--config F] [--set k=v]
//   counterswarm perimeter eval runs/perimeter-attention-s1 [--episodes 100 --seed 12345]
#include "command.h"

#if defined(COUNTERSWARM_HAVE_TORCH) && __has_include("counterswarm/rl/ppo/perimeter_ppo.h")

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "counterswarm/baselines/perimeter_baselines.h"
#include "counterswarm/common/check.h"
#include "counterswarm/common/config.h"
#include "counterswarm/env/perimeter/perimeter_replay.h"
#include "counterswarm/eval/perimeter_eval.h"
#include "counterswarm/io/atomic_file.h"
#include "counterswarm/rl/ppo/perimeter_ppo.h"
#include "out_dir.h"

namespace counterswarm::app {
namespace {

namespace fs = std::filesystem;
namespace ep = env::perimeter;
using rl::ppo::TrainConfig;

// ---------------------------------------------------------------- train

struct TrainOptions {
  ConfigOptions config;
  std::string embedding;
  int defenders = 0, attackers = 0;
  int64_t steps = 0;
  uint64_t seed = 0;
  int torch_threads = 0;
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
  TrainConfig c = base.empty() ? config::FromOverrides<TrainConfig>(o.config.overrides)
                               : config::FromFile<TrainConfig>(base, o.config.overrides);
  if (cmd.count("--embedding")) c.model.embedding.kind = o.embedding;
  if (cmd.count("--defenders")) c.env.num_defenders = o.defenders;
  if (cmd.count("--attackers")) c.env.num_attackers = o.attackers;
  if (cmd.count("--steps")) c.run.total_env_steps = o.steps;
  if (cmd.count("--seed")) c.run.seed = o.seed;
  if (cmd.count("--torch-threads")) c.run.torch_threads = o.torch_threads;
  c.Validate();
  if (!o.resume) PrepareOutDir(o.out, o.force, /*resume_hint=*/true);
  const auto t0 = std::chrono::steady_clock::now();
  const auto s = rl::ppo::Train(c, o.out, o.resume, CommandLine(), !o.quiet);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf(
      "perimeter train: %s %dv%d, %lld env steps, team reward %.1f (latest %lld env steps), "
      "win rate %.2f, %.1f s this session (%.1f s total) -> %s\n",
      c.model.embedding.kind.c_str(), c.env.num_defenders, c.env.num_attackers,
      static_cast<long long>(s.env_steps), s.final_team_reward,
      static_cast<long long>(c.run.metrics_window_env_steps), s.final_win_rate, wall,
      s.wall_seconds, o.out.c_str());
  const int64_t per_rollout = int64_t{c.ppo.num_envs} * c.ppo.rollout_steps;
  if (s.env_steps != c.run.total_env_steps) {
    std::printf("  (%lld requested; training runs whole rollouts of %lld env steps)\n",
                static_cast<long long>(c.run.total_env_steps),
                static_cast<long long>(per_rollout));
  }
  std::printf("next: counterswarm perimeter eval %s\n      counterswarm perimeter curves %s "
              "%s/curves\n",
              o.out.c_str(), o.out.c_str(), o.out.c_str());
}

void SetupTrain(CLI::App& cmd) {
  auto o = std::make_shared<TrainOptions>();
  AddConfigOptions(cmd, &o->config, "ppo.learning_rate=5e-4 --set env.observation.max_foes=8");
  const TrainConfig d;  // the defaults the flags fall back to (through the config)
  auto from_config = [](const auto& v) { return fmt::format("the config's ({})", v); };
  cmd.add_option("--embedding", o->embedding, "state embedding: concat, mean or attention "
                 "(model.embedding.kind)")
      ->check(CLI::IsMember({"concat", "mean", "attention"}))
      ->default_str(from_config(d.model.embedding.kind));
  cmd.add_option("--defenders", o->defenders, "number of defenders (env.num_defenders)")
      ->check(IntegerIn(1, 1'000'000))
      ->default_str(from_config(d.env.num_defenders));
  cmd.add_option("--attackers", o->attackers, "number of attackers (env.num_attackers)")
      ->check(IntegerIn(1, 1'000'000))
      ->default_str(from_config(d.env.num_attackers));
  cmd.add_option("--steps", o->steps,
                 "env steps to train for (run.total_env_steps; rounded up to whole rollouts "
                 "of ppo.num_envs x ppo.rollout_steps)")
      ->check(IntegerIn(1, int64_t{1} << 50))
      ->default_str(from_config(d.run.total_env_steps));
  cmd.add_option("--seed", o->seed, "seed (run.seed)")
      ->check(IntegerIn(0, INT64_MAX))
      ->default_str(from_config(d.run.seed));
  cmd.add_option("--torch-threads", o->torch_threads, "libtorch threads (run.torch_threads)")
      ->check(IntegerIn(1, 256))
      ->default_str(from_config(d.run.torch_threads));
  cmd.add_option("--out", o->out, "run directory (a non-empty one is refused unless --resume "
                 "or --force)")->required();
  cmd.add_flag("--resume", o->resume, "continue the run in --out from checkpoints/latest.ckpt");
  AddForceFlag(cmd, &o->force);
  cmd.add_flag("--quiet", o->quiet, "no progress line");
  cmd.callback([o, &cmd] { RunTrain(*o, cmd); });
}

RegisterCommand train_command("perimeter", "train",
                              "Train defenders with parameter-sharing PPO (set embeddings)",
                              SetupTrain);

// ---------------------------------------------------------------- eval

struct EvalOptions {
  std::string run_dir;
  std::string checkpoint;
  eval::EvalPlan plan;
  int replays = 1;
  bool no_baselines = false;
  bool quiet = false;
};

void RunEval(EvalOptions o) {
  auto& plan = o.plan;
  if (plan.radios.size() == 1 && plan.radios[0] == "none") plan.radios.clear();
  plan.baselines = !o.no_baselines;
  plan.Validate();  // every bad option fails here, before the checkpoint is read
  ThrowUnless(o.replays >= 0, "--replays must be >= 0, got {}", o.replays);
  const fs::path run(o.run_dir);
  fs::path ckpt = o.checkpoint;
  if (ckpt.empty()) {
    ThrowUnless(fs::exists(rl::LatestCheckpoint(run)) ||
                    fs::exists(run / "checkpoints" / "latest.pt"),
                "perimeter eval: no checkpoint at {} (train first, or pass --checkpoint FILE)",
                rl::LatestCheckpoint(run).string());
    ckpt = rl::FindLatestCheckpoint(run);
  }
  ThrowUnless(fs::exists(ckpt), "perimeter eval: no checkpoint at {} (train first, or pass "
              "--checkpoint FILE)", ckpt.string());
  const rl::ppo::Policy policy = rl::ppo::Policy::Load(ckpt);
  ThrowUnless(policy.env_name() == "perimeter",
              "perimeter eval: {} was trained on env '{}', not perimeter (use `counterswarm "
              "eval RUN_DIR`)", ckpt.string(), policy.env_name());
  const std::string kind = policy.embedding_kind();
  const auto base = config::FromTable<ep::PerimeterConfig>(policy.env_config(), ckpt.string());
  // A fresh policy object per scenario and mode (LearnedPolicy keeps per-size buffers).
  std::vector<std::shared_ptr<rl::ppo::LearnedPolicy>> keep;
  const auto rows = eval::RunPerimeterEval(
      base, plan, kind,
      [&](const std::string& mode) {
        keep.push_back(std::make_shared<rl::ppo::LearnedPolicy>(policy, mode == "sampled", plan.seed));
        return keep.back()->AsPolicy();
      },
      !o.quiet);

  // Replays of sample episodes (learned policy, trained size, each strategy).
  rl::ppo::LearnedPolicy learned(policy);
  std::vector<std::string> replay_files;
  for (int k = 0; k < o.replays; ++k) {
    for (const char* s : {"straight", "spread", "swerve"}) {
      ep::PerimeterConfig c = base;
      c.attackers.strategy = s;
      const fs::path f = run / "replays" / fmt::format("eval_{}_{}_{}v{}_ep{}.json", kind, s,
                                                       base.num_defenders, base.num_attackers, k);
      ep::RecordPerimeterReplay(c, plan.seed + k, learned.AsPolicy(), f);
      replay_files.push_back(f.string());
    }
  }

  nlohmann::json j;
  j["checkpoint"] = ckpt.string();
  j["embedding"] = kind;
  j["trained_defenders"] = base.num_defenders;
  j["trained_attackers"] = base.num_attackers;
  j["seed"] = plan.seed;
  j["max_set"] = plan.max_set;
  j["replays"] = replay_files;
  j["rows"] = eval::EvalJsonRows(rows);
  std::printf("\n%s", eval::EvalTable(rows).c_str());
  std::printf("mode: deterministic = the policy's mean action; sampled = actions drawn from the "
              "policy (seeded); win rates with 95%% Wilson intervals\n");
  io::AtomicWriteFile(run / "eval.csv", eval::EvalCsv(rows));
  io::AtomicWriteFile(run / "eval.json", j.dump(2) + "\n");
  std::printf("\nwrote %s, %s and %zu replays\n", (run / "eval.json").c_str(),
              (run / "eval.csv").c_str(), replay_files.size());
}

void SetupEval(CLI::App& cmd) {
  auto o = std::make_shared<EvalOptions>();
  auto& p = o->plan;
  cmd.add_option("run_dir", o->run_dir, "run directory written by perimeter train")->required();
  cmd.add_option("--checkpoint", o->checkpoint, "checkpoint file")
      ->default_str("RUN_DIR/checkpoints/latest.ckpt");
  cmd.add_option("--episodes", p.episodes, "episodes per scenario at <= 20 agents per side "
                 "(fewer for bigger swarms)");
  cmd.add_option("--seed", p.seed, "seed of the evaluation episodes")
      ->check(IntegerIn(0, INT64_MAX));
  AddListOption(cmd, "--sizes", &p.sizes,
                "other swarm sizes N (N v N) to evaluate, e.g. 5,20,50,100,1000 (1000 v 1000 "
                "adds about a minute)");
  cmd.add_option("--max-set", p.max_set, "k-nearest cap on each observed set for swarms with "
                 "more than this many (0 = never cap)");
  cmd.add_option("--replays", o->replays, "replays per attacker strategy to record");
  cmd.add_flag("--no-baselines", o->no_baselines, "skip the random/greedy/hungarian rows");
  AddListOption(cmd, "--radios", &p.radios,
                "radio models for teammate messages at the trained size (comms specs, e.g. "
                "full,disk:3,pister_hack; 'none' for no radio rows)");
  cmd.add_flag("!--no-sampled", p.sampled,
               "skip the rows of the sampled policy (actions drawn from the policy instead of "
               "its mean action)");
  cmd.add_flag("--quiet", o->quiet, "no progress line");
  cmd.callback([o] { RunEval(*o); });
}

RegisterCommand eval_command("perimeter", "eval",
                             "Evaluate trained defenders (strategies, swarm sizes, baselines)",
                             SetupEval);

}  // namespace
}  // namespace counterswarm::app

#else  // built without libtorch: the verbs exist and say why they cannot run

#include "counterswarm/common/check.h"

namespace counterswarm::app {
namespace {
RegisterCommand train_command("perimeter", "train", "Train defenders (needs libtorch)",
                              NeedsTorch("perimeter train/eval"));
RegisterCommand eval_command("perimeter", "eval", "Evaluate defenders (needs libtorch)",
                             NeedsTorch("perimeter train/eval"));
}  // namespace
}  // namespace counterswarm::app

#endif
