// `counterswarm perimeter train` and `counterswarm perimeter eval`: parameter-sharing PPO
// defenders for the N-vs-N perimeter arena (issue 3; docs/ppo.md).
//
//   counterswarm perimeter train --embedding attention --defenders 10 --attackers 10
//       --steps 400000 --seed 1 --out runs/perimeter-attention-s1 [--config F] [--set k=v]
//   counterswarm perimeter eval runs/perimeter-attention-s1 [--episodes 100 --seed 12345]
#include "command.h"

#if defined(COUNTERSWARM_HAVE_TORCH) && __has_include("counterswarm/rl/ppo/perimeter_ppo.h")

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "counterswarm/baselines/perimeter_baselines.h"
#include "counterswarm/common/check.h"
#include "counterswarm/common/config.h"
#include "counterswarm/common/progress.h"
#include "counterswarm/comms/radio_config.h"
#include "counterswarm/env/perimeter/perimeter_replay.h"
#include "counterswarm/io/atomic_file.h"
#include "counterswarm/io/metrics_csv.h"
#include "counterswarm/io/svg_plot.h"
#include "counterswarm/rl/ppo/perimeter_ppo.h"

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
  bool quiet = false;
};

void RunTrain(const TrainOptions& o, CLI::App& cmd) {
  // Precedence: defaults < --config (or the run's own config.toml on --resume) < --set < flags.
  std::string base = o.config.config_file;
  if (base.empty() && o.resume && fs::exists(fs::path(o.out) / "config.toml")) {
    base = (fs::path(o.out) / "config.toml").string();
  }
  TrainConfig c = base.empty() ? config::FromOverrides<TrainConfig>(o.config.overrides)
                               : config::FromFile<TrainConfig>(base, o.config.overrides);
  if (cmd.count("--embedding")) c.model.embedding.kind = o.embedding;
  if (cmd.count("--defenders")) c.env.num_defenders = o.defenders;
  if (cmd.count("--attackers")) c.env.num_attackers = o.attackers;
  if (cmd.count("--steps")) c.run.total_env_steps = o.steps;
  if (cmd.count("--seed")) c.run.seed = o.seed;
  if (cmd.count("--torch-threads")) c.run.torch_threads = o.torch_threads;
  c.Validate();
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
}

void SetupTrain(CLI::App& cmd) {
  auto o = std::make_shared<TrainOptions>();
  AddConfigOptions(cmd, &o->config);
  cmd.add_option("--embedding", o->embedding, "state embedding: concat, mean or attention")
      ->check(CLI::IsMember({"concat", "mean", "attention"}));
  cmd.add_option("--defenders", o->defenders, "number of defenders (env.num_defenders)");
  cmd.add_option("--attackers", o->attackers, "number of attackers (env.num_attackers)");
  cmd.add_option("--steps", o->steps, "env steps to train for (run.total_env_steps)");
  cmd.add_option("--seed", o->seed, "seed (run.seed)");
  cmd.add_option("--torch-threads", o->torch_threads, "libtorch threads (run.torch_threads)");
  cmd.add_option("--out", o->out, "run directory")->required();
  cmd.add_flag("--resume", o->resume, "continue the run in --out from checkpoints/latest.pt");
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
  int episodes = 100;
  uint64_t seed = 12345;
  std::vector<int> sizes = {5, 20, 50, 100, 1000};
  int max_set = 32;
  int replays = 1;
  bool no_baselines = false;
  bool sampled = true;
  // Radio models (comms spec strings, e.g. "full", "disk:3", "pister_hack") under which the
  // trained size is also evaluated: the teammate set M then holds only the teammates heard
  // this tick (env.observation.radio_mates = true; issue 4). Empty: no radio rows.
  std::vector<std::string> radios = {"full", "disk:3", "disk:10", "friis_lower", "pister_hack"};
};

struct EvalRow {
  std::string policy, scenario, strategy;
  int defenders = 0, attackers = 0;
  baselines::EvalResult r;
  double seconds = 0;
  std::string note;  // e.g. why a row was refused
};

