#include "counterswarm/eval/perimeter_eval.h"

#include <algorithm>
#include <chrono>

#include <fmt/format.h>

#include "counterswarm/comms/radio_config.h"
#include "counterswarm/common/check.h"
#include "counterswarm/common/progress.h"
#include "counterswarm/eval/wilson_interval.h"

namespace counterswarm::eval {

namespace ep = env::perimeter;

void EvalPlan::Validate() const {
  ThrowUnless(episodes >= 1, "--episodes must be >= 1, got {}", episodes);
  for (int n : sizes)
    ThrowUnless(n >= 1, "--sizes: every swarm size must be >= 1, got {}", n);
  ThrowUnless(max_set >= 0, "--max-set must be >= 0 (0 = never cap), got {}", max_set);
  for (const auto& spec : radios) comms::ParseRadioSpec(spec);  // bad specs fail here
}

std::vector<EvalScenario> PerimeterScenarios(const ep::PerimeterConfig& trained,
                                             const EvalPlan& plan) {
  plan.Validate();
  const int d0 = trained.num_defenders, a0 = trained.num_attackers;
  std::vector<EvalScenario> out;
  for (const char* s : {"straight", "spread", "swerve"})
    out.push_back({"trained size", s, d0, a0, "", 0});
  for (int n : plan.sizes) {
    if (n == d0 && n == a0) continue;
    out.push_back({"swarm size", "straight", n, n, "", 0});
  }
  out.push_back({"unequal", "straight", d0, std::max(1, a0 / 2), "", 0});
  out.push_back({"unequal", "straight", d0, 2 * a0, "", 0});
  out.push_back({"unequal", "straight", 2 * d0, a0, "", 0});
  for (const auto& spec : plan.radios)
    out.push_back({"radio " + spec, "straight", d0, a0, spec, 0});
  for (auto& s : out) {
    // Fewer episodes for huge swarms (each episode costs ~N² without limits).
    const int biggest = std::max(s.defenders, s.attackers);
    s.episodes = biggest > 100  ? std::max(3, plan.episodes / 20)
                 : biggest > 20 ? std::max(10, plan.episodes / 4)
                                : plan.episodes;
  }
  return out;
}

ep::PerimeterConfig ScenarioConfig(const ep::PerimeterConfig& trained, const EvalScenario& s,
                                   int max_set) {
  ep::PerimeterConfig c = trained;
  c.num_defenders = s.defenders;
  c.num_attackers = s.attackers;
  // Limits set sizes for big swarms so one defender's observation stays bounded (k nearest).
  if (max_set > 0 && (s.defenders - 1 > max_set || s.attackers > max_set)) {
    if (c.observation.max_mates == 0) c.observation.max_mates = std::min(s.defenders - 1, max_set);
    if (c.observation.max_foes == 0) c.observation.max_foes = std::min(s.attackers, max_set);
  }
  c.attackers.strategy = s.strategy;
  if (!s.radio.empty()) {
    c.radio = comms::ParseRadioSpec(s.radio, c.radio);
    c.observation.radio_mates = true;
  }
  return c;
}

namespace {

// Relative cost of one policy on a scenario (per-tick work ~ defenders × observed agents).
double Cost(const EvalScenario& s, int max_set) {
  const double cap = max_set > 0 ? max_set : 1e9;
  return s.episodes * static_cast<double>(s.defenders) *
         (std::min<double>(s.defenders, cap) + std::min<double>(s.attackers, cap));
}

}  // namespace

std::vector<EvalRow> RunPerimeterEval(const ep::PerimeterConfig& trained, const EvalPlan& plan,
                                      const std::string& policy_name,
                                      const LearnedPolicyFactory& learned, bool show_progress) {
  const std::vector<EvalScenario> scenarios = PerimeterScenarios(trained, plan);
  const auto& names = baselines::BaselineNames();
  // Which policies play which scenario (baselines see the whole arena, no teammate radio,
  // so radio rows leave them out; the O(N³) Hungarian baseline skips huge swarms).
  struct Job {
    std::string policy, mode;
  };
  auto jobs_of = [&](const EvalScenario& s) {
    std::vector<Job> jobs = {{policy_name, "deterministic"}};
    if (plan.sampled) jobs.push_back({policy_name, "sampled"});
    if (plan.baselines && s.radio.empty()) {
      for (const auto& b : names) {
        if (b == "hungarian" && std::max(s.defenders, s.attackers) > 200) continue;
        jobs.push_back({b, "baseline"});
      }
    }
    return jobs;
  };
  double total_cost = 0;
  for (const auto& s : scenarios) total_cost += Cost(s, plan.max_set) * jobs_of(s).size();
  // Progress in cost units scaled to "scenario-policies" so the rate reads naturally.
  const double unit = total_cost > 0 ? total_cost / 1000.0 : 1.0;
  Progress progress("perimeter eval", 1000, "work units");
  double done_cost = 0;

  std::vector<EvalRow> rows;
  for (const auto& s : scenarios) {
    const ep::PerimeterConfig c = ScenarioConfig(trained, s, plan.max_set);
    for (const Job& job : jobs_of(s)) {
      EvalRow row;
      row.policy = job.policy;
      row.mode = job.mode;
      row.scenario = s;
      const auto t0 = std::chrono::steady_clock::now();
      try {
        const ep::PerimeterPolicy policy = job.mode == "baseline"
                                               ? baselines::MakeBaselinePolicy(job.policy, plan.seed)
                                               : learned(job.mode);
        row.result = baselines::EvaluatePolicy(c, s.episodes, plan.seed, policy);
        std::tie(row.win_low, row.win_high) =
            WilsonInterval(row.result.win_rate * row.result.episodes, row.result.episodes);
      } catch (const Error& e) {
        row.note = e.what();
        row.result.episodes = 0;
      }
      row.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      rows.push_back(std::move(row));
      done_cost += Cost(s, plan.max_set);
      if (show_progress) progress.Update(static_cast<int64_t>(done_cost / unit));
    }
  }
  if (show_progress) progress.Finish();
  return rows;
}

namespace {
std::string Quoted(const std::string& note) {
  std::string q = note;
  for (auto& ch : q)
    if (ch == '"' || ch == '\n') ch = '\'';
  return "\"" + q + "\"";
}
}  // namespace

std::string EvalCsv(const std::vector<EvalRow>& rows) {
  std::string csv =
      "policy,mode,scenario,strategy,defenders,attackers,episodes,win_rate,win_low,win_high,"
      "loss_rate,mean_team_reward,std_team_reward,mean_interdictions,mean_length,seconds,note\n";
  for (const auto& r : rows) {
    const auto& x = r.result;
    csv += fmt::format(
        "{},{},{},{},{},{},{},{:.4f},{:.4f},{:.4f},{:.4f},{:.2f},{:.2f},{:.3f},{:.1f},{:.2f},{}\n",
        r.policy, r.mode, r.scenario.name, r.scenario.strategy, r.scenario.defenders,
        r.scenario.attackers, x.episodes, x.win_rate, r.win_low, r.win_high, x.loss_rate,
        x.mean_team_reward, x.std_team_reward, x.mean_interdictions, x.mean_length, r.seconds,
        Quoted(r.note));
  }
  return csv;
}

nlohmann::json EvalJsonRows(const std::vector<EvalRow>& rows) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& r : rows) {
    const auto& x = r.result;
    out.push_back({{"policy", r.policy},
                   {"mode", r.mode},
                   {"scenario", r.scenario.name},
                   {"strategy", r.scenario.strategy},
                   {"defenders", r.scenario.defenders},
                   {"attackers", r.scenario.attackers},
                   {"episodes", x.episodes},
                   {"win_rate", x.win_rate},
                   {"win_low", r.win_low},
                   {"win_high", r.win_high},
                   {"loss_rate", x.loss_rate},
                   {"mean_team_reward", x.mean_team_reward},
                   {"std_team_reward", x.std_team_reward},
                   {"mean_interdictions", x.mean_interdictions},
                   {"mean_length", x.mean_length},
                   {"seconds", r.seconds},
                   {"note", r.note}});
  }
  return out;
}

