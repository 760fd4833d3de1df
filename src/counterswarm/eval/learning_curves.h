// Learning-curve summaries of training runs (`counterswarm perimeter curves`), as library
// code the CLI and the report share: per run the final, last-10 % and best team reward of
// metrics.csv; per embedding the mean over seeds of the last-10 % figure with its range;
// SVG plots of every run and of the per-embedding means.
//
// summary.csv columns (docs/ppo.md): kind (run | mean), run, embedding, seed, seeds,
// defenders, attackers, env_steps, final_team_reward, last10pct_team_reward, min_last10pct,
// max_last10pct, best_team_reward, final_win_rate, final_interdictions, wall_s, time.
// A "mean" row has seeds = the number of runs and min/max of their last-10 % rewards.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace counterswarm::eval {

struct RunCurve {
  std::string run;        // directory name
  std::string embedding;  // model.embedding of its config.toml
  uint64_t seed = 0;
  int defenders = 0, attackers = 0;
  std::vector<double> env_steps, team_reward;  // the curve
  double final_team_reward = 0, last10pct_team_reward = 0, best_team_reward = 0;
  double final_win_rate = 0, final_interdictions = 0, wall_s = 0;
  std::string time;  // contents of <runs>/<run>.time (a `time` measurement), if present
};

/// The run directories (with metrics.csv and config.toml) under `runs`, or `runs` itself
/// when it is one run. Throws Error when there is none.
std::vector<std::filesystem::path> FindRuns(const std::filesystem::path& runs);

/// Reads one run's curve and figures.
RunCurve ReadRunCurve(const std::filesystem::path& run_dir);

/// Writes summary.csv, curves.svg, curves_mean.svg and a copy of every run's metrics.csv
/// (as <run>.metrics.csv) into `out`; returns the summary.csv text.
std::string WriteCurvesSummary(const std::filesystem::path& runs, const std::filesystem::path& out,
                               const std::string& title);

}  // namespace counterswarm::eval