// Limits set sizes for big swarms so one defender's observation stays bounded (k nearest).
ep::PerimeterConfig SizedConfig(const ep::PerimeterConfig& base, int d, int a, int max_set) {
  ep::PerimeterConfig c = base;
  c.num_defenders = d;
  c.num_attackers = a;
  if (max_set > 0 && (d - 1 > max_set || a > max_set)) {
    if (c.observation.max_mates == 0) c.observation.max_mates = std::min(d - 1, max_set);
    if (c.observation.max_foes == 0) c.observation.max_foes = std::min(a, max_set);
  }
  return c;
}

void RunEval(EvalOptions o) {
  if (o.radios.size() == 1 && o.radios[0] == "none") o.radios.clear();
  const fs::path run(o.run_dir);
  const fs::path ckpt = o.checkpoint.empty() ? run / "checkpoints" / "latest.pt"
                                             : fs::path(o.checkpoint);
  ThrowUnless(fs::exists(ckpt), "perimeter eval: no checkpoint at {} (train first, or pass "
              "--checkpoint FILE)", ckpt.string());
  ThrowUnless(o.episodes >= 1, "--episodes must be >= 1, got {}", o.episodes);
  auto [model, train_config] = rl::ppo::LoadPolicyCheckpoint(ckpt);
  const std::string kind = model->embedding_kind();
  rl::ppo::LearnedPolicy learned(model);
  rl::ppo::LearnedPolicy sampled(model, /*stochastic=*/true, o.seed);
  const auto& base = train_config.env;
  const int d0 = base.num_defenders, a0 = base.num_attackers;

  // Scenarios: the trained size against every attacker strategy, then other swarm sizes
  // (straight attackers), equal and unequal.
  struct Scenario {
    std::string name, strategy;
    int d, a;
    std::string radio;  // comms spec; empty = the trained config's teammate sensing
  };
  std::vector<Scenario> scenarios;
  for (const char* s : {"straight", "spread", "swerve"}) {
    scenarios.push_back({"trained size", s, d0, a0, ""});
  }
  for (int n : o.sizes) {
    if (n == d0 && n == a0) continue;
    scenarios.push_back({"swarm size", "straight", n, n, ""});
  }
  scenarios.push_back({"unequal", "straight", d0, std::max(1, a0 / 2), ""});
  scenarios.push_back({"unequal", "straight", d0, 2 * a0, ""});
  scenarios.push_back({"unequal", "straight", 2 * d0, a0, ""});
  for (const auto& spec : o.radios) {
    comms::ParseRadioSpec(spec);  // bad specs fail here, before any episode runs
    scenarios.push_back({"radio " + spec, "straight", d0, a0, spec});
  }

  std::vector<EvalRow> rows;
  Progress progress("perimeter eval", static_cast<int64_t>(scenarios.size()), "scenarios");
  int done = 0;
  for (const auto& sc : scenarios) {
    ep::PerimeterConfig c = SizedConfig(base, sc.d, sc.a, o.max_set);
    c.attackers.strategy = sc.strategy;
    if (!sc.radio.empty()) {
      c.radio = comms::ParseRadioSpec(sc.radio, c.radio);
      c.observation.radio_mates = true;
    }
    const int biggest = std::max(sc.d, sc.a);
    // Fewer episodes for huge swarms (each episode costs ~N² without limits).
    const int episodes = biggest > 100 ? std::max(3, o.episodes / 20)
                         : biggest > 20 ? std::max(10, o.episodes / 4) : o.episodes;
    auto run_one = [&](const std::string& name, const ep::PerimeterPolicy& policy) {
      EvalRow row{name, sc.name, sc.strategy, sc.d, sc.a, {}, 0, ""};
      const auto t0 = std::chrono::steady_clock::now();
      try {
        row.r = baselines::EvaluatePolicy(c, episodes, o.seed, policy);
      } catch (const Error& e) {
        row.note = e.what();
        row.r.episodes = 0;
      }
      row.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      rows.push_back(row);
    };
    run_one(kind, learned.AsPolicy());
    if (o.sampled) run_one(kind + "-sampled", sampled.AsPolicy());
    // Baselines see the whole arena (no teammate radio), so radio rows leave them out.
    if (!o.no_baselines && sc.radio.empty()) {
      for (const auto& b : baselines::BaselineNames()) {
        // The Hungarian baseline is O(N³) per tick: skip it for huge swarms.
        if (b == "hungarian" && biggest > 200) continue;
        run_one(b, baselines::MakeBaselinePolicy(b, o.seed));
      }
    }
    progress.Update(++done);
  }
  progress.Finish();

  // Replays of sample episodes (learned policy, trained size, each strategy).
  std::vector<std::string> replay_files;
  for (int k = 0; k < o.replays; ++k) {
    for (const char* s : {"straight", "spread", "swerve"}) {
      ep::PerimeterConfig c = base;
      c.attackers.strategy = s;
      const fs::path f = run / "replays" / fmt::format("eval_{}_{}_{}v{}_ep{}.json", kind, s, d0,
                                                       a0, k);
      ep::RecordPerimeterReplay(c, o.seed + k, learned.AsPolicy(), f);
      replay_files.push_back(f.string());
    }
  }

  // Table, eval.csv, eval.json.
  std::ostringstream csv;
  csv << "policy,scenario,strategy,defenders,attackers,episodes,win_rate,loss_rate,"
         "mean_team_reward,std_team_reward,mean_interdictions,mean_length,seconds,note\n";
  nlohmann::json j;
  j["checkpoint"] = ckpt.string();
  j["embedding"] = kind;
  j["trained_defenders"] = d0;
  j["trained_attackers"] = a0;
  j["seed"] = o.seed;
  j["max_set"] = o.max_set;
  j["replays"] = replay_files;
  j["rows"] = nlohmann::json::array();
  std::printf("\n%-10s %-13s %-9s %9s %5s %7s %7s %10s %8s %7s\n", "policy", "scenario",
              "attackers", "D v A", "eps", "win", "loss", "team_rew", "interd", "len");
  for (const auto& r : rows) {
    const std::string note = r.note;
    std::string quoted = note;
    for (auto& ch : quoted) {
      if (ch == '"' || ch == '\n') ch = '\'';
    }
    csv << fmt::format("{},{},{},{},{},{},{:.4f},{:.4f},{:.2f},{:.2f},{:.3f},{:.1f},{:.2f},\"{}\"\n",
                       r.policy, r.scenario, r.strategy, r.defenders, r.attackers, r.r.episodes,
                       r.r.win_rate, r.r.loss_rate, r.r.mean_team_reward, r.r.std_team_reward,
                       r.r.mean_interdictions, r.r.mean_length, r.seconds, quoted);
    j["rows"].push_back({{"policy", r.policy},
                         {"scenario", r.scenario},
                         {"strategy", r.strategy},
                         {"defenders", r.defenders},
                         {"attackers", r.attackers},
                         {"episodes", r.r.episodes},
                         {"win_rate", r.r.win_rate},
                         {"loss_rate", r.r.loss_rate},
                         {"mean_team_reward", r.r.mean_team_reward},
                         {"std_team_reward", r.r.std_team_reward},
                         {"mean_interdictions", r.r.mean_interdictions},
                         {"mean_length", r.r.mean_length},
                         {"seconds", r.seconds},
                         {"note", note}});
    const std::string size = fmt::format("{}v{}", r.defenders, r.attackers);
    if (!note.empty()) {
      std::printf("%-10s %-13s %-9s %9s  refused: %s\n", r.policy.c_str(), r.scenario.c_str(),
                  r.strategy.c_str(), size.c_str(), note.substr(0, 90).c_str());
    } else {
      std::printf("%-10s %-13s %-9s %9s %5d %7.2f %7.2f %10.1f %8.2f %7.1f\n", r.policy.c_str(),
                  r.scenario.c_str(), r.strategy.c_str(), size.c_str(), r.r.episodes,
                  r.r.win_rate, r.r.loss_rate, r.r.mean_team_reward, r.r.mean_interdictions,
                  r.r.mean_length);
    }
  }
  io::AtomicWriteFile(run / "eval.csv", csv.str());
  io::AtomicWriteFile(run / "eval.json", j.dump(2) + "\n");
  std::printf("\nwrote %s, %s and %zu replays\n", (run / "eval.json").c_str(),
              (run / "eval.csv").c_str(), replay_files.size());
}

