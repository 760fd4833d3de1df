#include "counterswarm/env/formation/formation_grid.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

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

// A cell in which some trials converge and some do not: max_rounds is set between the
// fastest and the slowest trial. Each statistic must come from the right trials (rounds:
// converged ones only; rounds_capped_mean: all, the others counted as max_rounds; the
// residual split by outcome), and the CSV row must carry them in the documented columns.
TEST(FormationGrid, MixedCellSplitsConvergedFromNotConverged) {
  GridSpec g;
  g.radios = comms::ParseRadioSpecList("full");
  g.agents = {20};
  g.trials = 8;
  g.seed = 5;
  FormationConfig c = g.base;
  c.agents = 20;
  c.radio = g.radios[0];
  // Rounds each trial needs without a tight cap.
  std::vector<int> needed;
  for (int t = 0; t < g.trials; ++t) {
    const FormationResult r = FormationSim(c, TrialSeed(g.seed, 20, t)).Run();
    ASSERT_TRUE(r.converged) << "trial " << t;
    needed.push_back(r.rounds);
  }
  std::vector<int> sorted = needed;
  std::sort(sorted.begin(), sorted.end());
  const int cap = sorted[g.trials / 2 - 1];
  ASSERT_LT(cap, sorted.back()) << "every trial needs the same rounds: no mixed cell";
  g.base.max_rounds = cap;
  c.max_rounds = cap;

  // What the cell must report, from the trials run one by one under the cap.
  int converged = 0;
  std::vector<double> rounds, capped, ols_c, ols_nc;
  for (int t = 0; t < g.trials; ++t) {
    const FormationResult r = FormationSim(c, TrialSeed(g.seed, 20, t)).Run();
    EXPECT_EQ(r.converged, needed[t] <= cap) << "trial " << t;
    converged += r.converged;
    if (r.converged) rounds.push_back(r.rounds);
    capped.push_back(r.converged ? r.rounds : cap);
    (r.converged ? ols_c : ols_nc).push_back(r.ols_residual);
  }
  ASSERT_GT(converged, 0);
  ASSERT_LT(converged, g.trials);
  auto mean = [](const std::vector<double>& v) {
    double sum = 0;
    for (double x : v) sum += x;
    return sum / static_cast<double>(v.size());
  };

  const auto cells = RunGrid(g, nullptr);
  ASSERT_EQ(cells.size(), 1u);
  const CellStats& cell = cells[0];
  EXPECT_EQ(cell.trials, g.trials);
  EXPECT_EQ(cell.converged, converged);
  EXPECT_EQ(cell.not_converged, g.trials - converged);
  EXPECT_EQ(cell.rounds.count, converged);
  EXPECT_DOUBLE_EQ(cell.rounds.mean, Summarize(rounds).mean);
  EXPECT_DOUBLE_EQ(cell.rounds.median, Summarize(rounds).median);
  EXPECT_DOUBLE_EQ(cell.rounds_capped_mean, mean(capped));
  EXPECT_GE(cell.rounds_capped_mean, cell.rounds.mean);  // capped trials count as max_rounds
  EXPECT_DOUBLE_EQ(cell.ols_residual_converged_mean, mean(ols_c));
  EXPECT_DOUBLE_EQ(cell.ols_residual_not_converged_mean, mean(ols_nc));

  // The CSV row, column by column (by header name).
  std::istringstream in(GridCsv(cells));
  std::string header, row, extra;
  ASSERT_TRUE(std::getline(in, header));
  ASSERT_TRUE(std::getline(in, row));
  EXPECT_FALSE(std::getline(in, extra));
  auto split = [](const std::string& line) {
    std::vector<std::string> out;
    std::stringstream ss(line);
    std::string f;
    while (std::getline(ss, f, ',')) out.push_back(f);
    return out;
  };
  const auto names = split(header), values = split(row);
  ASSERT_EQ(names.size(), values.size());
  auto column = [&](const std::string& name) -> std::string {
    for (size_t k = 0; k < names.size(); ++k)
      if (names[k] == name) return values[k];
    ADD_FAILURE() << "no column " << name << " in " << header;
    return "";
  };
  auto number = [&](const std::string& name) { return std::stod(column(name)); };
  EXPECT_EQ(column("model"), "full");
  EXPECT_EQ(column("agents"), "20");
  EXPECT_EQ(column("trials"), "8");
  EXPECT_EQ(column("converged"), std::to_string(converged));
  EXPECT_EQ(column("not_converged"), std::to_string(g.trials - converged));
  EXPECT_NEAR(number("rounds_mean"), Summarize(rounds).mean, 1e-6);
  EXPECT_NEAR(number("rounds_median"), Summarize(rounds).median, 1e-6);
  EXPECT_NEAR(number("rounds_capped_mean"), mean(capped), 1e-6);
  EXPECT_NEAR(number("ols_residual_converged_mean"), mean(ols_c), 1e-6 * (1 + mean(ols_c)));
  EXPECT_NEAR(number("ols_residual_not_converged_mean"), mean(ols_nc),
              1e-6 * (1 + mean(ols_nc)));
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
