#include "counterswarm/eval/learning_curves.h"

#include <algorithm>
#include <cmath>
#include <map>

#include <fmt/format.h>

#include "counterswarm/common/check.h"
#include "counterswarm/common/config.h"
#include "counterswarm/io/atomic_file.h"
#include "counterswarm/io/metrics_csv.h"
#include "counterswarm/io/svg_plot.h"

namespace counterswarm::eval {

namespace fs = std::filesystem;

namespace {
bool IsRun(const fs::path& d) {
  return fs::is_directory(d) && fs::exists(d / "metrics.csv") && fs::exists(d / "config.toml");
}
}  // namespace

std::vector<fs::path> FindRuns(const fs::path& runs) {
  ThrowUnless(fs::is_directory(runs), "curves: {} is not a directory", runs.string());
  if (IsRun(runs)) return {runs};
  std::vector<fs::path> dirs;
  for (const auto& entry : fs::directory_iterator(runs))
    if (IsRun(entry.path())) dirs.push_back(entry.path());
  std::sort(dirs.begin(), dirs.end());
  ThrowUnless(!dirs.empty(),
              "curves: no run directories (with metrics.csv and config.toml) under {}",
              runs.string());
  return dirs;
}

RunCurve ReadRunCurve(const fs::path& d) {
  RunCurve c;
  c.run = d.filename().string();
  const toml::table cfg = config::ParseTomlFile(d / "config.toml");
  c.embedding = cfg["model"]["embedding"].value_or(std::string("?"));
  c.seed = static_cast<uint64_t>(cfg["run"]["seed"].value_or(int64_t{0}));
  c.defenders = static_cast<int>(cfg["env"]["num_defenders"].value_or(int64_t{0}));
  c.attackers = static_cast<int>(cfg["env"]["num_attackers"].value_or(int64_t{0}));
  const auto t = io::ReadMetricsCsv(d / "metrics.csv");
  ThrowUnless(!t.rows.empty(), "curves: {} has no metrics rows", (d / "metrics.csv").string());
  const size_t cs = t.Column("env_steps"), cr = t.Column("team_reward"), cw = t.Column("win_rate"),
               cwall = t.Column("wall_s");
  const auto ci = std::find(t.columns.begin(), t.columns.end(), "interdictions");
  double best = -1e300, tail = 0;
  int tail_n = 0;
  const double last_steps = t.rows.back()[cs];
  for (const auto& r : t.rows) {
    c.env_steps.push_back(r[cs]);
    c.team_reward.push_back(r[cr]);
    if (std::isfinite(r[cr])) best = std::max(best, r[cr]);
    if (r[cs] >= 0.9 * last_steps && std::isfinite(r[cr])) {
      tail += r[cr];
      ++tail_n;
    }
  }
  const auto& last = t.rows.back();
  c.final_team_reward = last[cr];
  c.last10pct_team_reward = tail_n ? tail / tail_n : NAN;
  c.best_team_reward = best;
  c.final_win_rate = last[cw];
  c.final_interdictions = ci == t.columns.end() ? NAN : last[ci - t.columns.begin()];
  c.wall_s = last[cwall];
  const fs::path time_file = d.parent_path() / (c.run + ".time");
  if (fs::exists(time_file)) {
    c.time = io::ReadFile(time_file);
    while (!c.time.empty() && (c.time.back() == '\n' || c.time.back() == '\r')) c.time.pop_back();
    for (auto& ch : c.time)
      if (ch == '\n' || ch == '"') ch = ';';
  }
  return c;
}

std::string WriteCurvesSummary(const fs::path& runs, const fs::path& out, const std::string& title) {
  std::string csv =
      "kind,run,embedding,seed,seeds,defenders,attackers,env_steps,final_team_reward,"
      "last10pct_team_reward,min_last10pct,max_last10pct,best_team_reward,final_win_rate,"
      "final_interdictions,wall_s,time\n";
  std::vector<io::PlotSeries> series;
  std::map<std::string, std::vector<RunCurve>> groups;
  const auto dirs = FindRuns(runs);
  for (const auto& d : dirs) {
    RunCurve c = ReadRunCurve(d);
    csv += fmt::format("run,{},{},{},1,{},{},{},{:.1f},{:.1f},,,{:.1f},{:.3f},{:.2f},{:.1f},\"{}\"\n",
                       c.run, c.embedding, c.seed, c.defenders, c.attackers, c.env_steps.back(),
                       c.final_team_reward, c.last10pct_team_reward, c.best_team_reward,
                       c.final_win_rate, c.final_interdictions, c.wall_s, c.time);
    io::AtomicWriteFile(out / (c.run + ".metrics.csv"), io::ReadFile(d / "metrics.csv"));
    series.push_back({c.run, c.env_steps, c.team_reward});
    groups[c.embedding].push_back(std::move(c));
  }
  // Mean over seeds per embedding (rows align: every run logs at the same env steps).
  std::vector<io::PlotSeries> means;
  for (const auto& [kind, g] : groups) {
    size_t n = g[0].env_steps.size();
    for (const auto& c : g) n = std::min(n, c.env_steps.size());
    io::PlotSeries m{fmt::format("{} (mean of {} seeds)", kind, g.size()), {}, {}};
    for (size_t i = 0; i < n; ++i) {
      double sum = 0;
      int k = 0;
      for (const auto& c : g) {
        if (std::isfinite(c.team_reward[i])) {
          sum += c.team_reward[i];
          ++k;
        }
      }
      m.x.push_back(g[0].env_steps[i]);
      m.y.push_back(k ? sum / k : NAN);
    }
    double mean = 0, lo = 1e300, hi = -1e300;
    for (const auto& c : g) {
      mean += c.last10pct_team_reward;
      lo = std::min(lo, c.last10pct_team_reward);
      hi = std::max(hi, c.last10pct_team_reward);
    }
    mean /= static_cast<double>(g.size());
    csv += fmt::format("mean,,{},,{},{},{},,,{:.1f},{:.1f},{:.1f},,,,,\"\"\n", kind, g.size(),
                       g[0].defenders, g[0].attackers, mean, lo, hi);
    means.push_back(std::move(m));
  }
  io::PlotOptions po;
  po.title = title;
  po.x_label = "env steps";
  po.y_label = "mean episodic team reward (latest 4000 env steps)";
  io::AtomicWriteFile(out / "curves.svg", io::LinePlotSvg(series, po));
  po.title = title + " (mean over seeds)";
  io::AtomicWriteFile(out / "curves_mean.svg", io::LinePlotSvg(means, po));
  io::AtomicWriteFile(out / "summary.csv", csv);
  return csv;
}

}  // namespace counterswarm::eval
