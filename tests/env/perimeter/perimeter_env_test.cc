// The perimeter arena as an env-core client: its spec, and a batch of arenas (seeding by
// index, auto-reset with final observations, episode statistics, buffer checks). The
// properties every env shares (determinism for any thread count, bounds, NaN actions) are
// in tests/env/core/conformance_test.cc.
#include "counterswarm/env/perimeter/perimeter_env.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "counterswarm/env/core/batch_buffers.h"

namespace counterswarm::env::perimeter {
namespace {

std::vector<float> Rows(std::span<const float> field, size_t begin, size_t count) {
  return {field.begin() + begin, field.begin() + begin + count};
}

TEST(PerimeterEnvSpec, FieldsFollowTheArenaShapes) {
  PerimeterConfig c;
  c.num_defenders = 4;
  c.num_attackers = 3;
  c.observation.radio_mates = true;
  c.observation.mate_memory = true;
  const EnvSpec spec = MakeEnvSpec(c);
  const PerimeterSpec s = MakeSpec(c);
  ASSERT_EQ(spec.obs.size(), static_cast<size_t>(kNumPerimeterFields));
  EXPECT_EQ(spec.agents_per_env, 4);
  EXPECT_EQ(spec.obs[kSelf].shape, (std::vector<int>{2}));
  EXPECT_EQ(spec.obs[kMates].shape, (std::vector<int>{s.max_mates, 3}));
  EXPECT_EQ(spec.obs[kMates].mask, "mate_mask");
  EXPECT_EQ(spec.obs[kFoes].shape, (std::vector<int>{3, 3}));
  EXPECT_EQ(spec.obs[kFoeMask].shape, (std::vector<int>{3}));
  EXPECT_EQ(spec.obs_numbers(), s.self_dim + s.max_mates * 3 + s.max_mates + 3 * 3 + 3);
  EXPECT_EQ(spec.action.dim, 2);
  EXPECT_EQ(spec.episode_stats, (std::vector<std::string>{"interdictions"}));
  const std::string card = spec.Card();
  EXPECT_NE(card.find("mates        set    3 x 3"), std::string::npos) << card;
  EXPECT_NE(card.find("age"), std::string::npos) << card;
  EXPECT_NE(card.find("truncated at " + std::to_string(c.max_ticks) + " ticks"), std::string::npos)
      << card;
}

TEST(PerimeterBatch, EnvsAreSeededByIndex) {
  // Env e of a batch plays what a lone arena reset from Rng(seed, e) plays.
  PerimeterConfig c;
  BatchedEnv batch = MakePerimeterBatch(c, 3, 21);
  BatchStorage b(batch.spec(), 3, false);
  batch.Reset(b.buffers());
  PerimeterArena lone(c);
  Rng rng(21, 2);
  lone.Reset(rng);
  EXPECT_EQ(ArenaOf(batch, 2).StateHash(), lone.StateHash());
  EXPECT_NE(ArenaOf(batch, 0).StateHash(), ArenaOf(batch, 1).StateHash());
}

TEST(PerimeterBatch, AutoResetWritesTheFirstObservationAndFinalObservation) {
  PerimeterConfig c;
  c.max_ticks = 5;
  BatchedEnv batch = MakePerimeterBatch(c, 2, 3);
  BatchStorage b(batch.spec(), 2, true);
  batch.Reset(b.buffers());
  std::vector<float> zeros(2 * 10 * 2, 0.f);
  // Mirror env 1 with a lone arena to know its last and next-first observations.
  PerimeterArena lone(c);
  Rng rng(3, 1);
  lone.Reset(rng);
  std::vector<float> lone_zeros(20, 0.f);
  for (int t = 0; t < 4; ++t) {
    batch.Step(zeros, b.buffers());
    lone.Step(lone_zeros);
    EXPECT_EQ(b.truncated()[1], 0);
  }
  EXPECT_TRUE(batch.TakeFinishedEpisodes().empty());
  batch.Step(zeros, b.buffers());
  lone.Step(lone_zeros);
  EXPECT_EQ(b.truncated()[0], 1);
  EXPECT_EQ(b.truncated()[1], 1);
  EXPECT_EQ(b.terminated()[1], 0);
  // Final obs of env 1 = the lone arena's observation at its last state, every field.
  const EnvSpec& spec = batch.spec();
  BatchStorage mine(spec, 1, false);
  auto write_lone = [&] {
    lone.WriteObservation(AsPerimeterView(BatchBuffers::EnvView(mine.buffers().obs, spec, 0)));
  };
  write_lone();
  for (int f = 0; f < kNumPerimeterFields; ++f) {
    const size_t n = spec.agents_per_env * spec.obs[f].size();
    EXPECT_EQ(Rows(b.final_obs(f), n, n), Rows(mine.obs(f), 0, n)) << spec.obs[f].name;
  }
  // Current obs = first obs of the next episode (continuing env 1's stream).
  lone.Reset(rng);
  write_lone();
  for (int f = 0; f < kNumPerimeterFields; ++f) {
    const size_t n = spec.agents_per_env * spec.obs[f].size();
    EXPECT_EQ(Rows(b.obs(f), n, n), Rows(mine.obs(f), 0, n)) << spec.obs[f].name;
  }
  EXPECT_EQ(ArenaOf(batch, 1).tick(), 0);
  const auto eps = batch.TakeFinishedEpisodes();
  ASSERT_EQ(eps.size(), 2u);
  EXPECT_EQ(eps[0].env, 0);
  EXPECT_EQ(eps[1].env, 1);
  EXPECT_EQ(eps[1].length, 5);
  EXPECT_FALSE(eps[1].win || eps[1].loss);
  EXPECT_NEAR(eps[1].team_reward, 5 * 10 * -0.005, 1e-4);
  EXPECT_TRUE(batch.TakeFinishedEpisodes().empty());
}

TEST(PerimeterBatch, EpisodeStatsOfAForcedLoss) {
  // Defenders parked far away: the attackers fly straight in, untouched. Every tick pays
  // rewards.tick per defender, the breach tick adds rewards.loss per defender.
  PerimeterConfig c;
  c.num_defenders = 2;
  c.num_attackers = 2;
  BatchedEnv batch = MakePerimeterBatch(c, 1, 5);
  BatchStorage b(batch.spec(), 1, false);
  batch.Reset(b.buffers());
  auto& arena = static_cast<PerimeterEnv&>(batch.env(0)).arena();
  arena.SetDefender(0, 1000.f, 1000.f);
  arena.SetDefender(1, -1000.f, 1000.f);
  std::vector<float> zeros(4, 0.f);
  int steps = 0;
  do {
    batch.Step(zeros, b.buffers());
    ++steps;
    ASSERT_LT(steps, c.max_ticks);
  } while (!b.terminated()[0]);
  const auto eps = batch.TakeFinishedEpisodes();
  ASSERT_EQ(eps.size(), 1u);
  EXPECT_TRUE(eps[0].loss);
  EXPECT_FALSE(eps[0].win);
  EXPECT_EQ(eps[0].length, steps);
  EXPECT_EQ(eps[0].extra[kInterdictionsStat], 0.0);
  const double per_defender = steps * c.rewards.tick + c.rewards.loss;
  EXPECT_NEAR(eps[0].team_reward, 2 * per_defender, 1e-3);
  EXPECT_FLOAT_EQ(b.reward()[0], static_cast<float>(c.rewards.tick + c.rewards.loss));
  EXPECT_FLOAT_EQ(b.reward()[1], static_cast<float>(c.rewards.tick + c.rewards.loss));
}

TEST(PerimeterBatch, ResetZeroesRewardsAndFlags) {
  PerimeterConfig c;
  BatchedEnv batch = MakePerimeterBatch(c, 2, 1);
  BatchStorage s(batch.spec(), 2, false);
  BatchBuffers b = s.buffers();
  std::fill(b.reward.begin(), b.reward.end(), 3.f);
  std::fill(b.terminated.begin(), b.terminated.end(), 1);
  batch.Reset(b);
  for (float x : s.reward()) EXPECT_EQ(x, 0.f);
  for (auto x : s.terminated()) EXPECT_EQ(x, 0);
  EXPECT_EQ(s.obs(kMateMask)[0], 1.f);
}

TEST(PerimeterBatch, BadArgumentsAreClearErrors) {
  PerimeterConfig c;
  EXPECT_THROW(MakePerimeterBatch(c, 0, 1), Error);
  c.num_attackers = 0;
  EXPECT_THROW(MakePerimeterBatch(c, 1, 1), Error);
  BatchedEnv batch = MakePerimeterBatch(PerimeterConfig{}, 1, 1);
  BatchStorage s(batch.spec(), 1, false);
  BatchBuffers v = s.buffers();
  v.obs[kFoes] = v.obs[kFoes].subspan(3);
  try {
    batch.Reset(v);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("observation buffer 'foes' of env 'perimeter' holds 297 "
                                         "floats, expected 300"),
              std::string::npos)
        << e.what();
  }
  v = s.buffers();
  v.final_obs = {v.obs[0]};  // final obs for one field only
  EXPECT_THROW(batch.Reset(v), Error);
  std::vector<float> short_actions(19);
  EXPECT_THROW(batch.Step(short_actions, s.buffers()), Error);
}

}  // namespace
}  // namespace counterswarm::env::perimeter
