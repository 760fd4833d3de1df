// The batched env on a toy env whose every number is known: auto-reset, final
// observations, per-env seeding, episode statistics and buffer checks.
#include "counterswarm/env/core/batched_env.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "counterswarm/common/check.h"

namespace counterswarm::env {
namespace {

// 2 agents; obs "state" = [tick, start, agent]; reward = action[0] of each agent; episode k
// of an env lasts `length` ticks (truncated) unless an agent acts with 9 (terminated, win).
class ToyEnv final : public Env {
 public:
  explicit ToyEnv(int length) {
    spec_.name = "toy";
    spec_.agents_per_env = 2;
    spec_.teams = {"a"};
    spec_.team_of = {0, 0};
    spec_.obs = {{"state", FieldKind::kVector, {3}, {}, {}, "1", "tick, start, agent", "", ""}};
    spec_.action = {1, {}, {}, "1", "reward to pay"};
    spec_.dt_s = 1;
    spec_.max_ticks = length;
    spec_.episode_stats = {"resets"};
  }
  const EnvSpec& spec() const override { return spec_; }
  void Reset(Rng& rng) override {
    tick_ = 0;
    start_ = static_cast<float>(rng.UniformInt(1000));
    team_reward_ = 0;
    done_ = false;
    ++resets_;
  }
  StepOutcome Step(std::span<const float> a) override {
    CS_DEMAND(!done_, "ToyEnv::Step after the end");
    StepOutcome o;
    for (int i = 0; i < 2; ++i) {
      const bool bad = !std::isfinite(a[i]);
      sanitized_ += bad;
      reward_[i] = bad ? 0.f : a[i];
      team_reward_ += reward_[i];
      o.terminated |= !bad && a[i] == 9.f;
    }
    ++tick_;
    o.win = o.terminated;
    o.truncated = !o.terminated && tick_ >= spec_.max_ticks;
    done_ = o.terminated || o.truncated;
    return o;
  }
  std::span<const float> rewards() const override { return reward_; }
  void WriteObservation(const ObsView& out) const override {
    out.Check(spec_);
    for (int i = 0; i < 2; ++i) {
      out[0][3 * i] = static_cast<float>(tick_);
      out[0][3 * i + 1] = start_;
      out[0][3 * i + 2] = static_cast<float>(i);
    }
  }
  EpisodeStats Episode() const override {
    EpisodeStats s;
    s.team_reward = team_reward_;
    s.length = tick_;
    s.win = done_ && tick_ < spec_.max_ticks;
    s.extra[0] = resets_;
    return s;
  }
  bool done() const override { return done_; }
  uint64_t StateHash() const override { return HashCombine(tick_, static_cast<uint64_t>(start_)); }
  int64_t sanitized_actions() const override { return sanitized_; }

