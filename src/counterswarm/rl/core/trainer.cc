#include "counterswarm/rl/core/trainer.h"

#include <array>
#include <chrono>
#include <cmath>
#include <deque>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "counterswarm/common/check.h"
#include "counterswarm/common/progress.h"

namespace counterswarm::rl {

namespace {

double Seconds(std::chrono::steady_clock::time_point a) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count();
}

}  // namespace

std::vector<std::string> TrainerColumns(const TrainerOptions& o,
                                        const std::vector<std::string>& algorithm_columns) {
  std::vector<std::string> c = {"env_steps", "agent_steps", "iteration", "episodes",
                                "team_reward", "win_rate",  "loss_rate"};
  c.insert(c.end(), o.episode_stats.begin(), o.episode_stats.end());
  c.push_back("episode_length");
  c.push_back("window_episodes");
  c.insert(c.end(), algorithm_columns.begin(), algorithm_columns.end());
  for (const char* t : {"env_steps_per_s", "agent_steps_per_s", "rollout_s", "update_s", "wall_s"})
    c.push_back(t);
  return c;
}

std::filesystem::path LatestCheckpoint(const std::filesystem::path& run_dir) {
  return run_dir / "checkpoints" / "latest.ckpt";
}

std::filesystem::path FindLatestCheckpoint(const std::filesystem::path& run_dir) {
  const auto latest = LatestCheckpoint(run_dir);
  if (std::filesystem::exists(latest)) return latest;
  const auto legacy = run_dir / "checkpoints" / "latest.pt";
  if (std::filesystem::exists(legacy)) return legacy;
  throw Error(fmt::format("{} holds no checkpoint (checkpoints/latest.ckpt)", run_dir.string()));
}

void CheckRunDirectory(const std::filesystem::path& out, bool resume) {
  const auto latest = LatestCheckpoint(out);
  const bool legacy = std::filesystem::exists(out / "checkpoints" / "latest.pt");
  if (resume) {
    ThrowUnless(std::filesystem::exists(latest) || legacy,
                "--resume: no checkpoint at {} (nothing to resume)", latest.string());
  } else {
    ThrowUnless(!std::filesystem::exists(latest) && !legacy,
                "{} already holds a run (checkpoints/latest.ckpt); pass --resume to continue "
                "it or choose another --out",
                out.string());
  }
}

TrainerState ResumeTrainer(Algorithm& algorithm, const TrainerOptions& options,
                           const std::filesystem::path& out) {
  const auto path = FindLatestCheckpoint(out);
  const io::Checkpoint ckpt = io::ReadCheckpoint(path, options.checkpoint_kind);
  algorithm.LoadFrom(ckpt, path.string());
  TrainerState state;
  state.env_steps = algorithm.env_steps();
  if (const std::string* t = ckpt.Find("trainer")) {
    try {
      const auto j = nlohmann::json::parse(*t);
      state.wall_seconds = j.at("wall_seconds").get<double>();
      state.metrics_line = j.at("metrics_line").get<std::string>();
    } catch (const nlohmann::json::exception& e) {
      throw Error(fmt::format("{}: malformed trainer section ({})", path.string(), e.what()));
    }
  }
  return state;
}

