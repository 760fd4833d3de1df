// SAC on a 1-D point-to-goal task whose optimum is known, plus its plumbing: the opponent
// hook, checkpoints and determinism.
#include "counterswarm/rl/sac/sac.h"

#include <cmath>
#include <cstdio>
#include <cstring>

#include <gtest/gtest.h>

#include "counterswarm/common/check.h"
#include "support/error_of.h"

namespace counterswarm::rl::sac {
namespace {

// Agent 0 (team 0) moves a point by its action (range [-0.5, 0.5] per tick) toward a goal
// drawn in [-1, 1]; reward −|goal − x| per tick; 20 ticks, then truncation. With `rival`, a
// second agent (team 1) moves its own point; its actions are recorded.
class PointEnv final : public env::Env {
 public:
  explicit PointEnv(bool rival) : rival_(rival) {
    spec_.name = "point";
    spec_.agents_per_env = rival ? 2 : 1;
    spec_.teams = {"learner", "rival"};
    spec_.team_of = rival ? std::vector<int>{0, 1} : std::vector<int>{0};
    env::ObsField f;
    f.name = "state";
    f.shape = {2};
    spec_.obs = {f};
    spec_.action.dim = 1;
    spec_.action.low = {-0.5f};
    spec_.action.high = {0.5f};
    spec_.dt_s = 1;
    spec_.max_ticks = 20;
  }
  const env::EnvSpec& spec() const override { return spec_; }
  void Reset(Rng& rng) override {
    goal_ = rng.Uniform(-1, 1);
    x_[0] = x_[1] = 0;
    tick_ = 0;
    ret_ = 0;
    done_ = false;
  }
  env::StepOutcome Step(std::span<const float> a) override {
    CS_DEMAND(!done_, "step after done");
    for (int i = 0; i < spec_.agents_per_env; ++i) {
      ThrowUnless(std::abs(a[i]) <= 0.5f + 1e-6f, "action {} out of the declared range", a[i]);
      x_[i] += a[i];
    }
    if (rival_) last_rival_action_ = a[1];
    reward_[0] = static_cast<float>(-std::abs(goal_ - x_[0]));
    reward_[1] = 0;
    ret_ += reward_[0];
    done_ = ++tick_ >= 20;
    env::StepOutcome o;
    o.truncated = done_;
    return o;
  }
  std::span<const float> rewards() const override {
    return {reward_, static_cast<size_t>(spec_.agents_per_env)};
  }
  void WriteObservation(const env::ObsView& out) const override {
    for (int i = 0; i < spec_.agents_per_env; ++i) {
      out[0][2 * i] = static_cast<float>(x_[i]);
      out[0][2 * i + 1] = static_cast<float>(goal_ - x_[i]);
    }
  }
  env::EpisodeStats Episode() const override {
    env::EpisodeStats s;
    s.team_reward = ret_;
    s.length = tick_;
    return s;
  }
  bool done() const override { return done_; }
  uint64_t StateHash() const override {
    uint64_t h;
    std::memcpy(&h, &x_[0], sizeof h);
    return h ^ static_cast<uint64_t>(tick_);
  }
  int64_t sanitized_actions() const override { return 0; }
  float last_rival_action_ = 0;