std::string EvalTable(const std::vector<EvalRow>& rows) {
  // Column widths from the content, so long policy / scenario names keep the table aligned.
  size_t wp = 6, wm = 4, ws = 8, wa = 9;
  for (const auto& r : rows) {
    wp = std::max(wp, r.policy.size());
    wm = std::max(wm, r.mode.size());
    ws = std::max(ws, r.scenario.name.size());
    wa = std::max(wa, r.scenario.strategy.size());
  }
  std::string out = fmt::format("{:<{}}  {:<{}}  {:<{}}  {:<{}}  {:>9}  {:>5}  {:>17}  {:>5}  "
                                "{:>9}  {:>7}  {:>6}\n",
                                "policy", wp, "mode", wm, "scenario", ws, "attackers", wa,
                                "D v A", "eps", "win [95% CI]", "loss", "team_rew", "interd",
                                "len");
  for (const auto& r : rows) {
    const std::string size = fmt::format("{}v{}", r.scenario.defenders, r.scenario.attackers);
    out += fmt::format("{:<{}}  {:<{}}  {:<{}}  {:<{}}  {:>9}  ", r.policy, wp, r.mode, wm,
                       r.scenario.name, ws, r.scenario.strategy, wa, size);
    if (!r.note.empty()) {
      out += "refused: " + r.note.substr(0, 90) + "\n";
      continue;
    }
    const auto& x = r.result;
    const std::string win = fmt::format("{:.2f} [{:.2f},{:.2f}]", x.win_rate, r.win_low, r.win_high);
    out += fmt::format("{:>5}  {:>17}  {:>5.2f}  {:>9.1f}  {:>7.2f}  {:>6.1f}\n", x.episodes, win,
                       x.loss_rate, x.mean_team_reward, x.mean_interdictions, x.mean_length);
  }
  return out;
}

}  // namespace counterswarm::eval
