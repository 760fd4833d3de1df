#include "counterswarm/env/formation/formation_grid.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>
#include <thread>

#include <fmt/format.h>

namespace counterswarm::env::formation {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double Mean(const std::vector<double>& v) {
  if (v.empty()) return kNaN;
  return std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
}

std::string Num(double x) {
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  return fmt::format("{:.9g}", x);
}
}  // namespace

Stats Summarize(std::vector<double> v) {
  Stats s;
  s.count = static_cast<int>(v.size());
  if (v.empty()) {
    s.mean = s.std = s.median = kNaN;
    return s;
  }
  s.mean = Mean(v);
  double ss = 0;
  for (double x : v) ss += (x - s.mean) * (x - s.mean);
  s.std = v.size() > 1 ? std::sqrt(ss / static_cast<double>(v.size() - 1)) : 0.0;
  std::sort(v.begin(), v.end());
  const size_t m = v.size() / 2;
  s.median = v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
  return s;
}

uint64_t TrialSeed(uint64_t seed, int agents, int trial) {
  return HashCombine(HashCombine(seed, static_cast<uint64_t>(agents)), static_cast<uint64_t>(trial));
}

std::vector<CellStats> RunGrid(const GridSpec& spec, ThreadPool* pool,
                               const std::function<void(int64_t, int64_t)>& progress) {
  ThrowUnless(!spec.radios.empty(), "formation bench: no radio models given");
  ThrowUnless(!spec.agents.empty(), "formation bench: no swarm sizes given");
  ThrowUnless(spec.trials >= 1, "formation bench: --trials must be >= 1, got {}", spec.trials);
  // Validate every cell's config up front (clear errors before any work).
  std::vector<FormationConfig> cell_configs;
  for (const auto& radio : spec.radios) {
    for (int n : spec.agents) {
      FormationConfig c = spec.base;
      c.agents = n;
      c.radio = radio;
      c.Validate();
      cell_configs.push_back(c);
    }
  }
  const int cells = static_cast<int>(cell_configs.size());
  const int64_t total = static_cast<int64_t>(cells) * spec.trials;
  struct Task {
    int cell, trial;
  };
  std::vector<Task> tasks;
  tasks.reserve(total);
  for (int c = 0; c < cells; ++c)
    for (int t = 0; t < spec.trials; ++t) tasks.push_back({c, t});
  // Biggest swarms first: better load balance at the end of the run.
  std::stable_sort(tasks.begin(), tasks.end(), [&](const Task& a, const Task& b) {
    return cell_configs[a.cell].agents > cell_configs[b.cell].agents;
  });
  std::vector<FormationResult> results(total);
  std::vector<double> seconds(total);
  std::atomic<int64_t> next{0}, done{0};
  const auto caller = std::this_thread::get_id();
  const int workers = pool ? pool->num_threads() : 1;
  auto work = [&](int64_t, int64_t) {
    while (true) {
      const int64_t k = next.fetch_add(1);
      if (k >= total) break;
      const Task task = tasks[k];
      const auto& cfg = cell_configs[task.cell];
      const auto t0 = std::chrono::steady_clock::now();
      FormationSim sim(cfg, TrialSeed(spec.seed, cfg.agents, task.trial));
      const int64_t slot = static_cast<int64_t>(task.cell) * spec.trials + task.trial;
      results[slot] = sim.Run();
      seconds[slot] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const int64_t d = done.fetch_add(1) + 1;
      if (progress && std::this_thread::get_id() == caller) progress(d, total);
    }
  };
  if (pool) {
    pool->ParallelFor(workers, work);
  } else {
    work(0, 1);
  }
  if (progress) progress(total, total);

  std::vector<CellStats> out;
  for (int c = 0; c < cells; ++c) {
    const auto& cfg = cell_configs[c];
    CellStats s;
    s.model = comms::RadioLabel(cfg.radio);
    s.agents = cfg.agents;
    s.trials = spec.trials;
    std::vector<double> rounds, capped, ols, ols_c, ols_nc, orth, deg, secs;
    for (int t = 0; t < spec.trials; ++t) {
      const int64_t slot = static_cast<int64_t>(c) * spec.trials + t;
      const auto& r = results[slot];
      (r.converged ? s.converged : s.not_converged)++;
      if (r.converged) rounds.push_back(r.rounds);
      capped.push_back(r.converged ? r.rounds : cfg.max_rounds);
      ols.push_back(r.ols_residual);
      (r.converged ? ols_c : ols_nc).push_back(r.ols_residual);
      orth.push_back(r.orth_residual);
      deg.push_back(r.mean_in_degree);
      secs.push_back(seconds[slot]);
    }
    s.rounds = Summarize(rounds);
    s.rounds_capped_mean = Mean(capped);
    s.ols_residual = Summarize(ols);
    s.ols_residual_converged_mean = Mean(ols_c);
    s.ols_residual_not_converged_mean = Mean(ols_nc);
    s.orth_residual = Summarize(orth);
    s.in_degree_mean = Mean(deg);
    s.trial_seconds_mean = Mean(secs);
    out.push_back(s);
  }
  return out;
}

std::string GridCsv(const std::vector<CellStats>& cells) {
  std::string csv =
      "model,agents,trials,converged,not_converged,rounds_mean,rounds_std,rounds_median,"
      "rounds_capped_mean,ols_residual_mean,ols_residual_std,ols_residual_median,"
      "ols_residual_converged_mean,ols_residual_not_converged_mean,orth_residual_mean,"
      "orth_residual_std,orth_residual_median,in_degree_mean,trial_seconds_mean\n";
  for (const auto& s : cells) {
    csv += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", s.model,
                       s.agents, s.trials, s.converged, s.not_converged, Num(s.rounds.mean),
                       Num(s.rounds.std), Num(s.rounds.median), Num(s.rounds_capped_mean),
                       Num(s.ols_residual.mean), Num(s.ols_residual.std),
                       Num(s.ols_residual.median), Num(s.ols_residual_converged_mean),
                       Num(s.ols_residual_not_converged_mean), Num(s.orth_residual.mean),
                       Num(s.orth_residual.std), Num(s.orth_residual.median),
                       Num(s.in_degree_mean), Num(s.trial_seconds_mean));
  }
  return csv;
}

}  // namespace counterswarm::env::formation