void SetupEval(CLI::App& cmd) {
  auto o = std::make_shared<EvalOptions>();
  cmd.add_option("run_dir", o->run_dir, "run directory written by perimeter train")->required();
  cmd.add_option("--checkpoint", o->checkpoint, "checkpoint file (default RUN_DIR/checkpoints/latest.pt)");
  cmd.add_option("--episodes", o->episodes, "episodes per scenario at <= 20 agents per side "
                 "(fewer for bigger swarms)");
  cmd.add_option("--seed", o->seed, "seed of the evaluation episodes");
  cmd.add_option("--sizes", o->sizes, "other swarm sizes N (N v N) to evaluate")->delimiter(',');
  cmd.add_option("--max-set", o->max_set, "k-nearest cap on each observed set for swarms with "
                 "more than this many (0 = never cap)");
  cmd.add_option("--replays", o->replays, "replays per attacker strategy to record");
  cmd.add_flag("--no-baselines", o->no_baselines, "skip the random/greedy/hungarian rows");
  cmd.add_option("--radios", o->radios,
                 "radio models for teammate messages at the trained size (comms specs, e.g. "
                 "full,disk:3,pister_hack; 'none' for no radio rows)")
      ->delimiter(',');
  cmd.add_flag("!--no-sampled", o->sampled,
               "skip the <embedding>-sampled rows (actions sampled from the policy instead of "
               "its mean)");
  cmd.callback([o] { RunEval(*o); });
}

