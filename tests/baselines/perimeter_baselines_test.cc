#include "counterswarm/baselines/perimeter_baselines.h"

#include <algorithm>
#include <cmath>
#include <tuple>

#include <gtest/gtest.h>

namespace counterswarm::baselines {
namespace {

using env::perimeter::PerimeterArena;
using env::perimeter::PerimeterConfig;

TEST(PerimeterBaselines, GreedyBeatsRandomClearly) {
  PerimeterConfig c;
  const EvalResult random = EvaluatePolicy(c, 200, 1, MakeBaselinePolicy("random", 1));
  const EvalResult greedy = EvaluatePolicy(c, 200, 1, MakeBaselinePolicy("greedy"));
  EXPECT_LT(random.win_rate, 0.10);  // calibrated: random defenders lose nearly always
  EXPECT_GT(greedy.win_rate, 0.80);  // and greedy wins most of the time
  EXPECT_GT(greedy.mean_team_reward, random.mean_team_reward + 1000);
  EXPECT_GT(greedy.mean_interdictions, random.mean_interdictions + 5);
  EXPECT_NEAR(greedy.win_rate + greedy.loss_rate, 1.0, 1e-12);  // straight: no truncation
}

TEST(PerimeterBaselines, HungarianAtLeastAsGoodAsGreedyOnSpread) {
  PerimeterConfig c;
  c.attackers.strategy = "spread";
  const EvalResult greedy = EvaluatePolicy(c, 100, 3, MakeBaselinePolicy("greedy"));
  const EvalResult hung = EvaluatePolicy(c, 100, 3, MakeBaselinePolicy("hungarian"));
  EXPECT_GE(hung.win_rate, greedy.win_rate);
  EXPECT_GT(hung.win_rate, 0.9);
}

TEST(PerimeterBaselines, GreedyTakesDistinctTargetsAndFliesAtFullSpeed) {
  PerimeterConfig c;
  c.num_defenders = 2;
  c.num_attackers = 2;
  PerimeterArena a(c);
  Rng rng(1);
  a.Reset(rng);
  a.SetDefender(0, 0.f, 0.f);
  a.SetDefender(1, 0.f, 1.f);
  a.SetAttacker(0, 10.f, 0.f);
  a.SetAttacker(1, 10.f, 3.f);
  float act[4];
  GreedyDefenders(a, act);
  // Closest pair first: defender 1 ↔ attacker 1 (dist √(100+4)), then defender 0 ↔ attacker 0.
  EXPECT_NEAR(act[0], 1.f, 1e-6);
  EXPECT_NEAR(act[1], 0.f, 1e-6);
  EXPECT_NEAR(std::hypot(act[2], act[3]), 1.f, 1e-6);
  EXPECT_GT(act[3], 0.f);
}

TEST(PerimeterBaselines, HungarianAimsAtTheInterceptionPoint) {
  PerimeterConfig c;
  c.num_defenders = 1;
  c.num_attackers = 1;
  PerimeterArena a(c);
  Rng rng(1);
  a.Reset(rng);
  a.SetDefender(0, 0.f, 5.f);
  a.SetAttacker(0, 10.f, 0.f);  // flies at (0, 0) at 1 m/s; equal speeds
  float act[2];
  HungarianDefenders(a, act);
  // Intercept on the x-axis at x with (10 − x) = √(x² + 25) → x = 3.75.
  const double ex = 3.75, ey = -5.0, n = std::hypot(ex, ey);
  EXPECT_NEAR(act[0], ex / n, 1e-5);
  EXPECT_NEAR(act[1], ey / n, 1e-5);
}

TEST(PerimeterBaselines, SpareDefendersBackUpAndNoAttackersMeansRest) {
  PerimeterConfig c;
  c.num_defenders = 3;
  c.num_attackers = 1;
  PerimeterArena a(c);
  Rng rng(1);
  a.Reset(rng);
  float act[6];
  for (auto* f : {&GreedyDefenders, &HungarianDefenders}) {
    f(a, act);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(std::hypot(act[2 * i], act[2 * i + 1]), 1.f, 1e-5);
  }
  a.SetAttacker(0, 30.f, 0.f, false);
  for (auto* f : {&GreedyDefenders, &HungarianDefenders}) {
    f(a, act);
    for (float x : act) EXPECT_EQ(x, 0.f);
  }
}

TEST(PerimeterBaselines, EvaluationIsSeededAndValidated) {
  PerimeterConfig c;
  const EvalResult a = EvaluatePolicy(c, 20, 4, MakeBaselinePolicy("random", 9));
  const EvalResult b = EvaluatePolicy(c, 20, 4, MakeBaselinePolicy("random", 9));
  EXPECT_EQ(a.mean_team_reward, b.mean_team_reward);
  EXPECT_EQ(a.mean_length, b.mean_length);
  EXPECT_THROW(EvaluatePolicy(c, 0, 1, MakeBaselinePolicy("greedy")), Error);
  EXPECT_THROW(MakeBaselinePolicy("oracle"), Error);
  EXPECT_EQ(BaselineNames().size(), 3u);
}

TEST(PerimeterBaselines, TeamRewardMatchesTheThesisScale) {
  // A clean greedy win at 10 v 10 ≈ +1050 minus the tick penalty; random ≈ −1000.
  PerimeterConfig c;
  const EvalResult g = EvaluatePolicy(c, 50, 2, MakeBaselinePolicy("greedy"));
  EXPECT_GT(g.mean_team_reward, 1000);
  EXPECT_LT(g.mean_team_reward, 1050);
  const EvalResult r = EvaluatePolicy(c, 50, 2, MakeBaselinePolicy("random", 2));
  EXPECT_LT(r.mean_team_reward, -700);
}

// Reference greedy: sort every (d2, defender, attacker) pair, take closest-first.
std::vector<int> ReferenceGreedyTargets(const PerimeterArena& a) {
  struct P {
    float d2;
    int i, j;
  };
  std::vector<P> pairs;
  for (int i = 0; i < a.num_defenders(); ++i)
    for (int j = 0; j < a.num_attackers(); ++j) {
      if (!a.attacker_alive()[j]) continue;
      const float dx = a.attacker_x()[j] - a.defender_x()[i];
      const float dy = a.attacker_y()[j] - a.defender_y()[i];
      pairs.push_back({dx * dx + dy * dy, i, j});
    }
  std::sort(pairs.begin(), pairs.end(), [](const P& x, const P& y) {
    return std::tie(x.d2, x.i, x.j) < std::tie(y.d2, y.i, y.j);
  });
  std::vector<int> t(a.num_defenders(), -1);
  std::vector<int> used(a.num_attackers(), 0);
  for (const P& p : pairs) {
    if (t[p.i] >= 0 || used[p.j]) continue;
    t[p.i] = p.j;
    used[p.j] = 1;
  }
  return t;
}

TEST(PerimeterBaselines, GreedyHeapEqualsSortedPairMatching) {
  for (int trial = 0; trial < 30; ++trial) {
    PerimeterConfig c;
    c.num_defenders = 3 + trial % 17;
    c.num_attackers = 2 + (trial * 7) % 19;
    PerimeterArena a(c);
    Rng rng(trial);
    a.Reset(rng);
    for (int j = 0; j < c.num_attackers; ++j)
      a.SetAttacker(j, static_cast<float>(rng.Uniform(-10, 10)),
                    static_cast<float>(rng.Uniform(-10, 10)), rng.Bernoulli(0.8));
    const std::vector<int> want = ReferenceGreedyTargets(a);
    std::vector<float> act(2 * c.num_defenders);
    GreedyDefenders(a, act.data());
    for (int i = 0; i < c.num_defenders; ++i) {
      if (want[i] < 0) continue;  // spare: backs up on its nearest (not checked here)
      const float dx = a.attacker_x()[want[i]] - a.defender_x()[i];
      const float dy = a.attacker_y()[want[i]] - a.defender_y()[i];
      const float n = std::max(std::hypot(dx, dy), static_cast<float>(c.StepLength()));
      EXPECT_NEAR(act[2 * i], dx / n, 1e-5) << trial << " defender " << i;
      EXPECT_NEAR(act[2 * i + 1], dy / n, 1e-5) << trial << " defender " << i;
    }
  }
}

}  // namespace
}  // namespace counterswarm::baselines
