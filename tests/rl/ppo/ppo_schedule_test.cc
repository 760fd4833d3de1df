// PS-PPO pieces the trainer loop relies on: the truncation bootstrap r_T += γ·V(s_T) from
// the batch's final observation, and the step-size schedule across --resume.
#include <cmath>
#include <filesystem>

#include <gtest/gtest.h>

#include "support/temp_dir.h"
#include "counterswarm/io/metrics_csv.h"
#include "counterswarm/rl/ppo/perimeter_ppo.h"

namespace counterswarm::rl::ppo {
namespace {

TrainConfig Tiny() {
  TrainConfig c;
  c.env.num_defenders = 2;
  c.env.num_attackers = 2;
  c.model.embedding.kind = "mean";
  c.model.embedding.hidden = 16;
  c.model.embedding.set_dim = 8;
  c.ppo.num_envs = 4;
  c.ppo.rollout_steps = 8;
  c.ppo.minibatch_size = 32;
  c.run.torch_threads = 1;
  return c;
}

TEST(PerimeterPpo, TruncatedEpisodesBootstrapGammaTimesTheValueOfTheFinalObservation) {
  // Every episode is cut by the time limit after 3 ticks (the attackers are far away), so
  // ticks 2 and 5 of the 8-tick rollout truncate every arena. With the bootstrap, the
  // learned reward of those ticks is r·scale + γ·V(s_T); without it, r·scale alone; every
  // other tick is the same in both runs (same seed, same policy before the update).
  TrainConfig c = Tiny();
  c.env.max_ticks = 3;
  c.ppo.centralized_critic = false;  // V(s_T) from the observation alone
  TrainConfig off = c;
  off.ppo.bootstrap_truncated = false;
  PerimeterPpo with(c), without(off);
  with.Iterate();
  without.Iterate();
  torch::NoGradGuard no_grad;
  const auto dr = (with.rollout_rewards() - without.rollout_rewards()).abs();  // (T × E·D)
  const auto done = with.rollout_dones();
  for (int64_t t = 0; t < 8; ++t) {
    const bool truncates = t == 2 || t == 5;
    EXPECT_EQ(done[t].sum().item<float>(), truncates ? 8.f : 0.f) << t;
    if (!truncates) {
      EXPECT_EQ(dr[t].max().item<float>(), 0.f) << t;
    }
  }
  // The bootstrap γ·V(s_T) is nonzero for a freshly initialised critic (its value is
  // checked exactly in the next test).
  EXPECT_GT(dr[2].min().item<float>(), 0.f);
  EXPECT_GT(dr[5].min().item<float>(), 0.f);
}

TEST(PerimeterPpo, TruncationBootstrapEqualsGammaTimesValueBeforeTheUpdate) {
  // Same as above, checked against the value itself: build a twin trainer, step one rollout
  // by hand with the twin's (identical, not yet updated) model and the final observation.
  TrainConfig c = Tiny();
  c.env.max_ticks = 3;
  c.ppo.rollout_steps = 3;  // the rollout ends on the truncation tick
  c.ppo.centralized_critic = false;
  TrainConfig off = c;
  off.ppo.bootstrap_truncated = false;
  PerimeterPpo with(c), without(off), twin(c);
  with.Iterate();
  without.Iterate();
  // twin has not updated: its model equals the rollout-time model of `with`. The final
  // observations of `with` are those of tick 2 (nothing ended since).
  torch::NoGradGuard no_grad;
  const auto v = twin.model()->Value(with.final_observations(), torch::Tensor());
  const auto bootstrap = with.rollout_rewards()[2] - without.rollout_rewards()[2];
  EXPECT_TRUE(torch::allclose(bootstrap, v * c.ppo.gamma, 1e-5, 1e-6))
      << bootstrap << "\n" << v * c.ppo.gamma;
}

TEST(PerimeterPpo, LearningRateDecaysLinearlyAndContinuesAcrossResume) {
  testing::TempDir dir;
  TrainConfig c = Tiny();
  const int64_t per = 4 * 8;  // env steps per iteration
  c.run.log_interval_env_steps = per;
  c.run.total_env_steps = 4 * per;
  // Uninterrupted reference: 4 iterations.
  Train(c, dir.path() / "ref", false, "test", false);
  const auto ref = io::ReadMetricsCsv(dir.path() / "ref" / "metrics.csv");
  const size_t lr = ref.Column("learning_rate");
  // The update of iteration k (1-based) runs at env steps k·per: progress k / 4.
  for (int k = 0; k < 4; ++k)
    EXPECT_NEAR(ref.rows[k][lr], c.ppo.learning_rate * (1 - 0.9 * (k + 1) / 4.0), 1e-12) << k;
  // Interrupted after 2 iterations, resumed with the same total: the same schedule.
  TrainConfig half = c;
  half.run.total_env_steps = 2 * per;
  Train(half, dir.path() / "cut", false, "test", false);
  // The checkpoint at 2·per knows its schedule ran to 2·per; resuming to 4·per with a
  // raised total continues from the rate at the checkpoint down to 10 % at the new total.
  Train(c, dir.path() / "cut", true, "test", false);
  const auto cut = io::ReadMetricsCsv(dir.path() / "cut" / "metrics.csv");
  ASSERT_EQ(cut.rows.size(), 4u);
  // The first session decayed over 2·per: rates 0.55 and 0.1 of the base (progress 1/2, 1).
  EXPECT_NEAR(cut.rows[0][lr], c.ppo.learning_rate * 0.55, 1e-12);
  EXPECT_NEAR(cut.rows[1][lr], c.ppo.learning_rate * 0.1, 1e-12);
  // Its schedule had ended at the checkpoint: the resumed rows stay at 0.1 × base, never
  // jumping back up to the uninterrupted run's 0.325 / 0.1.
  EXPECT_NEAR(cut.rows[2][lr], c.ppo.learning_rate * 0.1, 1e-12);
  EXPECT_NEAR(cut.rows[3][lr], c.ppo.learning_rate * 0.1, 1e-12);
  for (size_t k = 1; k < cut.rows.size(); ++k) EXPECT_LE(cut.rows[k][lr], cut.rows[k - 1][lr]);
}

TEST(PerimeterPpo, ResumeWithARaisedTotalStretchesTheRestOfTheDecay) {
  // Checkpoint at progress 1/4 of a 4-iteration schedule, resumed with 7 iterations: the
  // remaining 3/4 of the decay is spread over the remaining 6 iterations.
  TrainConfig c = Tiny();
  c.run.total_env_steps = 4 * 32;
  PerimeterPpo a(c);
  a.Iterate();  // env steps 32 → progress 1/4 at the checkpoint
  const std::string bytes = a.CheckpointBytes();
  TrainConfig longer = c;
  longer.run.total_env_steps = 7 * 32;
  PerimeterPpo b(longer);
  b.LoadCheckpointBytes(bytes);
  EXPECT_NEAR(b.LrProgress(32), 0.25, 1e-12);
  EXPECT_NEAR(b.LrProgress(32 + 3 * 32), 0.25 + 0.75 * 0.5, 1e-12);
  EXPECT_NEAR(b.LrProgress(7 * 32), 1.0, 1e-12);
  // Same total: the resumed schedule is the uninterrupted one.
  PerimeterPpo same(c);
  same.LoadCheckpointBytes(bytes);
  for (int k = 1; k <= 4; ++k) EXPECT_NEAR(same.LrProgress(32 * k), a.LrProgress(32 * k), 1e-12);
}

}  // namespace
}  // namespace counterswarm::rl::ppo
