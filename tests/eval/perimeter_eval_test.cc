#include "counterswarm/eval/perimeter_eval.h"

#include <string>

#include <gtest/gtest.h>

#include "counterswarm/common/check.h"

namespace counterswarm::eval {
namespace {

env::perimeter::PerimeterConfig Trained(int d, int a) {
  env::perimeter::PerimeterConfig c;
  c.num_defenders = d;
  c.num_attackers = a;
  return c;
}

TEST(PerimeterEval, ScenarioMatrixOfTheDefaults) {
  EvalPlan plan;
  plan.episodes = 40;
  const auto s = PerimeterScenarios(Trained(10, 10), plan);
  // 3 strategies + sizes {5, 20, 50} + 3 unequal + 5 radios.
  ASSERT_EQ(s.size(), 3u + 3u + 3u + 5u);
  EXPECT_EQ(s[0].name, "trained size");
  EXPECT_EQ(s[2].strategy, "swerve");
  EXPECT_EQ(s[3].defenders, 5);
  EXPECT_EQ(s[3].episodes, 40);
  EXPECT_EQ(s[4].defenders, 20);
  EXPECT_EQ(s[4].episodes, 40);  // <= 20 a side: all episodes
  EXPECT_EQ(s[5].episodes, 10);  // 50 v 50: a quarter (at least 10)
  EXPECT_EQ(s[6].attackers, 5);
  EXPECT_EQ(s[8].defenders, 20);
  EXPECT_EQ(s.back().radio, "pister_hack");
  // The trained size is not repeated among the sizes.
  plan.sizes = {10, 7};
  EXPECT_EQ(PerimeterScenarios(Trained(10, 10), plan).size(), 3u + 1u + 3u + 5u);
}

TEST(PerimeterEval, BadPlansAreRefusedBeforeAnyEpisode) {
  EvalPlan plan;
  plan.sizes = {5, 0};
  try {
    plan.Validate();
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("--sizes"), std::string::npos);
  }
  plan = EvalPlan{};
  plan.radios = {"warp_drive"};
  EXPECT_THROW(PerimeterScenarios(Trained(4, 4), plan), Error);
  plan = EvalPlan{};
  plan.episodes = 0;
  EXPECT_THROW(plan.Validate(), Error);
}

TEST(PerimeterEval, ScenarioConfigCapsBigSwarmsAndAppliesTheRadio) {
  const auto base = Trained(10, 10);
  EvalScenario big{"swarm size", "straight", 100, 100, "", 3};
  auto c = ScenarioConfig(base, big, 32);
  EXPECT_EQ(c.observation.max_mates, 32);
  EXPECT_EQ(c.observation.max_foes, 32);
  EvalScenario radio{"radio disk:3", "straight", 10, 10, "disk:3", 3};
  c = ScenarioConfig(base, radio, 32);
  EXPECT_TRUE(c.observation.radio_mates);
  EXPECT_EQ(c.observation.max_mates, 0);
}

TEST(PerimeterEval, RowsCarryModesIntervalsAndRefusals) {
  EvalPlan plan;
  plan.episodes = 6;
  plan.sizes = {};
  plan.radios = {"disk:3"};
  plan.seed = 3;
  // The "learned" policy is the greedy baseline in deterministic mode; sampled refuses.
  const auto rows = RunPerimeterEval(
      Trained(3, 3), plan, "toy",
      [](const std::string& mode) -> env::perimeter::PerimeterPolicy {
        if (mode == "sampled") throw Error("toy cannot sample");
        return baselines::MakeBaselinePolicy("greedy");
      },
      false);
  // 7 scenarios (3 strategies, 3 unequal, 1 radio); baselines skip the radio row.
  ASSERT_EQ(rows.size(), 6u * (2 + 3) + 2u);
  EXPECT_EQ(rows[0].mode, "deterministic");
  EXPECT_EQ(rows[1].mode, "sampled");
  EXPECT_NE(rows[1].note.find("toy cannot sample"), std::string::npos);
  EXPECT_EQ(rows[2].mode, "baseline");
  EXPECT_EQ(rows[3].policy, "greedy");
  // Same policy, same seeds: the deterministic toy row equals the greedy baseline row.
  EXPECT_EQ(rows[0].result.win_rate, rows[3].result.win_rate);
  EXPECT_EQ(rows[0].result.mean_team_reward, rows[3].result.mean_team_reward);
  const auto& r = rows[0];
  EXPECT_LE(r.win_low, r.result.win_rate);
  EXPECT_GE(r.win_high, r.result.win_rate);
  EXPECT_LT(r.win_high - r.win_low, 1.0);
  const std::string csv = EvalCsv(rows);
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "policy,mode,scenario,strategy,defenders,attackers,episodes,win_rate,win_low,"
            "win_high,loss_rate,mean_team_reward,std_team_reward,mean_interdictions,mean_length,"
            "seconds,note");
  const std::string table = EvalTable(rows);
  EXPECT_NE(table.find("refused: toy cannot sample"), std::string::npos) << table;
  EXPECT_NE(table.find("win [95% CI]"), std::string::npos);
  EXPECT_EQ(EvalJsonRows(rows).size(), rows.size());
  EXPECT_EQ(EvalJsonRows(rows)[0]["mode"], "deterministic");
}

}  // namespace
}  // namespace counterswarm::eval
