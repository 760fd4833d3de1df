// The trainer loop on a scripted algorithm whose every number is known: metrics by column
// name, checkpoints (latest + periodic), and exact resumes whichever write a kill hit.
#include "counterswarm/rl/core/trainer.h"

#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "counterswarm/common/check.h"
#include "counterswarm/io/atomic_file.h"
#include "support/temp_dir.h"

namespace counterswarm::rl {
namespace {

// 100 env steps per iteration; one episode per iteration with team reward = -iteration and
// extra[0] = 2·iteration; its single metric "loss" = 1 / (iteration + 1).
class Scripted final : public Algorithm {
 public:
  std::vector<std::string> MetricColumns() const override { return {"loss"}; }
  IterationInfo Iterate(io::MetricsRow* row) override {
    ++iteration_;
    env_steps_ += 100;
    env::EpisodeStats e;
    e.team_reward = -static_cast<double>(iteration_);
    e.length = 10;
    e.win = iteration_ % 2 == 0;
    e.extra[0] = 2.0 * iteration_;
    finished_.emplace_back(env_steps_, e);
    row->Set("loss", 1.0 / (iteration_ + 1));
    return {100, 200, 0.0, 0.0};
  }
  int64_t env_steps() const override { return env_steps_; }
  int64_t agent_steps() const override { return 2 * env_steps_; }
  int64_t iteration() const override { return iteration_; }
  int64_t episodes() const override { return iteration_; }
  std::vector<std::pair<int64_t, env::EpisodeStats>> TakeFinishedEpisodes() override {
    auto out = std::move(finished_);
    finished_.clear();
    return out;
  }
  void SaveTo(io::Checkpoint* c) const override { c->Set("scripted", std::to_string(iteration_)); }
  void LoadFrom(const io::Checkpoint& c, const std::string& what) override {
    iteration_ = std::stoll(c.Get("scripted", what));
    env_steps_ = 100 * iteration_;
  }

 private:
  int64_t iteration_ = 0, env_steps_ = 0;
  std::vector<std::pair<int64_t, env::EpisodeStats>> finished_;
};

TrainerOptions Options(int64_t total) {
  TrainerOptions o;
  o.label = "test";
  o.checkpoint_kind = "scripted";
  o.total_env_steps = total;
  o.log_interval_env_steps = 100;
  o.checkpoint_interval_env_steps = 200;
  o.metrics_window_env_steps = 150;  // the latest 2 episodes
  o.episode_stats = {"hits"};
  o.show_progress = false;
  return o;
}

std::vector<std::string> Lines(const std::filesystem::path& p) {
  std::vector<std::string> out;
  std::string text = io::ReadFile(p), line;
  for (char c : text) {
    if (c == '\n') {
      out.push_back(line);
      line.clear();
    } else {
      line += c;
    }
  }
  return out;
}

TEST(Trainer, ColumnsAreTheLoopsThenTheEnvsThenTheAlgorithms) {
  EXPECT_EQ(TrainerColumns(Options(1), {"loss"}),
            (std::vector<std::string>{"env_steps", "agent_steps", "iteration", "episodes",
                                      "team_reward", "win_rate", "loss_rate", "hits",
                                      "episode_length", "window_episodes", "loss",
                                      "env_steps_per_s", "agent_steps_per_s", "rollout_s",
                                      "update_s", "wall_s"}));
}

TEST(Trainer, WritesRowsByNameAndCheckpoints) {
  testing::TempDir dir;
  Scripted algo;
  const TrainSummary s = RunTrainer(algo, Options(400), dir.path(), nullptr);
  EXPECT_EQ(s.env_steps, 400);
  const auto table = io::ReadMetricsCsv(dir.path() / "metrics.csv");
  ASSERT_EQ(table.rows.size(), 4u);
  const auto& last = table.rows[3];
  EXPECT_EQ(last[table.Column("env_steps")], 400);
  EXPECT_EQ(last[table.Column("agent_steps")], 800);
  EXPECT_EQ(last[table.Column("window_episodes")], 2);       // episodes at 300 and 400
  EXPECT_EQ(last[table.Column("team_reward")], -3.5);        // mean of -3 and -4
  EXPECT_EQ(last[table.Column("hits")], 7);                  // mean of 6 and 8
  EXPECT_EQ(last[table.Column("win_rate")], 0.5);
  EXPECT_DOUBLE_EQ(last[table.Column("loss")], 1.0 / 5);
  EXPECT_EQ(s.final_team_reward, -3.5);
  for (const char* f : {"latest.ckpt", "step_000000200.ckpt", "step_000000400.ckpt"})
    EXPECT_TRUE(std::filesystem::exists(dir.path() / "checkpoints" / f)) << f;
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "checkpoints" / "step_000000100.ckpt"));
  EXPECT_EQ(io::ReadCheckpoint(LatestCheckpoint(dir.path()), "scripted").Get("scripted", "x"), "4");
}