RegisterCommand eval_command("perimeter", "eval",
                             "Evaluate trained defenders (strategies, swarm sizes, baselines)",
                             SetupEval);

// ---------------------------------------------------------------- curves

struct CurvesOptions {
  std::string runs_dir, out_dir, title = "Perimeter defense: mean episodic team reward";
};

void RunCurves(const CurvesOptions& o) {
  const fs::path runs(o.runs_dir), out(o.out_dir);
  ThrowUnless(fs::is_directory(runs), "perimeter curves: {} is not a directory", o.runs_dir);
  std::vector<fs::path> dirs;
  for (const auto& entry : fs::directory_iterator(runs)) {
    if (entry.is_directory() && fs::exists(entry.path() / "metrics.csv") &&
        fs::exists(entry.path() / "config.toml")) {
      dirs.push_back(entry.path());
    }
  }
  std::sort(dirs.begin(), dirs.end());
  ThrowUnless(!dirs.empty(), "perimeter curves: no run directories (with metrics.csv and "
              "config.toml) under {}", o.runs_dir);
  std::ostringstream csv;
  csv << "run,embedding,seed,defenders,attackers,env_steps,final_team_reward,"
         "last10pct_team_reward,best_team_reward,final_win_rate,final_interdictions,wall_s,"
         "time\n";
  std::vector<io::PlotSeries> series;
  struct Group {
    std::vector<std::vector<double>> x, y;
    std::vector<double> finals;
  };
  std::map<std::string, Group> groups;
  for (const auto& d : dirs) {
    const auto c = config::FromFile<TrainConfig>(d / "config.toml");
    const auto t = io::ReadMetricsCsv(d / "metrics.csv");
    if (t.rows.empty()) continue;
    const size_t cs = t.Column("env_steps"), cr = t.Column("team_reward"),
                 cw = t.Column("win_rate"), ci = t.Column("interdictions"),
                 cwall = t.Column("wall_s");
    io::PlotSeries sr{d.filename().string(), {}, {}};
    double best = -1e300, tail = 0;
    int tail_n = 0;
    const double last_steps = t.rows.back()[cs];
    for (const auto& r : t.rows) {
      sr.x.push_back(r[cs]);
      sr.y.push_back(r[cr]);
      if (std::isfinite(r[cr])) best = std::max(best, r[cr]);
      if (r[cs] >= 0.9 * last_steps && std::isfinite(r[cr])) {
        tail += r[cr];
        ++tail_n;
      }
    }
    const auto& last = t.rows.back();
    std::string timing;
    const fs::path time_file = runs / (d.filename().string() + ".time");
    if (fs::exists(time_file)) {
      timing = io::ReadFile(time_file);
      while (!timing.empty() && (timing.back() == '\n' || timing.back() == '\r')) timing.pop_back();
      for (auto& ch : timing) {
        if (ch == '\n' || ch == '"') ch = ';';
      }
    }
    csv << fmt::format("{},{},{},{},{},{},{:.1f},{:.1f},{:.1f},{:.3f},{:.2f},{:.1f},\"{}\"\n",
                       d.filename().string(), c.model.embedding.kind, c.run.seed,
                       c.env.num_defenders, c.env.num_attackers, last[cs], last[cr],
                       tail_n ? tail / tail_n : NAN, best, last[cw], last[ci], last[cwall],
                       timing);
    io::AtomicWriteFile(out / (d.filename().string() + ".metrics.csv"),
                        io::ReadFile(d / "metrics.csv"));
    auto& g = groups[c.model.embedding.kind];
    g.x.push_back(sr.x);
    g.y.push_back(sr.y);
    g.finals.push_back(tail_n ? tail / tail_n : NAN);
    series.push_back(std::move(sr));
  }
  // Mean over seeds per embedding (rows align: every run logs at the same env steps).
  std::vector<io::PlotSeries> means;
  for (auto& [kind, g] : groups) {
    size_t n = g.x[0].size();
    for (const auto& x : g.x) n = std::min(n, x.size());
    io::PlotSeries m{fmt::format("{} (mean of {} seeds)", kind, g.x.size()), {}, {}};
    for (size_t i = 0; i < n; ++i) {
      double sum = 0;
      int k = 0;
      for (const auto& y : g.y) {
        if (std::isfinite(y[i])) {
          sum += y[i];
          ++k;
        }
      }
      m.x.push_back(g.x[0][i]);
      m.y.push_back(k ? sum / k : NAN);
    }
    double mean_final = 0, lo = 1e300, hi = -1e300;
    for (double f : g.finals) {
      mean_final += f;
      lo = std::min(lo, f);
      hi = std::max(hi, f);
    }
    mean_final /= static_cast<double>(g.finals.size());
    csv << fmt::format("mean-of-seeds,{},{},,,,,{:.1f},,,,,\"min {:.1f} max {:.1f}\"\n", kind,
                       g.finals.size(), mean_final, lo, hi);
    means.push_back(std::move(m));
  }
  io::PlotOptions po;
  po.title = o.title;
  po.x_label = "env steps";
  po.y_label = "mean episodic team reward (latest 4000 env steps)";
  io::AtomicWriteFile(out / "curves.svg", io::LinePlotSvg(series, po));
  po.title = o.title + " (mean over seeds)";
  io::AtomicWriteFile(out / "curves_mean.svg", io::LinePlotSvg(means, po));
  io::AtomicWriteFile(out / "summary.csv", csv.str());
  std::printf("%s", csv.str().c_str());
  std::printf("wrote %s (summary.csv, curves.svg, curves_mean.svg, %zu metrics CSVs)\n",
              out.c_str(), dirs.size());
}

