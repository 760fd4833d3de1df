#include "counterswarm/eval/learning_curves.h"

#include <string>

#include <fmt/format.h>

#include <gtest/gtest.h>

#include "counterswarm/common/check.h"
#include "counterswarm/io/atomic_file.h"
#include "support/temp_dir.h"

namespace counterswarm::eval {
namespace {

namespace fs = std::filesystem;

// A run directory with a config.toml and a metrics.csv of `rewards` at 100-step intervals.
void FakeRun(const fs::path& dir, const std::string& kind, int seed,
             const std::vector<double>& rewards) {
  io::AtomicWriteFile(dir / "config.toml",
                      fmt::format("[model]\nembedding = \"{}\"\n[run]\nseed = {}\n[env]\n"
                                  "num_defenders = 10\nnum_attackers = 10\n",
                                  kind, seed));
  std::string csv = "env_steps,team_reward,win_rate,interdictions,wall_s\n";
  for (size_t i = 0; i < rewards.size(); ++i)
    csv += fmt::format("{},{},0.5,3,{}\n", 100 * (i + 1), rewards[i], i + 1);
  io::AtomicWriteFile(dir / "metrics.csv", csv);
}

TEST(LearningCurves, RunFiguresFromTheMetrics) {
  testing::TempDir dir;
  // 10 rows: the last 10 % of env steps (>= 900) are the rows at 900 and 1000.
  FakeRun(dir.path() / "a", "mean", 2, {0, 1, 2, 3, 4, 50, 6, 7, 8, 9});
  const RunCurve c = ReadRunCurve(dir.path() / "a");
  EXPECT_EQ(c.embedding, "mean");
  EXPECT_EQ(c.seed, 2u);
  EXPECT_EQ(c.defenders, 10);
  EXPECT_EQ(c.final_team_reward, 9);
  EXPECT_EQ(c.last10pct_team_reward, 8.5);
  EXPECT_EQ(c.best_team_reward, 50);
  EXPECT_EQ(c.wall_s, 10);
}

TEST(LearningCurves, SummaryHasRunRowsAndMeanRowsWithTheirOwnColumns) {
  testing::TempDir dir;
  const fs::path runs = dir.path() / "runs", out = dir.path() / "out";
  FakeRun(runs / "mean-s1", "mean", 1, {0, 10});
  FakeRun(runs / "mean-s2", "mean", 2, {0, 30});
  FakeRun(runs / "concat-s1", "concat", 1, {0, -5});
  const std::string csv = WriteCurvesSummary(runs, out, "t");
  EXPECT_NE(csv.find("kind,run,embedding,seed,seeds,defenders,attackers,env_steps,"
                     "final_team_reward,last10pct_team_reward,min_last10pct,max_last10pct,"),
            std::string::npos);
  EXPECT_NE(csv.find("run,mean-s2,mean,2,1,10,10,200,30.0,30.0,,,30.0,"), std::string::npos) << csv;
  EXPECT_NE(csv.find("mean,,mean,,2,10,10,,,20.0,10.0,30.0,"), std::string::npos) << csv;
  EXPECT_NE(csv.find("mean,,concat,,1,10,10,,,-5.0,-5.0,-5.0,"), std::string::npos) << csv;
  for (const char* f : {"summary.csv", "curves.svg", "curves_mean.svg", "mean-s1.metrics.csv"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  EXPECT_NE(io::ReadFile(out / "curves_mean.svg").find("<svg"), std::string::npos);
}

TEST(LearningCurves, ASingleRunIsAcceptedAndAnEmptyFolderRefused) {
  testing::TempDir dir;
  FakeRun(dir.path() / "only", "attention", 3, {1, 2, 3});
  EXPECT_EQ(FindRuns(dir.path() / "only").size(), 1u);
  EXPECT_EQ(FindRuns(dir.path()).size(), 1u);
  fs::create_directories(dir.path() / "empty");
  try {
    FindRuns(dir.path() / "empty");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("no run directories"), std::string::npos);
  }
  EXPECT_THROW(FindRuns(dir.path() / "missing"), Error);
}

}  // namespace
}  // namespace counterswarm::eval