 private:
  bool rival_;
  env::EnvSpec spec_;
  double goal_ = 0, x_[2] = {0, 0}, ret_ = 0;
  int tick_ = 0;
  bool done_ = true;
  float reward_[2] = {0, 0};
};

std::unique_ptr<env::BatchedEnv> Points(int n, uint64_t seed, bool rival = false) {
  std::vector<std::unique_ptr<env::Env>> envs;
  for (int i = 0; i < n; ++i) envs.push_back(std::make_unique<PointEnv>(rival));
  return std::make_unique<env::BatchedEnv>(std::move(envs), seed);
}

SacConfig Small() {
  SacConfig c;
  c.num_envs = 4;
  c.hidden = 64;
  c.batch_size = 64;
  c.learning_starts = 400;
  c.ticks_per_iteration = 20;
  c.actor_lr = c.critic_lr = c.alpha_lr = 1e-3;
  return c;
}

// Mean return of `episodes` deterministic episodes (env k of a fresh batch, seed 1000).
double Evaluate(Sac& sac, int episodes) {
  auto batch = Points(episodes, 1000);
  env::BatchStorage st(batch->spec(), episodes);
  batch->Reset(st.buffers());
  std::vector<float> act(episodes);
  double total = 0;
  for (int t = 0; t < 20; ++t) {
    sac.Act(st.obs(0), episodes, /*deterministic=*/true, act);
    for (auto& a : act) a *= 0.5f;  // [−1, 1] → the env's [−0.5, 0.5]
    batch->Step(act, st.buffers());
    for (int e = 0; e < episodes; ++e) total += st.reward()[e];
  }
  return total / episodes;
}

TEST(Sac, SolvesPointToGoalWithinASeededBudget) {
  Sac sac(Points(4, 7), Small(), 7);
  const double before = Evaluate(sac, 64);
  io::MetricsRow row(sac.MetricColumns());
  while (sac.env_steps() < 6000) sac.Iterate(&row);
  const double after = Evaluate(sac, 64);
  // Always at the goal would be 0; one tick away from it about −0.5 (|goal| ≤ 1, 0.5 per
  // tick); standing still −10 on average; the untrained actor is about there.
  EXPECT_LT(before, -5.0);
  EXPECT_GT(after, -1.5) << "before " << before;
  std::printf("point to goal: mean return %.3f before, %.3f after training\n", before, after);
  EXPECT_GT(sac.updates(), 5000);
  EXPECT_EQ(sac.replay().size(), 6000 * 1);
}

TEST(Sac, SameSeedSameRunAndCheckpointsRoundTrip) {
  auto run = [](uint64_t seed, int iterations) {
    auto sac = std::make_unique<Sac>(Points(4, seed), Small(), seed);
    io::MetricsRow row(sac->MetricColumns());
    for (int i = 0; i < iterations; ++i) sac->Iterate(&row);
    return sac;
  };
  auto a = run(3, 12), b = run(3, 12), c = run(4, 12);
  const size_t n = a->learner().actor_table().size();
  auto params = [n](Sac& s) {
    std::vector<float> v(n);
    std::memcpy(v.data(), s.learner().actor_params(), n * sizeof(float));
    return v;
  };
  EXPECT_EQ(params(*a), params(*b));
  EXPECT_NE(params(*a), params(*c));
  // Checkpoint → a fresh learner: the same deterministic actions, counters, buffer.
  io::Checkpoint ckpt;
  ckpt.kind = "sac";
  a->SaveTo(&ckpt);
  const io::Checkpoint back = io::ParseCheckpoint(io::SerializeCheckpoint(ckpt), "mem", "");
  Sac d(Points(4, 3), Small(), 99);
  d.LoadFrom(back, "mem");
  EXPECT_EQ(params(d), params(*a));
  EXPECT_EQ(d.env_steps(), a->env_steps());
  EXPECT_EQ(d.updates(), a->updates());
  EXPECT_EQ(d.replay().Serialize(), a->replay().Serialize());
  const std::vector<float> obs = {0.3f, -0.7f, -0.2f, 0.9f};
  std::vector<float> x(2), y(2);
  a->Act(obs, 2, true, x);
  d.Act(obs, 2, true, y);
  EXPECT_EQ(x, y);
  // A checkpoint of other networks is refused, naming both.
  SacConfig wide = Small();
  wide.hidden = 32;
  Sac e(Points(4, 3), wide, 1);
  const std::string err = testing::ErrorOf([&] { e.LoadFrom(back, "ckpt.ckpt"); });
  EXPECT_NE(err.find("ckpt.ckpt: the checkpoint's networks are obs 2 / action 1 / 2×64"),
            std::string::npos) << err;
  io::Checkpoint broken = ckpt;
  broken.Set("sac", ckpt.Get("sac", "x").substr(0, 100));
  EXPECT_NE(testing::ErrorOf([&] { d.LoadFrom(broken, "b"); }).find("truncated"),
            std::string::npos);
}

TEST(Sac, OpponentsActThroughTheHookAndEpisodeEndsAreReported) {
  SacConfig c = Small();
  c.num_envs = 3;
  Sac sac(Points(3, 5, /*rival=*/true), c, 5);
  int calls = 0;
  sac.set_opponent([&](std::span<const float> obs, std::span<const int> envs,
                       std::span<float> actions) {
    ++calls;
    ASSERT_EQ(envs.size(), 3u);
    ASSERT_EQ(obs.size(), 6u);
    ASSERT_EQ(actions.size(), 3u);
    for (size_t i = 0; i < envs.size(); ++i) {
      EXPECT_EQ(envs[i], static_cast<int>(i));
      actions[i] = 1.0f;  // full positive: the env's +0.5
    }
  });
  std::vector<int> ended;
  sac.set_on_episode_end([&](int e) { ended.push_back(e); });
  io::MetricsRow row(sac.MetricColumns());
  sac.Iterate(&row);  // 20 ticks = one episode per env
  EXPECT_EQ(calls, 20);
  EXPECT_EQ(ended, (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(static_cast<PointEnv&>(sac.batch().env(0)).last_rival_action_, 0.5f);
  EXPECT_EQ(sac.replay().size(), 60) << "only the learner's transitions are stored";
  EXPECT_EQ(sac.episodes(), 3);
}

TEST(Sac, BadConfigsAreErrorsNamingTheKey) {
  SacConfig c;
  c.batch_size = 0;
  EXPECT_NE(testing::ErrorOf([&] { c.Validate(); }).find("sac.batch_size"), std::string::npos);
  c = SacConfig{};
  c.tau = 0;
  EXPECT_NE(testing::ErrorOf([&] { c.Validate(); }).find("sac.tau"), std::string::npos);
  c = SacConfig{};
  c.initial_alpha = -1;
  EXPECT_NE(testing::ErrorOf([&] { Sac s(Points(1, 1), c, 1); }).find("sac.initial_alpha"),
            std::string::npos);
}

}  // namespace
}  // namespace counterswarm::rl::sac