void SetupCurves(CLI::App& cmd) {
  auto o = std::make_shared<CurvesOptions>();
  cmd.add_option("runs_dir", o->runs_dir, "folder holding perimeter train run directories")
      ->required();
  cmd.add_option("out_dir", o->out_dir, "where summary.csv, curves.svg and the metrics go")
      ->required();
  cmd.add_option("--title", o->title, "plot title");
  cmd.callback([o] { RunCurves(*o); });
}

RegisterCommand curves_command("perimeter", "curves",
                               "Summarise training runs: summary.csv and SVG learning curves",
                               SetupCurves);

}  // namespace
}  // namespace counterswarm::app

#else  // built without libtorch: the verbs exist and say why they cannot run

#include "counterswarm/common/check.h"

namespace counterswarm::app {
namespace {
void SetupMissing(CLI::App& cmd) {
  cmd.allow_extras();
  cmd.callback([] {
    throw Error("this counterswarm was built without libtorch (COUNTERSWARM_WITH_TORCH=OFF); "
                "perimeter train/eval need it");
  });
}
RegisterCommand train_command("perimeter", "train", "Train defenders (needs libtorch)",
                              SetupMissing);
RegisterCommand eval_command("perimeter", "eval", "Evaluate defenders (needs libtorch)",
                             SetupMissing);
}  // namespace
}  // namespace counterswarm::app

#endif
