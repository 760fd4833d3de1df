#include "counterswarm/env/perimeter/perimeter_batch.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

namespace counterswarm::env::perimeter {
namespace {

// Owns every buffer of a batch.
struct Buffers {
  Buffers(const PerimeterSpec& s, int E, bool with_final) {
    const size_t D = s.num_defenders;
    self.resize(E * D * s.self_dim);
    mates.resize(E * D * s.max_mates * s.mate_dim);
    mate_mask.resize(E * D * s.max_mates);
    foes.resize(E * D * s.max_foes * s.foe_dim);
    foe_mask.resize(E * D * s.max_foes);
    reward.resize(E * D);
    terminated.resize(E);
    truncated.resize(E);
    if (with_final) {
      f_self.resize(self.size(), -7.f);
      f_mates.resize(mates.size(), -7.f);
      f_mate_mask.resize(mate_mask.size(), -7.f);
      f_foes.resize(foes.size(), -7.f);
      f_foe_mask.resize(foe_mask.size(), -7.f);
    }
  }
  PerimeterBuffers view() {
    PerimeterBuffers b{self.data(), mates.data(), mate_mask.data(), foes.data(),
                       foe_mask.data(), reward.data(), terminated.data(), truncated.data()};
    if (!f_self.empty()) {
      b.final_self = f_self.data();
      b.final_mates = f_mates.data();
      b.final_mate_mask = f_mate_mask.data();
      b.final_foes = f_foes.data();
      b.final_foe_mask = f_foe_mask.data();
    }
    return b;
  }
  std::vector<float> self, mates, mate_mask, foes, foe_mask, reward;
  std::vector<uint8_t> terminated, truncated;
  std::vector<float> f_self, f_mates, f_mate_mask, f_foes, f_foe_mask;
};

// Deterministic pseudo-policy: actions from a hash of the observation.
void Policy(const Buffers& b, int n, std::vector<float>* actions, uint64_t t) {
  Rng rng(t, 77);
  for (int k = 0; k < n; ++k) (*actions)[k] = static_cast<float>(rng.Uniform(-1.5, 1.5));
  (*actions)[0] += b.self[0];
}

struct Rollout {
  std::vector<float> rewards;
  std::vector<float> obs;
  std::vector<uint8_t> dones;
  uint64_t hash = 0;
  int episodes = 0;
};

Rollout RunBatch(const PerimeterConfig& c, int E, uint64_t seed, int threads, int steps) {
  ThreadPool pool(threads);
  PerimeterBatch batch(c, E, seed, threads > 1 ? &pool : nullptr);
  Buffers b(batch.spec(), E, true);
  batch.Reset(b.view());
  std::vector<float> actions(E * c.num_defenders * 2);
  Rollout r;
  for (int t = 0; t < steps; ++t) {
    Policy(b, static_cast<int>(actions.size()), &actions, t);
    batch.Step(actions.data(), b.view());
    r.rewards.insert(r.rewards.end(), b.reward.begin(), b.reward.end());
    r.obs.insert(r.obs.end(), b.foes.begin(), b.foes.end());
    r.dones.insert(r.dones.end(), b.terminated.begin(), b.terminated.end());
    r.dones.insert(r.dones.end(), b.truncated.begin(), b.truncated.end());
  }
  r.hash = batch.StateHash();
  r.episodes = static_cast<int>(batch.TakeFinishedEpisodes().size());
  return r;
}

TEST(PerimeterBatch, SameSeedSameRolloutForAnyThreadCount) {
  PerimeterConfig c;
  c.max_ticks = 60;
  const Rollout a = RunBatch(c, 5, 9, 1, 200);
  const Rollout b = RunBatch(c, 5, 9, 2, 200);
  const Rollout d = RunBatch(c, 5, 9, 3, 200);
  EXPECT_EQ(a.hash, b.hash);
  EXPECT_EQ(a.rewards, b.rewards);
  EXPECT_EQ(a.obs, b.obs);
  EXPECT_EQ(a.dones, b.dones);
  EXPECT_EQ(a.hash, d.hash);
  EXPECT_GT(a.episodes, 5);  // auto-reset happened, several times
  EXPECT_EQ(a.episodes, b.episodes);
  const Rollout other = RunBatch(c, 5, 10, 1, 200);
  EXPECT_NE(a.hash, other.hash);
}

TEST(PerimeterBatch, EnvsAreSeededByIndex) {
  // Env e of a batch plays what a lone arena reset from Rng(seed, e) plays.
  PerimeterConfig c;
  PerimeterBatch batch(c, 3, 21);
  Buffers b(batch.spec(), 3, false);
  batch.Reset(b.view());
  PerimeterArena lone(c);
  Rng rng(21, 2);
  lone.Reset(rng);
  EXPECT_EQ(batch.arena(2).StateHash(), lone.StateHash());
  EXPECT_NE(batch.arena(0).StateHash(), batch.arena(1).StateHash());
}

TEST(PerimeterBatch, AutoResetWritesTheFirstObservationAndFinalObservation) {
  PerimeterConfig c;
  c.max_ticks = 5;
  PerimeterBatch batch(c, 2, 3);
  Buffers b(batch.spec(), 2, true);
  batch.Reset(b.view());
  std::vector<float> zeros(2 * 10 * 2, 0.f);
  // Mirror env 1 with a lone arena to know its last and next-first observations.
  PerimeterArena lone(c);
  Rng rng(3, 1);
  lone.Reset(rng);
  std::vector<float> lone_zeros(20, 0.f);
  for (int t = 0; t < 4; ++t) {
    batch.Step(zeros.data(), b.view());
    lone.Step(lone_zeros.data());
    EXPECT_EQ(b.truncated[1], 0);
  }
  EXPECT_TRUE(batch.TakeFinishedEpisodes().empty());
  batch.Step(zeros.data(), b.view());
  lone.Step(lone_zeros.data());
  EXPECT_EQ(b.truncated[0], 1);
  EXPECT_EQ(b.truncated[1], 1);
  EXPECT_EQ(b.terminated[1], 0);
  const auto& s = batch.spec();
  const size_t per_env_self = s.num_defenders * s.self_dim;
  // Final obs = the lone arena's observation at its last state.
  std::vector<float> self(per_env_self), mates(s.num_defenders * s.max_mates * 2),
      mm(s.num_defenders * s.max_mates), foes(s.num_defenders * s.max_foes * 3),
      fm(s.num_defenders * s.max_foes);
  lone.WriteObservation({self.data(), mates.data(), mm.data(), foes.data(), fm.data()});
  EXPECT_EQ(std::vector<float>(b.f_self.begin() + per_env_self, b.f_self.end()), self);
  EXPECT_EQ(std::vector<float>(b.f_foes.begin() + foes.size(), b.f_foes.end()), foes);
  // Current obs = first obs of the next episode (continuing env 1's stream).
  lone.Reset(rng);
  lone.WriteObservation({self.data(), mates.data(), mm.data(), foes.data(), fm.data()});
  EXPECT_EQ(std::vector<float>(b.self.begin() + per_env_self, b.self.end()), self);
  EXPECT_EQ(batch.arena(1).tick(), 0);
  const auto eps = batch.TakeFinishedEpisodes();
  ASSERT_EQ(eps.size(), 2u);
  EXPECT_EQ(eps[0].env, 0);
  EXPECT_EQ(eps[1].env, 1);
  EXPECT_EQ(eps[1].length, 5);
  EXPECT_FALSE(eps[1].win || eps[1].loss);
  EXPECT_NEAR(eps[1].team_reward, 5 * 10 * -0.005, 1e-4);
  EXPECT_TRUE(batch.TakeFinishedEpisodes().empty());
  // A later step leaves final rows of non-finished envs untouched.
  std::fill(b.f_self.begin(), b.f_self.end(), -7.f);
  batch.Step(zeros.data(), b.view());
  for (float x : b.f_self) EXPECT_EQ(x, -7.f);
}

TEST(PerimeterBatch, EpisodeStatsOfATerminatedEpisode) {
  PerimeterConfig c;
  c.num_defenders = 2;
  c.num_attackers = 2;
  PerimeterBatch batch(c, 1, 5);
  Buffers b(batch.spec(), 1, false);
  batch.Reset(b.view());
  std::vector<float> zeros(4, 0.f);
  int steps = 0;
  while (true) {
    batch.Step(zeros.data(), b.view());
    ++steps;
    if (b.terminated[0]) break;
    ASSERT_LT(steps, 400);
  }
  const auto eps = batch.TakeFinishedEpisodes();
  ASSERT_EQ(eps.size(), 1u);
  EXPECT_EQ(eps[0].length, steps);
  // Idle defenders: the attackers get through (unless they happen to hit a defender).
  EXPECT_TRUE(eps[0].loss || eps[0].win);
  EXPECT_FLOAT_EQ(b.reward[0], eps[0].loss ? -100.005f : b.reward[0]);
}

TEST(PerimeterBatch, NonFiniteActionsNeverPropagate) {
  PerimeterConfig c;
  PerimeterBatch batch(c, 2, 1);
  Buffers b(batch.spec(), 2, false);
  batch.Reset(b.view());
  std::vector<float> actions(40, NAN);
  for (int t = 0; t < 20; ++t) batch.Step(actions.data(), b.view());
  EXPECT_EQ(batch.sanitized_actions(), 20 * 20);
  for (float x : b.self) EXPECT_TRUE(std::isfinite(x));
  for (float x : b.mates) EXPECT_TRUE(std::isfinite(x));
  for (float x : b.foes) EXPECT_TRUE(std::isfinite(x));
  for (float x : b.reward) EXPECT_TRUE(std::isfinite(x));
}

TEST(PerimeterBatch, ResetZeroesRewardsAndFlags) {
  PerimeterConfig c;
  PerimeterBatch batch(c, 2, 1);
  Buffers b(batch.spec(), 2, false);
  std::fill(b.reward.begin(), b.reward.end(), 3.f);
  std::fill(b.terminated.begin(), b.terminated.end(), 1);
  batch.Reset(b.view());
  for (float x : b.reward) EXPECT_EQ(x, 0.f);
  for (auto x : b.terminated) EXPECT_EQ(x, 0);
  EXPECT_EQ(b.mate_mask[0], 1.f);
}

TEST(PerimeterBatch, BadArgumentsAreClearErrors) {
  PerimeterConfig c;
  EXPECT_THROW(PerimeterBatch(c, 0, 1), Error);
  c.num_attackers = 0;
  EXPECT_THROW(PerimeterBatch(c, 1, 1), Error);
  PerimeterBatch batch(PerimeterConfig{}, 1, 1);
  Buffers b(batch.spec(), 1, false);
  PerimeterBuffers v = b.view();
  v.foes = nullptr;
  try {
    batch.Reset(v);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("non-null"), std::string::npos);
  }
  v = b.view();
  v.final_self = b.self.data();  // only one of the final_* set
  EXPECT_THROW(batch.Reset(v), Error);
}

}  // namespace
}  // namespace counterswarm::env::perimeter