// A run of 300 steps is interrupted; `damage` simulates where the kill hit; the resumed run
// to 500 must leave exactly the rows of an uninterrupted run's first 300 steps, then more.
void ResumeAfter(void (*damage)(const std::filesystem::path& metrics)) {
  testing::TempDir dir;
  {
    Scripted algo;
    RunTrainer(algo, Options(300), dir.path(), nullptr);
  }
  const auto metrics = dir.path() / "metrics.csv";
  const std::vector<std::string> before = Lines(metrics);
  ASSERT_EQ(before.size(), 4u);  // header + 3 rows
  damage(metrics);
  Scripted algo;
  EXPECT_THROW(CheckRunDirectory(dir.path(), false), Error);
  EXPECT_NO_THROW(CheckRunDirectory(dir.path(), true));
  const TrainerState state = ResumeTrainer(algo, Options(500), dir.path());
  EXPECT_EQ(state.env_steps, 300);
  EXPECT_EQ(state.metrics_line, before[3]);
  RunTrainer(algo, Options(500), dir.path(), &state);
  const std::vector<std::string> after = Lines(metrics);
  ASSERT_EQ(after.size(), 6u);
  for (size_t i = 0; i < before.size(); ++i) EXPECT_EQ(after[i], before[i]) << i;
  const auto table = io::ReadMetricsCsv(metrics);
  EXPECT_EQ(table.rows[3][0], 400);
  EXPECT_EQ(table.rows[4][0], 500);
}

TEST(Trainer, ResumeDropsARowWrittenAfterTheCheckpoint) {
  ResumeAfter([](const std::filesystem::path& m) {
    io::AtomicWriteFile(m, io::ReadFile(m) + "400,800,4,4,-4,1,0,8,10,1,0.2,1,1,0,0,9\n");
  });
}

TEST(Trainer, ResumeRestoresTheRowOfTheCheckpointWhenTheKillCameFirst) {
  ResumeAfter([](const std::filesystem::path& m) {
    std::string text = io::ReadFile(m);
    text.pop_back();
    io::AtomicWriteFile(m, text.substr(0, text.rfind('\n') + 1));  // the last row is lost
  });
}

TEST(Trainer, RefusesToOverwriteOrToResumeNothing) {
  testing::TempDir dir;
  EXPECT_NO_THROW(CheckRunDirectory(dir.path(), false));
  try {
    CheckRunDirectory(dir.path(), true);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("nothing to resume"), std::string::npos);
  }
  Scripted algo;
  EXPECT_THROW(ResumeTrainer(algo, Options(100), dir.path()), Error);
  TrainerOptions bad = Options(100);
  bad.log_interval_env_steps = 0;
  EXPECT_THROW(RunTrainer(algo, bad, dir.path(), nullptr), Error);
}

}  // namespace
}  // namespace counterswarm::rl
