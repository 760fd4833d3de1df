// The evaluation matrix of trained perimeter defenders (`counterswarm perimeter eval`), as
// library code the CLI, the report and the bindings share: scenarios (the trained size
// against every attacker strategy, other swarm sizes, unequal sides, radio models), each
// played by the learned policy (deterministic mean action and sampled), and by the
// baselines; results with 95 % Wilson intervals on win rates; eval.csv / eval.json and the
// printed table. Policies come in as env::perimeter::PerimeterPolicy, so this module needs
// no libtorch.
//
// eval.csv columns (docs/ppo.md): policy, mode, scenario, strategy, defenders, attackers,
// episodes, win_rate, win_low, win_high, loss_rate, mean_team_reward, std_team_reward,
// mean_interdictions, mean_length, seconds, note. mode = deterministic | sampled | baseline.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "counterswarm/baselines/perimeter_baselines.h"
#include "counterswarm/env/perimeter/perimeter_config.h"
#include "counterswarm/env/perimeter/perimeter_replay.h"

namespace counterswarm::eval {

/// What to evaluate (the eval verb's options).
struct EvalPlan {
  int episodes = 100;         // per scenario at <= 20 agents a side (fewer for bigger swarms)
  uint64_t seed = 12345;      // episode k of a scenario resets from Rng(seed, k)
  // Other N v N sizes. 100 v 100 (about 25 s more) and 1000 v 1000 (about a minute) are
  // opt-in (--sizes 5,20,50,100,1000) so that the default eval stays well under a minute.
  std::vector<int> sizes = {5, 20, 50};
  int max_set = 32;           // k-nearest cap on each observed set above this many agents
  std::vector<std::string> radios = {"full", "disk:3", "disk:10", "friis_lower", "pister_hack"};
  bool baselines = true;      // random / greedy / hungarian rows
  bool sampled = true;        // rows of the sampled (stochastic) policy

  /// Throws Error naming the option for values that cannot run (sizes < 1, episodes < 1,
  /// max_set < 0, bad radio specs), before any episode is played.
  void Validate() const;
};

struct EvalScenario {
  std::string name;      // "trained size", "swarm size", "unequal", "radio <spec>"
  std::string strategy;  // attackers
  int defenders = 0, attackers = 0;
  std::string radio;     // comms spec; empty = the trained config's teammate sensing
  int episodes = 0;      // episodes this scenario plays
};

/// The scenarios of `plan` for a policy trained on `trained`.
std::vector<EvalScenario> PerimeterScenarios(const env::perimeter::PerimeterConfig& trained,
                                             const EvalPlan& plan);

/// The arena config of one scenario (sizes capped by plan.max_set, radio applied).
env::perimeter::PerimeterConfig ScenarioConfig(const env::perimeter::PerimeterConfig& trained,
                                               const EvalScenario& scenario, int max_set);

struct EvalRow {
  std::string policy;  // embedding kind or baseline name
  std::string mode;    // deterministic | sampled | baseline
  EvalScenario scenario;
  baselines::EvalResult result;
  double win_low = 0, win_high = 1;  // 95 % Wilson interval of win_rate
  double seconds = 0;
  std::string note;    // why a row was refused (empty when it ran)
};

/// The learned policy in a mode ("deterministic" or "sampled"), made fresh per scenario.
using LearnedPolicyFactory = std::function<env::perimeter::PerimeterPolicy(const std::string& mode)>;

/// Plays every scenario of `plan`; `policy_name` labels the learned rows. A scenario a
/// policy cannot play (e.g. concat at another size) becomes a row with a note. Shows a
/// progress line weighted by each scenario's cost when `show_progress`.
std::vector<EvalRow> RunPerimeterEval(const env::perimeter::PerimeterConfig& trained,
                                      const EvalPlan& plan, const std::string& policy_name,
                                      const LearnedPolicyFactory& learned, bool show_progress);

/// eval.csv text (header + one line per row).
std::string EvalCsv(const std::vector<EvalRow>& rows);
/// The "rows" array of eval.json.
nlohmann::json EvalJsonRows(const std::vector<EvalRow>& rows);
/// The printed table: aligned columns, the mode of every row, win rates with intervals.
std::string EvalTable(const std::vector<EvalRow>& rows);

}  // namespace counterswarm::eval
