#include "counterswarm/env/formation/formation_grid.h"

#include <cmath>
#include <sstream>

#include <gtest/gtest.h>

namespace counterswarm::env::formation {
namespace {

TEST(Summarize, KnownValues) {
  const Stats s = Summarize({4, 1, 3, 2});
  EXPECT_EQ(s.count, 4);
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  EXPECT_DOUBLE_EQ(s.median, 2.5);
  EXPECT_NEAR(s.std, std::sqrt(5.0 / 3.0), 1e-12);
  EXPECT_DOUBLE_EQ(Summarize({5, 1, 9}).median, 5);
  EXPECT_DOUBLE_EQ(Summarize({7}).std, 0);
  EXPECT_TRUE(std::isnan(Summarize({}).mean));
}

GridSpec SmallGrid() {
  GridSpec g;
  g.radios = comms::ParseRadioSpecList("full,disk:3,pister_hack");
  g.agents = {10, 20};
  g.trials = 4;
  g.seed = 5;
  return g;
}

TEST(FormationGrid, IndependentOfThreadCount) {
  ThreadPool one(1), two(2);
  const auto a = RunGrid(SmallGrid(), &one), b = RunGrid(SmallGrid(), &two);
  ASSERT_EQ(a.size(), 6u);
  ASSERT_EQ(a.size(), b.size());
  for (size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].model, b[k].model);
    EXPECT_EQ(a[k].agents, b[k].agents);
    EXPECT_EQ(a[k].converged, b[k].converged);
    EXPECT_EQ(a[k].rounds_capped_mean, b[k].rounds_capped_mean);
    EXPECT_EQ(a[k].ols_residual.mean, b[k].ols_residual.mean);
    EXPECT_EQ(a[k].orth_residual.median, b[k].orth_residual.median);
    EXPECT_EQ(a[k].in_degree_mean, b[k].in_degree_mean);
  }
  EXPECT_EQ(a[0].model, "full");
  EXPECT_EQ(a[1].agents, 20);
  EXPECT_EQ(a[2].model, "disk:3");
}

TEST(FormationGrid, CellMatchesIndividualTrials) {
  GridSpec g = SmallGrid();
  g.radios.resize(1);
  g.agents = {15};
  ThreadPool pool(2);
  const auto cells = RunGrid(g, &pool);
  std::vector<double> res;
  for (int t = 0; t < g.trials; ++t) {
    FormationConfig c;
    c.agents = 15;
    res.push_back(FormationSim(c, TrialSeed(g.seed, 15, t)).Run().ols_residual);
  }
  EXPECT_DOUBLE_EQ(cells[0].ols_residual.mean, Summarize(res).mean);
}

TEST(FormationGrid, NonConvergedCountedSeparately) {
  GridSpec g = SmallGrid();
  g.base.max_rounds = 3;  // far too few
  const auto cells = RunGrid(g, nullptr);
  for (const auto& c : cells) {
    EXPECT_EQ(c.not_converged, 4) << c.model;
    EXPECT_EQ(c.converged, 0);
    EXPECT_EQ(c.rounds.count, 0);
    EXPECT_TRUE(std::isnan(c.rounds.mean));
    EXPECT_DOUBLE_EQ(c.rounds_capped_mean, 3);
    EXPECT_TRUE(std::isnan(c.ols_residual_converged_mean));
    EXPECT_FALSE(std::isnan(c.ols_residual_not_converged_mean));
  }
  const std::string csv = GridCsv(cells);
  std::istringstream in(csv);
  std::string line;
  int lines = 0;
  while (std::getline(in, line)) ++lines;
  EXPECT_EQ(lines, 7);
  EXPECT_EQ(csv.rfind("model,agents,trials,converged,not_converged,", 0), 0u);
  EXPECT_NE(csv.find("\ndisk:3,20,4,0,4,nan,nan,nan,3,"), std::string::npos);
}

TEST(FormationGrid, BadInput) {
  GridSpec g = SmallGrid();
  g.agents = {10, 1};
  EXPECT_THROW(RunGrid(g, nullptr), Error);
  g = SmallGrid();
  g.trials = 0;
  EXPECT_THROW(RunGrid(g, nullptr), Error);
  g = SmallGrid();
  g.radios.clear();
  EXPECT_THROW(RunGrid(g, nullptr), Error);
  EXPECT_NE(TrialSeed(1, 10, 0), TrialSeed(1, 10, 1));
  EXPECT_NE(TrialSeed(1, 10, 0), TrialSeed(1, 20, 0));
}

}  // namespace
}  // namespace counterswarm::env::formation
