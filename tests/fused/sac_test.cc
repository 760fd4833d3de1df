// The fused SAC update on its own (no libtorch, so the sanitizer build runs it): the actor
// and critic gradients of an update against central finite differences of the losses it
// reports, zero gradient where log σ is clamped, the temperature's and the targets' steps,
// no allocation after the first update, the rollout action, and clear errors for bad
// sizes. (Exactness against libtorch autograd and torch.optim: tests/nn/fused_sac_test.cc.)
#include "counterswarm/fused/sac.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "support/error_of.h"

namespace counterswarm::fused {
namespace {

SacConfig Small() {
  SacConfig c;
  c.obs_dim = 5;
  c.act_dim = 3;
  c.hidden = 12;
  c.hidden_layers = 2;
  return c;
}

struct Data {
  std::vector<float> obs, action, reward, next_obs, done, eps_next, eps_cur;
  SacBatch batch;
};

Data MakeData(const SacConfig& c, int64_t n, uint32_t seed) {
  std::mt19937 gen(seed);
  std::normal_distribution<float> g(0.f, 1.f);
  std::bernoulli_distribution terminal(0.3);
  Data d;
  auto fill = [&](std::vector<float>& v, int64_t size) {
    v.resize(size);
    for (auto& x : v) x = g(gen);
  };
  fill(d.obs, n * c.obs_dim);
  fill(d.next_obs, n * c.obs_dim);
  fill(d.action, n * c.act_dim);
  for (auto& a : d.action) a = std::tanh(a);
  d.action[0] = 1.f;
  d.action[1] = -1.f;
  fill(d.reward, n);
  d.done.resize(n);
  for (auto& x : d.done) x = terminal(gen) ? 1.f : 0.f;
  fill(d.eps_next, n * c.act_dim);
  fill(d.eps_cur, n * c.act_dim);
  d.batch = {n, d.obs.data(), d.action.data(), d.reward.data(), d.next_obs.data(),
             d.done.data()};
  return d;
}

SacStats UpdateCopy(SacLearner learner, const Data& d) {  // by value: a fresh copy each time
  return learner.Update(d.batch, d.eps_next.data(), d.eps_cur.data());
}

// Central differences of `loss` over a few parameters of each tensor in `table` (the ones
// with the largest analytic gradient and two fixed others), against `grad`.
template <class Loss>
void CheckGradient(const ParamTable& table, std::vector<float>& params,
                   const std::vector<float>& grad, Loss loss, const std::string& what) {
  // Small: a larger step crosses ReLU kinks of some sample (the loss is piecewise smooth);
  // float rounding of the losses stays well below the tolerance at this step.
  const float h = 1e-3f;
  int checked = 0;
  for (const ParamSlot& slot : table.slots()) {
    size_t best = 0;
    for (size_t j = 1; j < slot.size; ++j) {
      if (std::fabs(grad[slot.offset + j]) > std::fabs(grad[slot.offset + best])) best = j;
    }
    for (size_t j : {best, slot.size / 2, slot.size - 1}) {
      float& p = params[slot.offset + j];
      const float keep = p;
      p = keep + h;
      const double up = loss();
      p = keep - h;
      const double down = loss();
      p = keep;
      const double fd = (up - down) / (2.0 * h);
      const double an = grad[slot.offset + j];
      EXPECT_NEAR(an, fd, 2e-3 + 2e-2 * std::fabs(fd))
          << what << " " << slot.name << "[" << j << "]";
      ++checked;
    }
  }
  EXPECT_GT(checked, 0);
}

TEST(FusedSac, GradientsMatchFiniteDifferencesOfTheLosses) {
  SacConfig c = Small();
  // γ = 0: the critic target is the reward alone, so the actor loss depends on the actor's
  // parameters only through its own term (not through the critic step before it).
  c.gamma = 0.0;
  SacLearner base(c);
  base.InitParams(5);
  base.set_log_alpha(std::log(0.3f));
  const Data d = MakeData(c, 24, 8);

  SacLearner probe = base;
  probe.Update(d.batch, d.eps_next.data(), d.eps_cur.data());
  const std::vector<float> critic_grad = probe.critic_grad(), actor_grad = probe.actor_grad();

  SacLearner work = base;
  std::vector<float> critic(work.critic_params(), work.critic_params() + critic_grad.size());
  CheckGradient(
      work.critic_table(), critic, critic_grad,
      [&] {
        std::copy(critic.begin(), critic.end(), work.critic_params());
        work.RefreshCopies();
        return UpdateCopy(work, d).critic_loss;
      },
      "critic");
  std::copy(critic.begin(), critic.end(), work.critic_params());
  work.RefreshCopies();
  std::vector<float> actor(work.actor_params(), work.actor_params() + actor_grad.size());
  CheckGradient(
      work.actor_table(), actor, actor_grad,
      [&] {
        std::copy(actor.begin(), actor.end(), work.actor_params());
        work.RefreshCopies();
        return UpdateCopy(work, d).actor_loss;
      },
      "actor");
}

TEST(FusedSac, ClampedLogStdGetsNoGradient) {
  const SacConfig c = Small();
  SacLearner learner(c);
  learner.InitParams(2);
  // Output layer bias of log σ far above the clamp at 2: every log σ is clamped.
  const ParamSlot& bias = learner.actor_table().Get("actor.4.bias");
  for (int k = 0; k < c.act_dim; ++k) learner.actor_params()[bias.offset + c.act_dim + k] = 8.f;
  learner.RefreshCopies();
  const Data d = MakeData(c, 16, 3);
  learner.Update(d.batch, d.eps_next.data(), d.eps_cur.data());
  for (int k = 0; k < c.act_dim; ++k) {
    EXPECT_NE(learner.actor_grad()[bias.offset + k], 0.f) << "mean " << k;
    EXPECT_EQ(learner.actor_grad()[bias.offset + c.act_dim + k], 0.f) << "log std " << k;
  }
}

TEST(FusedSac, TemperatureAndTargetsStep) {
  SacConfig c = Small();
  c.tau = 0.0;
  SacLearner learner(c);
  learner.InitParams(4);
  const std::vector<float> targets(learner.target_params(),
                                   learner.target_params() + learner.critic_table().size());
  const Data d = MakeData(c, 20, 1);
  const float before = learner.log_alpha();
  const SacStats st = learner.Update(d.batch, d.eps_next.data(), d.eps_cur.data());
  // Adam's first step is lr·sign(−∂L/∂log α) = lr·sign(mean log π + H̄).
  const double m = st.log_pi + learner.target_entropy();
  EXPECT_NEAR(learner.log_alpha() - before, (m > 0 ? 1 : -1) * c.alpha_lr, 1e-6);
  EXPECT_NEAR(st.alpha_loss, -before * m, 1e-6);
  EXPECT_DOUBLE_EQ(learner.target_entropy(), -c.act_dim);
  // τ = 0 keeps the targets; τ = 1 copies the critics.
  for (size_t j = 0; j < targets.size(); ++j) ASSERT_EQ(learner.target_params()[j], targets[j]);
  c.tau = 1.0;
  SacLearner copy(c);
  copy.InitParams(4);
  copy.Update(d.batch, d.eps_next.data(), d.eps_cur.data());
  for (size_t j = 0; j < targets.size(); ++j) {
    ASSERT_EQ(copy.target_params()[j], copy.critic_params()[j]);
  }
  // Without autotune α stays.
  c.autotune = false;
  SacLearner fixed(c);
  fixed.InitParams(4);
  fixed.Update(d.batch, d.eps_next.data(), d.eps_cur.data());
  EXPECT_EQ(fixed.log_alpha(), 0.f);
}

// A schedule's factor scales every Adam step: half the rate halves α's first step (Adam's
// first step is lr·sign), and a zero rate leaves the actor and the critics where they are.
TEST(FusedSac, TheLearningRateScaleMultipliesEveryStep) {
  const SacConfig c = Small();
  const Data d = MakeData(c, 20, 1);
  SacLearner half(c);
  half.InitParams(4);
  half.set_lr_scale(0.5);
  const float before = half.log_alpha();
  half.Update(d.batch, d.eps_next.data(), d.eps_cur.data());
  EXPECT_NEAR(std::abs(half.log_alpha() - before), 0.5 * c.alpha_lr, 1e-6);
  SacLearner frozen(c);
  frozen.InitParams(4);
  const std::vector<float> actor(frozen.actor_params(),
                                 frozen.actor_params() + frozen.actor_table().size());
  const std::vector<float> critics(frozen.critic_params(),
                                   frozen.critic_params() + frozen.critic_table().size());
  frozen.set_lr_scale(0.0);
  frozen.Update(d.batch, d.eps_next.data(), d.eps_cur.data());
  for (size_t j = 0; j < actor.size(); ++j) ASSERT_EQ(frozen.actor_params()[j], actor[j]);
  for (size_t j = 0; j < critics.size(); ++j) ASSERT_EQ(frozen.critic_params()[j], critics[j]);
  EXPECT_EQ(frozen.log_alpha(), 0.f);
  // ... while the full rate moves them.
  SacLearner full(c);
  full.InitParams(4);
  full.Update(d.batch, d.eps_next.data(), d.eps_cur.data());
  EXPECT_NE(full.actor_params()[0], actor[0]);
  EXPECT_THROW(full.set_lr_scale(1.5), Error);
  EXPECT_THROW(full.set_lr_scale(-0.1), Error);
}

TEST(FusedSac, NoScratchGrowthAfterTheFirstUpdateAndRowOrderOnlyRounds) {
  const SacConfig c = Small();
  SacLearner learner(c);
  learner.InitParams(6);
  const Data d = MakeData(c, 40, 2);
  learner.Update(d.batch, d.eps_next.data(), d.eps_cur.data());
  const size_t cap = learner.scratch_capacity();
  EXPECT_GT(cap, 0u);
  for (int i = 0; i < 4; ++i) learner.Update(d.batch, d.eps_next.data(), d.eps_cur.data());
  EXPECT_EQ(learner.scratch_capacity(), cap);

  // The losses are means over the batch: reversing its rows changes only rounding.
  SacLearner a(c), b(c);
  a.InitParams(9);
  b.InitParams(9);
  Data r = d;
  const int64_t n = d.batch.n;
  auto reverse_rows = [n](std::vector<float>& v) {
    const int64_t w = static_cast<int64_t>(v.size()) / n;
    for (int64_t i = 0; i < n / 2; ++i) {
      std::swap_ranges(v.begin() + i * w, v.begin() + (i + 1) * w, v.begin() + (n - 1 - i) * w);
    }
  };
  for (auto* v : {&r.obs, &r.action, &r.reward, &r.next_obs, &r.done, &r.eps_next, &r.eps_cur}) {
    reverse_rows(*v);
  }
  r.batch = {n, r.obs.data(), r.action.data(), r.reward.data(), r.next_obs.data(),
             r.done.data()};
  const SacStats sa = a.Update(d.batch, d.eps_next.data(), d.eps_cur.data());
  const SacStats sb = b.Update(r.batch, r.eps_next.data(), r.eps_cur.data());
  EXPECT_NEAR(sa.critic_loss, sb.critic_loss, 1e-5 * (1 + std::fabs(sa.critic_loss)));
  EXPECT_NEAR(sa.actor_loss, sb.actor_loss, 1e-5 * (1 + std::fabs(sa.actor_loss)));
  for (size_t j = 0; j < a.actor_table().size(); ++j) {
    ASSERT_NEAR(a.actor_params()[j], b.actor_params()[j], 1e-5) << j;
  }
}

// Chunks of SacLearner::kChunk rows, their gradients summed in chunk order: the same bits
// for any thread count, with the last chunk partial (300 = 128 + 128 + 44).
TEST(FusedSac, UpdatesAreBitIdenticalForOneTwoAndThreeThreads) {
  std::vector<std::vector<float>> params;
  std::vector<float> alphas;
  for (int threads : {1, 2, 3}) {
    SacConfig c = Small();
    c.threads = threads;
    SacLearner learner(c);
    learner.InitParams(11);
    for (uint32_t step = 0; step < 3; ++step) {
      const Data d = MakeData(c, 300, 20 + step);
      learner.Update(d.batch, d.eps_next.data(), d.eps_cur.data());
    }
    std::vector<float> all(learner.actor_params(),
                           learner.actor_params() + learner.actor_table().size());
    all.insert(all.end(), learner.critic_params(),
               learner.critic_params() + learner.critic_table().size());
    all.insert(all.end(), learner.target_params(),
               learner.target_params() + learner.critic_table().size());
    params.push_back(all);
    alphas.push_back(learner.log_alpha());
  }
  EXPECT_EQ(params[0], params[1]);
  EXPECT_EQ(params[0], params[2]);
  EXPECT_EQ(alphas[0], alphas[1]);
  EXPECT_EQ(alphas[0], alphas[2]);
}

TEST(FusedSac, ActIsTheSquashedSampleAndTanhOfTheMeanWithoutNoise) {
  const SacConfig c = Small();
  SacLearner learner(c);
  learner.InitParams(1);
  const Data d = MakeData(c, 9, 4);
  std::vector<float> zero(d.eps_cur.size(), 0.f), a0(zero.size()), a1(zero.size()),
      a2(zero.size());
  learner.Act(d.obs.data(), 9, nullptr, a0.data());
  learner.Act(d.obs.data(), 9, zero.data(), a1.data());
  learner.Act(d.obs.data(), 9, d.eps_cur.data(), a2.data());
  EXPECT_EQ(a0, a1);
  EXPECT_NE(a0, a2);
  for (float a : a2) {
    EXPECT_GE(a, -1.f);
    EXPECT_LE(a, 1.f);
  }
}

TEST(FusedSac, BadSizesAreClearErrors) {
  SacConfig c = Small();
  c.act_dim = 0;
  EXPECT_NE(testing::ErrorOf([&] { SacLearner l(c); }).find("act_dim must be >= 1"),
            std::string::npos);
  c = Small();
  c.hidden_layers = 16;
  EXPECT_NE(testing::ErrorOf([&] { SacLearner l(c); }).find("hidden_layers"), std::string::npos);
  c = Small();
  c.tau = 1.5;
  EXPECT_NE(testing::ErrorOf([&] { SacLearner l(c); }).find("tau"), std::string::npos);
  c = Small();
  c.threads = 0;
  EXPECT_NE(testing::ErrorOf([&] { SacLearner l(c); }).find("threads must be in [1, 256]"),
            std::string::npos);
  SacLearner l(Small());
  Data d = MakeData(Small(), 4, 1);
  SacBatch empty = d.batch;
  empty.n = 0;
  EXPECT_NE(testing::ErrorOf([&] { l.Update(empty, d.eps_next.data(), d.eps_cur.data()); })
                .find("empty batch"),
            std::string::npos);
  SacBatch missing = d.batch;
  missing.done = nullptr;
  EXPECT_NE(testing::ErrorOf([&] { l.Update(missing, d.eps_next.data(), d.eps_cur.data()); })
                .find("needs obs, action"),
            std::string::npos);
  EXPECT_NE(testing::ErrorOf([&] { l.Update(d.batch, nullptr, d.eps_cur.data()); })
                .find("missing noise"),
            std::string::npos);
}

}  // namespace
}  // namespace counterswarm::fused
