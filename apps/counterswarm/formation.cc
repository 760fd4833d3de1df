// `counterswarm formation bench | run`: decentralized line formation under radio models
// (issue 4, the BotNet case study). docs/formation.md describes the task and outputs.
#include <cmath>
#include <filesystem>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>
#include <toml++/toml.h>

#include "command.h"
#include "counterswarm/common/config.h"
#include "counterswarm/common/progress.h"
#include "counterswarm/common/thread_pool.h"
#include "counterswarm/env/formation/formation.h"
#include "counterswarm/env/formation/formation_grid.h"
#include "counterswarm/io/atomic_file.h"
#include "counterswarm/io/replay.h"
#include "counterswarm/io/run_dir.h"
#include "counterswarm/io/svg_plot.h"
#include "out_dir.h"

namespace counterswarm::app {
namespace {

using env::formation::FormationConfig;

FormationConfig LoadFormationConfig(const ConfigOptions& o) {
  return o.config_file.empty() ? config::FromOverrides<FormationConfig>(o.overrides)
                               : config::FromFile<FormationConfig>(o.config_file, o.overrides);
}

std::vector<int> ParseIntList(const std::string& text, const std::string& flag) {
  std::vector<int> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    size_t used = 0;
    int v = 0;
    try {
      v = std::stoi(item, &used);
    } catch (...) {
      used = 0;
    }
    ThrowUnless(used == item.size() && !item.empty(), "{}: '{}' is not a whole number (in '{}')",
                flag, item, text);
    out.push_back(v);
  }
  ThrowUnless(!out.empty(), "{}: expected a comma-separated list of numbers, got '{}'", flag, text);
  return out;
}

nlohmann::json TomlToJson(const toml::table& t) {
  std::ostringstream os;
  os << toml::json_formatter{t};
  return nlohmann::json::parse(os.str());
}

// ---------------------------------------------------------------------------------------
struct BenchOptions {
  ConfigOptions config;
  std::vector<std::string> models = {"full", "disk:3", "disk:10", "disk:20", "friis_lower",
                                     "pister_hack"};
  std::vector<std::string> agents = {"25", "50", "100", "150", "200", "250", "300"};
  int trials = 100;
  std::string out;
  uint64_t seed = 1;
  int threads = 0;
  bool force = false;
};

// The result table printed at the end (as the other benchmarks do): one row per cell.
std::string BenchTable(const std::vector<env::formation::CellStats>& cells) {
  std::string t = fmt::format("\n{:<16} {:>6} {:>6} {:>9} {:>11} {:>13} {:>10}\n", "model",
                              "agents", "trials", "converged", "rounds_mean", "ols_residual",
                              "in_degree");
  for (const auto& c : cells) {
    t += fmt::format("{:<16} {:>6} {:>6} {:>9} {:>11.1f} {:>13.4g} {:>10.1f}\n", c.model,
                     c.agents, c.trials, c.converged, c.rounds_capped_mean, c.ols_residual.mean,
                     c.in_degree_mean);
  }
  return t;
}

void Bench(const BenchOptions& o) {
  const FormationConfig base = LoadFormationConfig(o.config);
  const std::string models = fmt::format("{}", fmt::join(o.models, ","));
  const std::string agents = fmt::format("{}", fmt::join(o.agents, ","));
  env::formation::GridSpec spec;
  spec.base = base;
  spec.radios = comms::ParseRadioSpecList(models, base.radio);
  spec.agents = ParseIntList(agents, "--agents");
  for (int n : spec.agents)
    ThrowUnless(n >= 2, "--agents: every swarm size must be >= 2 (a line needs two agents), got {}", n);
  ThrowUnless(o.trials >= 1, "--trials must be >= 1, got {}", o.trials);
  spec.trials = o.trials;
  spec.seed = o.seed;
  const int threads = o.threads > 0 ? o.threads : ThreadPool::DefaultThreads();

  std::string resolved = config::ToTomlString(base);
  resolved = fmt::format(
      "# formation bench: models = \"{}\", agents = \"{}\", trials = {}, seed = {}, threads = {}\n",
      models, agents, o.trials, o.seed, threads) + resolved;
  PrepareOutDir(o.out, o.force);
  io::RunDir run(o.out, resolved, CommandLine());
  ThreadPool pool(threads);
  const int64_t total = static_cast<int64_t>(spec.radios.size()) * spec.agents.size() * spec.trials;
  Progress progress("formation bench", total, "trials");
  const auto cells = env::formation::RunGrid(spec, &pool, [&](int64_t done, int64_t) {
    progress.Update(done);
  });
  const double wall = progress.ElapsedSeconds();
  progress.Finish(fmt::format("{:.1f} s on {} threads", wall, threads));

  const std::filesystem::path root = run.root();
  io::AtomicWriteFile(root / "formation.csv", env::formation::GridCsv(cells));
  // The two case-study figures: one curve per model.
  std::vector<io::PlotSeries> residual, rounds;
  for (const auto& radio : spec.radios) {
    const std::string label = comms::RadioLabel(radio);
    io::PlotSeries r{label, {}, {}}, t{label, {}, {}};
    for (const auto& c : cells) {
      if (c.model != label) continue;
      r.x.push_back(c.agents);
      r.y.push_back(c.ols_residual.mean);
      t.x.push_back(c.agents);
      t.y.push_back(c.rounds_capped_mean);
    }
    residual.push_back(std::move(r));
    rounds.push_back(std::move(t));
  }
  io::PlotOptions pr;
  pr.title = fmt::format("Line formation: global least-squares residual ({} trials)", o.trials);
  pr.x_label = "agents N";
  pr.y_label = "mean sum of squared vertical residuals (log)";
  pr.log_y = true;
  io::AtomicWriteFile(root / "residual_vs_agents.svg", io::LinePlotSvg(residual, pr));
  io::PlotOptions pt;
  pt.title = fmt::format("Line formation: rounds to convergence ({} trials)", o.trials);
  pt.x_label = "agents N";
  pt.y_label = fmt::format("mean rounds (non-converged count as {})", base.max_rounds);
  io::AtomicWriteFile(root / "rounds_vs_agents.svg", io::LinePlotSvg(rounds, pt));

  int64_t not_converged = 0;
  for (const auto& c : cells) not_converged += c.not_converged;
  run.Finish({{"wall_seconds", wall}, {"threads", threads}, {"trials_total", total},
              {"not_converged_total", not_converged}});
  fmt::print("{}", BenchTable(cells));
  fmt::print("rounds_mean counts a trial that did not converge as {} rounds (max_rounds); "
             "ols_residual is the mean sum of squared vertical residuals\n",
             base.max_rounds);
  fmt::print("wrote {}/formation.csv, residual_vs_agents.svg, rounds_vs_agents.svg "
             "({} cells, {} trials, {} not converged, {:.1f} s)\n",
             root.string(), cells.size(), total, not_converged, wall);
}

// ---------------------------------------------------------------------------------------
struct RunOptions {
  ConfigOptions config;
  std::string model;  // empty = the config's [radio]
  int agents = 0;     // 0 = the config's agents
  uint64_t seed = 1;
  std::string out;
  bool force = false;
  bool links = false;  // record who heard whom per round (replay 1.2 "links")
};

void RunOne(const RunOptions& o) {
  FormationConfig c = LoadFormationConfig(o.config);
  if (!o.model.empty()) c.radio = comms::ParseRadioSpec(o.model, c.radio);
  if (o.agents != 0) c.agents = o.agents;
  c.Validate();
  PrepareOutDir(o.out, o.force);
  io::RunDir run(o.out, config::ToTomlString(c), CommandLine());
  env::formation::FormationSim sim(c, o.seed);
  sim.RecordLinks(o.links);
  const int n = c.agents;
  std::vector<io::ReplayAgent> agents;
  for (int i = 0; i < n; ++i) agents.push_back({i, 0, "agent", 0.1});
  io::ReplayWriter replay("formation", 1.0, o.seed, agents);
  replay.AddChannel("position", 3);
  replay.SetConfig(TomlToJson(config::ToTable(c)));
  replay.SetScene({{"spawn_radius", sim.spawn_radius()}, {"plane", "xy"}, {"z", 0.0}});
  std::vector<double> flat(3 * n);
  auto frame = [&](const env::formation::FormationSim& s) {
    const auto p = s.positions();
    for (int i = 0; i < n; ++i) {
      flat[3 * i] = p[i].x();
      flat[3 * i + 1] = p[i].y();
      flat[3 * i + 2] = 0.0;
    }
    replay.BeginFrame(s.rounds_played());
    replay.Set("position", flat);
    if (o.links) {  // frame 0 (the spawn) heard nothing
      std::vector<std::vector<int32_t>> heard(n);
      if (s.rounds_played() > 0) {
        for (int i = 0; i < n; ++i) heard[i].assign(s.heard(i).begin(), s.heard(i).end());
      }
      replay.SetLinks(std::move(heard));
    }
  };
  frame(sim);
  replay.AddEvent({{"type", "spawn"}, {"agents", n}});
  const auto result = sim.Run([&](const env::formation::FormationSim& s,
                                  const env::formation::RoundInfo& info) {
    frame(s);
    replay.AddEvent({{"type", "links"}, {"round", info.round}, {"count", info.links},
                     {"mean_in_degree", static_cast<double>(info.links) / n},
                     {"moved", info.moved}, {"max_step", info.max_step}});
  });
  const nlohmann::json outcome = {{"converged", result.converged}, {"rounds", result.rounds},
                                  {"ols_residual", result.ols_residual},
                                  {"orth_residual", result.orth_residual},
                                  {"mean_in_degree", result.mean_in_degree},
                                  {"links", result.links}, {"model", comms::RadioLabel(c.radio)}};
  replay.SetOutcome(outcome);
  replay.Save(run.replays() / "formation.json");
  run.Finish(outcome);
  fmt::print("{} N={} seed={}: {} after {} rounds, OLS residual {:.6g}, orthogonal {:.6g}, "
             "{:.1f} messages/agent/round; replay {}\n",
             comms::RadioLabel(c.radio), n, o.seed, result.converged ? "converged" : "NOT converged",
             result.rounds, result.ols_residual, result.orth_residual, result.mean_in_degree,
             (run.replays() / "formation.json").string());
}

RegisterCommand bench_cmd(
    "formation", "bench",
    "Line-formation benchmark: every (radio model, N) cell over seeded trials; CSV + SVG plots",
    [](CLI::App& cmd) {
      auto o = std::make_shared<BenchOptions>();
      AddConfigOptions(cmd, &o->config, "max_rounds=200 --set radio.latency_rounds=1");
      AddListOption(cmd, "--models", &o->models,
                    "radio specs: full, disk:R, friis_upper, friis_average, friis_lower, "
                    "pister_hack, k_nearest:K, log_distance[:n]");
      AddListOption(cmd, "--agents", &o->agents, "swarm sizes");
      cmd.add_option("--trials", o->trials, "seeded trials per cell");
      cmd.add_option("--out", o->out, "output run directory (refused if it holds files, see "
                     "--force)")->required();
      AddForceFlag(cmd, &o->force);
      cmd.add_option("--seed", o->seed, "base seed")->check(IntegerIn(0, INT64_MAX));
      cmd.add_option("--threads", o->threads, "worker threads (0 = COUNTERSWARM_THREADS or all cores)");
      cmd.callback([o] { Bench(*o); });
    });

RegisterCommand run_cmd(
    "formation", "run", "One line-formation trial, recorded as a replay (replays/formation.json)",
    [](CLI::App& cmd) {
      auto o = std::make_shared<RunOptions>();
      AddConfigOptions(cmd, &o->config, "max_rounds=200 --set radio.latency_rounds=1");
      cmd.add_option("--model", o->model, "radio spec, e.g. full, disk:3, pister_hack")
          ->default_str("the config's [radio] table");
      cmd.add_option("--agents", o->agents, "number of agents")
          ->default_str(fmt::format("the config's agents ({})", FormationConfig{}.agents));
      cmd.add_option("--seed", o->seed, "trial seed")->check(IntegerIn(0, INT64_MAX));
      cmd.add_flag("--links", o->links,
                   "record who heard whom each round in the replay (N x in-degree indices "
                   "per round; the report draws a selected agent's links)");
      cmd.add_option("--out", o->out, "output run directory (refused if it holds files, see "
                     "--force)")->required();
      AddForceFlag(cmd, &o->force);
      cmd.callback([o] { RunOne(*o); });
    });

}  // namespace
}  // namespace counterswarm::app