 private:
  EnvSpec spec_;
  int tick_ = 0, resets_ = 0;
  float start_ = 0;
  std::vector<float> reward_ = std::vector<float>(2, 0.f);
  double team_reward_ = 0;
  bool done_ = true;
  int64_t sanitized_ = 0;
};

BatchedEnv Toys(int n, int length, uint64_t seed, ThreadPool* pool = nullptr) {
  std::vector<std::unique_ptr<Env>> envs;
  for (int e = 0; e < n; ++e) envs.push_back(std::make_unique<ToyEnv>(length));
  return BatchedEnv(std::move(envs), seed, pool);
}

TEST(BatchedEnv, EnvEIsSeededRngSeedE) {
  BatchedEnv batch = Toys(3, 5, 42);
  BatchStorage s(batch.spec(), 3);
  batch.Reset(s.buffers());
  for (int e = 0; e < 3; ++e) {
    Rng rng(42, e);
    EXPECT_EQ(s.obs(0)[6 * e + 1], static_cast<float>(rng.UniformInt(1000))) << e;
  }
}

TEST(BatchedEnv, AutoResetKeepsTheFinalObservationAndStartsTheNextEpisode) {
  BatchedEnv batch = Toys(2, 3, 7);
  BatchStorage s(batch.spec(), 2);
  batch.Reset(s.buffers());
  std::fill(s.buffers().final_obs[0].begin(), s.buffers().final_obs[0].end(), -1.f);
  std::vector<float> act = {1, 1, 9, 1};  // env 1 terminates at once (agent 0 acts 9)
  batch.Step(act, s.buffers());
  EXPECT_EQ(s.terminated()[0], 0);
  EXPECT_EQ(s.terminated()[1], 1);
  EXPECT_EQ(s.reward()[2], 9.f);
  // Env 1: final obs is tick 1 of the first episode; obs is tick 0 of the next.
  EXPECT_EQ(s.final_obs(0)[6], 1.f);
  EXPECT_EQ(s.obs(0)[6], 0.f);
  Rng rng(7, 1);
  const float first = static_cast<float>(rng.UniformInt(1000));
  const float second = static_cast<float>(rng.UniformInt(1000));
  EXPECT_EQ(s.final_obs(0)[7], first);
  EXPECT_EQ(s.obs(0)[7], second);
  // Env 0 did not finish: its final rows stay untouched.
  for (int k = 0; k < 6; ++k) EXPECT_EQ(s.final_obs(0)[k], -1.f);
  act = {2, 2, 0, 0};
  batch.Step(act, s.buffers());
  batch.Step(act, s.buffers());  // env 0 truncates at tick 3
  EXPECT_EQ(s.truncated()[0], 1);
  EXPECT_EQ(s.terminated()[0], 0);
  const auto eps = batch.TakeFinishedEpisodes();
  ASSERT_EQ(eps.size(), 2u);
  EXPECT_EQ(eps[0].env, 1);
  EXPECT_TRUE(eps[0].win);
  EXPECT_EQ(eps[0].length, 1);
  EXPECT_EQ(eps[0].team_reward, 10.0);
  EXPECT_EQ(eps[1].env, 0);
  EXPECT_FALSE(eps[1].win);
  EXPECT_EQ(eps[1].length, 3);
  EXPECT_EQ(eps[1].team_reward, 1 + 1 + 2 * 2 + 2 * 2);
  EXPECT_EQ(eps[1].extra[0], 1.0);  // first episode of env 0
  EXPECT_TRUE(batch.TakeFinishedEpisodes().empty());
}

TEST(BatchedEnv, BitIdenticalForAnyThreadCount) {
  auto run = [](int threads) {
    ThreadPool pool(threads);
    BatchedEnv batch = Toys(7, 4, 3, threads > 1 ? &pool : nullptr);
    BatchStorage s(batch.spec(), 7);
    batch.Reset(s.buffers());
    std::vector<float> trace;
    Rng rng(5);
    std::vector<float> act(14);
    for (int t = 0; t < 50; ++t) {
      for (auto& a : act) a = static_cast<float>(rng.UniformInt(10));
      batch.Step(act, s.buffers());
      trace.insert(trace.end(), s.obs(0).begin(), s.obs(0).end());
      trace.insert(trace.end(), s.reward().begin(), s.reward().end());
    }
    return std::make_pair(trace, batch.StateHash());
  };
  const auto one = run(1);
  EXPECT_EQ(one, run(2));
  EXPECT_EQ(one, run(3));
}

TEST(BatchedEnv, SizesAreCheckedAtTheBoundary) {
  BatchedEnv batch = Toys(2, 3, 1);
  BatchStorage s(batch.spec(), 2);
  BatchBuffers b = s.buffers();
  b.reward = b.reward.subspan(1);
  try {
    batch.Reset(b);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("reward buffer of env 'toy' holds 3 floats, expected 4"),
              std::string::npos)
        << e.what();
  }
  b = s.buffers();
  b.obs.clear();
  EXPECT_THROW(batch.Reset(b), Error);
  b = s.buffers();
  b.truncated = b.truncated.subspan(0, 1);
  EXPECT_THROW(batch.Reset(b), Error);
  batch.Reset(s.buffers());
  std::vector<float> act(3);
  EXPECT_THROW(batch.Step(act, s.buffers()), Error);
  BatchStorage other(batch.spec(), 3);
  EXPECT_THROW(batch.Reset(other.buffers()), Error);
}

TEST(BatchedEnv, RefusesEmptyAndMixedBatches) {
  EXPECT_THROW(BatchedEnv({}, 1), Error);
  std::vector<std::unique_ptr<Env>> envs;
  envs.push_back(std::make_unique<ToyEnv>(3));
  envs.push_back(nullptr);
  EXPECT_THROW(BatchedEnv(std::move(envs), 1), Error);
}

TEST(BatchedEnv, NonFiniteActionsAreCountedNotPaid) {
  BatchedEnv batch = Toys(1, 5, 1);
  BatchStorage s(batch.spec(), 1);
  batch.Reset(s.buffers());
  std::vector<float> act = {NAN, INFINITY};
  batch.Step(act, s.buffers());
  EXPECT_EQ(batch.sanitized_actions(), 2);
  EXPECT_EQ(s.reward()[0], 0.f);
  EXPECT_EQ(s.reward()[1], 0.f);
}

}  // namespace
}  // namespace counterswarm::env