TrainSummary RunTrainer(Algorithm& algo, const TrainerOptions& o, const std::filesystem::path& out,
                        const TrainerState* resumed) {
  ThrowUnless(o.total_env_steps >= 1 && o.log_interval_env_steps >= 1 &&
                  o.checkpoint_interval_env_steps >= 1 && o.metrics_window_env_steps >= 1,
              "trainer: total, log, checkpoint and window intervals must be >= 1");
  const std::vector<std::string> columns = TrainerColumns(o, algo.MetricColumns());
  const auto metrics_path = out / "metrics.csv";
  if (resumed) {
    // Rows at or after the checkpoint belong to the lost part of the run; the checkpoint's
    // own row comes back from the checkpoint.
    if (std::filesystem::exists(metrics_path))
      io::KeepRowsBelow(metrics_path, "env_steps", static_cast<double>(resumed->env_steps));
  }
  io::MetricsCsv csv(metrics_path, columns, resumed != nullptr);
  if (resumed && !resumed->metrics_line.empty()) csv.WriteLine(resumed->metrics_line);

  const int nstats = static_cast<int>(o.episode_stats.size());
  ThrowUnless(nstats <= env::EpisodeStats::kMaxExtra, "at most {} episode statistics",
              env::EpisodeStats::kMaxExtra);
  std::deque<std::pair<int64_t, env::EpisodeStats>> window;
  Progress progress(o.label, o.total_env_steps, "env steps", algo.env_steps());
  const auto start = std::chrono::steady_clock::now();
  const double wall0 = resumed ? resumed->wall_seconds : 0.0;
  int64_t next_log = algo.env_steps() + o.log_interval_env_steps;
  int64_t next_ckpt =
      (algo.env_steps() / o.checkpoint_interval_env_steps + 1) * o.checkpoint_interval_env_steps;
  double since_log_seconds = 0, rollout_s = 0, update_s = 0;
  int64_t since_log_env = 0, since_log_agent = 0;
  TrainSummary summary;
  io::MetricsRow row(columns);
  if (o.show_progress) progress.Update(algo.env_steps());

  while (algo.env_steps() < o.total_env_steps) {
    const auto it0 = std::chrono::steady_clock::now();
    row.Clear();
    const IterationInfo it = algo.Iterate(&row);
    since_log_seconds += Seconds(it0);
    since_log_env += it.env_steps;
    since_log_agent += it.agent_steps;
    rollout_s += it.rollout_seconds;
    update_s += it.update_seconds;
    for (auto& e : algo.TakeFinishedEpisodes()) window.push_back(e);
    while (!window.empty() &&
           window.front().first <= algo.env_steps() - o.metrics_window_env_steps) {
      window.pop_front();
    }
    // Window means (NaN while no episode has finished).
    double reward = NAN, win = NAN, loss = NAN, len = NAN;
    std::array<double, env::EpisodeStats::kMaxExtra> extra;
    extra.fill(NAN);
    if (!window.empty()) {
      reward = win = loss = len = 0;
      extra.fill(0.0);
      for (const auto& [t, e] : window) {
        reward += e.team_reward;
        win += e.win;
        loss += e.loss;
        for (int k = 0; k < nstats; ++k) extra[k] += e.extra[k];
        len += e.length;
      }
      const double n = static_cast<double>(window.size());
      reward /= n;
      win /= n;
      loss /= n;
      for (int k = 0; k < nstats; ++k) extra[k] /= n;
      len /= n;
    }
    const double wall = wall0 + Seconds(start);
    const bool last = algo.env_steps() >= o.total_env_steps;
    if (algo.env_steps() >= next_log || last) {
      row.Set("env_steps", static_cast<double>(algo.env_steps()));
      row.Set("agent_steps", static_cast<double>(algo.agent_steps()));
      row.Set("iteration", static_cast<double>(algo.iteration()));
      row.Set("episodes", static_cast<double>(algo.episodes()));
      row.Set("team_reward", reward);
      row.Set("win_rate", win);
      row.Set("loss_rate", loss);
      for (int k = 0; k < nstats; ++k) row.Set(o.episode_stats[k], extra[k]);
      row.Set("episode_length", len);
      row.Set("window_episodes", static_cast<double>(window.size()));
      row.Set("env_steps_per_s", since_log_env / since_log_seconds);
      row.Set("agent_steps_per_s", since_log_agent / since_log_seconds);
      row.Set("rollout_s", rollout_s);
      row.Set("update_s", update_s);
      row.Set("wall_s", wall);
      const std::string line = io::FormatMetricsLine(row.values());
      // Checkpoint first, then the row: the checkpoint carries its row (see the header).
      io::Checkpoint ckpt;
      ckpt.kind = o.checkpoint_kind;
      ckpt.Set("trainer", nlohmann::json{{"env_steps", algo.env_steps()},
                                         {"wall_seconds", wall},
                                         {"metrics_line", line}}
                              .dump());
      algo.SaveTo(&ckpt);
      io::WriteCheckpoint(LatestCheckpoint(out), ckpt);
      if (algo.env_steps() >= next_ckpt || last) {
        io::WriteCheckpoint(out / "checkpoints" / fmt::format("step_{:09d}.ckpt", algo.env_steps()),
                            ckpt);
        while (next_ckpt <= algo.env_steps()) next_ckpt += o.checkpoint_interval_env_steps;
      }
      csv.WriteLine(line);
      if (o.on_row) o.on_row(row);
      since_log_seconds = 0;
      since_log_env = since_log_agent = 0;
      rollout_s = update_s = 0;
      while (next_log <= algo.env_steps()) next_log += o.log_interval_env_steps;
    }
    summary.final_team_reward = reward;
    summary.final_win_rate = win;
    if (o.show_progress) {
      progress.Update(algo.env_steps(), fmt::format("team reward {:.0f}  win {:.2f}", reward, win));
    }
  }
  summary.env_steps = algo.env_steps();
  summary.wall_seconds = wall0 + Seconds(start);
  if (o.show_progress) {
    progress.Finish(fmt::format("team reward {:.0f}  win {:.2f}", summary.final_team_reward,
                                summary.final_win_rate));
  }
  return summary;
}

}  // namespace counterswarm::rl
