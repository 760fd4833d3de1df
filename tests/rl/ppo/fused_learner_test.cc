// The fused PPO learner against the libtorch backend: the minibatch gradient against
// autograd of PpoLossTerms (clipped and plain value loss, entropy bonus, several chunks),
// the loss curve of the first updates from the same weights and batch, bit-identical
// training for 1 and 2 threads, checkpoints that load in either backend, and the same
// next iterations in both from a mid-training checkpoint.
#include "counterswarm/rl/ppo/fused_learner.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <gtest/gtest.h>

#include "counterswarm/nn/fused_bridge.h"
#include "counterswarm/rl/ppo/perimeter_ppo.h"

namespace counterswarm::rl::ppo {
namespace {

constexpr int kActions = 2;
const nn::SetDims kDims{2, 4, 2, 5, 3};

nn::ModelConfig Model(const std::string& kind) {
  nn::ModelConfig m;
  m.embedding.kind = kind;
  m.embedding.hidden = 32;
  m.embedding.set_dim = 16;
  return m;
}

// A stored rollout of `rows` samples: observations with padding, a centralized input,
// actions near the policy's mean, old log-probabilities a little off the current ones.
struct FakeRollout {
  nn::SetBatch obs;
  torch::Tensor extra, action, old_logp, old_value, returns, advantages;
};

FakeRollout MakeRollout(nn::ActorCritic& model, int64_t rows, int extra_dim) {
  torch::manual_seed(21);
  FakeRollout r;
  r.obs = {torch::randn({rows, kDims.self_dim}), torch::randn({rows, kDims.max_mates, 2}),
           (torch::rand({rows, kDims.max_mates}) < 0.7).to(torch::kFloat32),
           torch::randn({rows, kDims.max_foes, 3}),
           (torch::rand({rows, kDims.max_foes}) < 0.7).to(torch::kFloat32)};
  r.extra = torch::randn({rows, extra_dim});
  torch::NoGradGuard no_grad;
  auto [mu, value] = model->MeanAndValue(r.obs, r.extra);
  r.action = mu + torch::randn({rows, kActions}) * 0.6;
  r.old_logp = model->LogProb(mu, r.action) + torch::randn({rows}) * 0.3;
  r.old_value = value + torch::randn({rows}) * 0.1;
  r.returns = torch::randn({rows});
  r.advantages = torch::randn({rows}) * 2 + 0.5;
  return r;
}

FusedLearner::Rollout View(const FakeRollout& r, const nn::SetBatch& critic) {
  FusedLearner::Rollout v;
  v.in = {nn::SetInputOf(r.obs), nn::SetInputOf(critic)};
  v.action = r.action.data_ptr<float>();
  v.old_logp = r.old_logp.data_ptr<float>();
  v.old_value = r.old_value.data_ptr<float>();
  v.returns = r.returns.data_ptr<float>();
  v.advantages = r.advantages.data_ptr<float>();
  return v;
}

// The torch backend's minibatch loss (as Ppo::Update computes it).
PpoLoss TorchLoss(nn::ActorCritic& model, const FakeRollout& r, const torch::Tensor& idx,
                  const PpoLossOptions& o) {
  const auto mb = r.obs.Index(idx);
  auto [mean, value] = model->MeanAndValue(mb, r.extra.index_select(0, idx));
  const auto logp = model->LogProb(mean, r.action.index_select(0, idx));
  return PpoLossTerms(logp, r.old_logp.index_select(0, idx),
                      NormalizeAdvantages(r.advantages.index_select(0, idx)), value,
                      r.old_value.index_select(0, idx), r.returns.index_select(0, idx),
                      model->Entropy(), o);
}

struct LossCase {
  std::string kind;
  double value_clip, entropy_coef;
};

class FusedPpoGradient : public ::testing::TestWithParam<LossCase> {};

TEST_P(FusedPpoGradient, MinibatchGradientEqualsAutograd) {
  const LossCase c = GetParam();
  torch::manual_seed(3);
  nn::ActorCritic model(Model(c.kind), kDims, kActions, 6);
  const int64_t rows = 700, n = 600;  // three chunks, the last one partial
  const FakeRollout r = MakeRollout(model, rows, 6);
  FusedLearner learner(nn::NetSpecOf(Model(c.kind), kDims, kActions, 6), 1);
  nn::CopyFromTorch(*model, &learner.net());
  const nn::SetBatch critic = model->CriticView(r.obs, r.extra);

  std::vector<int64_t> perm(rows);
  std::iota(perm.begin(), perm.end(), int64_t{0});
  std::reverse(perm.begin(), perm.end());
  // Repeated rows (a minibatch drawn with replacement) take the learner's std::sort path;
  // distinct ones its bitmap sort.
  if (c.kind == "mean") perm[1] = perm[0], perm[7] = perm[3];
  FusedLearner::Options o;
  o.loss = {0.2, c.value_clip, 0.5, c.entropy_coef};
  const auto st = learner.Step(View(r, critic), perm.data(), n, o);

  const auto idx = torch::from_blob(perm.data(), {n}, torch::kInt64).clone();
  const PpoLoss loss = TorchLoss(model, r, idx, o.loss);
  loss.total.backward();
  EXPECT_NEAR(st.policy, loss.policy.item<double>(), 1e-5);
  EXPECT_NEAR(st.value, loss.value.item<double>(), 1e-5);
  EXPECT_NEAR(st.entropy, loss.entropy.item<double>(), 1e-5);
  EXPECT_NEAR(st.approx_kl, loss.approx_kl, 1e-5);
  EXPECT_NEAR(st.clip_fraction, loss.clip_fraction, 1e-6);  // torch: a float mean
  EXPECT_GT(st.clip_fraction, 0.05);  // both sides of the clip are exercised

  const auto& grad = learner.last_gradient();
  for (const auto& item : model->named_parameters()) {
    const auto& slot = learner.net().table().Get(item.key());
    auto g = item.value().grad();
    if (slot.transposed) g = g.t();
    g = g.contiguous();
    const double scale = 1e-3 + g.abs().max().item<double>();
    for (size_t j = 0; j < slot.size; ++j) {
      ASSERT_NEAR(grad[slot.offset + j], g.data_ptr<float>()[j], 1e-4 * scale)
          << item.key() << " element " << j;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Losses, FusedPpoGradient,
                         ::testing::Values(LossCase{"attention", 0.0, 0.0},
                                           LossCase{"mean", 0.2, 0.01},
                                           LossCase{"concat", 0.05, 0.0}),
                         [](const auto& p) { return p.param.kind; });

TEST(FusedPpo, LossCurveOfTheFirstUpdatesMatchesTheTorchBackend) {
  torch::manual_seed(5);
  nn::ActorCritic model(Model("attention"), kDims, kActions, 6);
  const int64_t rows = 2048, mb = 512;
  const FakeRollout r = MakeRollout(model, rows, 6);
  FusedLearner learner(nn::NetSpecOf(Model("attention"), kDims, kActions, 6), 2);
  nn::CopyFromTorch(*model, &learner.net());
  const nn::SetBatch critic = model->CriticView(r.obs, r.extra);
  torch::optim::Adam adam(model->parameters(), torch::optim::AdamOptions(1e-3).eps(1e-5));
  FusedLearner::Options o;
  Rng rng(1, 2);
  std::vector<int64_t> perm(rows);
  std::iota(perm.begin(), perm.end(), int64_t{0});
  for (int step = 0; step < 12; ++step) {
    for (int64_t i = rows - 1; i > 0; --i) {
      std::swap(perm[i], perm[static_cast<int64_t>(rng.UniformInt(uint64_t(i + 1)))]);
    }
    const auto st = learner.Step(View(r, critic), perm.data(), mb, o);
    const auto idx = torch::from_blob(perm.data(), {mb}, torch::kInt64).clone();
    const PpoLoss loss = TorchLoss(model, r, idx, o.loss);
    adam.zero_grad();
    loss.total.backward();
    torch::nn::utils::clip_grad_norm_(model->parameters(), o.max_grad_norm);
    adam.step();
    EXPECT_NEAR(st.policy, loss.policy.item<double>(), 1e-4) << "update " << step;
    EXPECT_NEAR(st.value, loss.value.item<double>(), 1e-4 * (1 + st.value)) << "update " << step;
  }
  // And the parameters after 12 Adam steps.
  for (const auto& item : model->named_parameters()) {
    const auto& slot = learner.net().table().Get(item.key());
    auto p = item.value().detach();
    if (slot.transposed) p = p.t();
    p = p.contiguous();
    for (size_t j = 0; j < slot.size; ++j) {
      ASSERT_NEAR(learner.net().params()[slot.offset + j], p.data_ptr<float>()[j], 1e-4)
          << item.key() << " element " << j;
    }
  }
}

TrainConfig Tiny(const std::string& backend, int threads) {
  TrainConfig c;
  c.env.num_defenders = 3;
  c.env.num_attackers = 3;
  c.model.embedding.kind = "attention";
  c.model.embedding.hidden = 32;
  c.model.backend = backend;
  c.ppo.num_envs = 8;
  c.ppo.rollout_steps = 64;
  c.ppo.minibatch_size = 512;
  c.run.seed = 11;
  c.run.torch_threads = 1;
  c.run.learner_threads = threads;
  return c;
}

TEST(FusedPpo, TrainingIsBitIdenticalForOneAndTwoThreads) {
  PerimeterPpo one(Tiny("fused", 1)), two(Tiny("fused", 2));
  ASSERT_EQ(two.fused_learner()->threads(), 2);
  for (int i = 0; i < 3; ++i) {
    const auto a = one.Iterate(), b = two.Iterate();
    EXPECT_EQ(a.policy_loss, b.policy_loss) << "iteration " << i;
    EXPECT_EQ(a.value_loss, b.value_loss) << "iteration " << i;
    EXPECT_EQ(a.approx_kl, b.approx_kl) << "iteration " << i;
  }
  EXPECT_EQ(one.ParameterChecksum(), two.ParameterChecksum());
  EXPECT_EQ(one.EnvStateHash(), two.EnvStateHash());
}

TEST(FusedPpo, CheckpointsLoadInEitherBackend) {
  PerimeterPpo fast(Tiny("fused", 1)), torch_run(Tiny("torch", 1));
  // Same initial weights: the fused backend starts from torch's initialisation.
  EXPECT_EQ(fast.ParameterChecksum(), torch_run.ParameterChecksum());
  fast.Iterate();
  torch_run.LoadCheckpointBytes(fast.CheckpointBytes());
  EXPECT_EQ(torch_run.ParameterChecksum(), fast.ParameterChecksum());
  torch_run.Iterate();  // continues with Adam's moments from the fused run
  PerimeterPpo back(Tiny("fused", 2));
  back.LoadCheckpointBytes(torch_run.CheckpointBytes());
  EXPECT_EQ(back.ParameterChecksum(), torch_run.ParameterChecksum());
  // Adam's step count came through the torch run's optimizer: one iteration of each.
  EXPECT_EQ(back.fused_learner()->adam().step(), 2 * fast.fused_learner()->adam().step());
  back.Iterate();
  EXPECT_TRUE(std::isfinite(back.ParameterChecksum()));
}

// Not only from the initial weights: from a state a few iterations into training (its
// rollouts, GAE, shuffles, update and Adam moments), both backends take the same next
// iterations to float rounding. This is the check behind docs/reproduction-fig3.2.md's
// "the backends differ only by rounding, amplified by the training's chaos".
TEST(FusedPpo, FromAMidTrainingCheckpointBothBackendsTakeTheSameNextIterations) {
  PerimeterPpo trained(Tiny("fused", 1));
  for (int i = 0; i < 4; ++i) trained.Iterate();
  const auto bytes = trained.CheckpointBytes();
  PerimeterPpo fast(Tiny("fused", 2)), torch_run(Tiny("torch", 1));
  fast.LoadCheckpointBytes(bytes);
  torch_run.LoadCheckpointBytes(bytes);
  for (int i = 0; i < 2; ++i) {
    const auto a = fast.Iterate(), b = torch_run.Iterate();
    const auto near = [](double x, double y) { return std::abs(x - y) <= 1e-4 * (1 + std::abs(y)); };
    EXPECT_PRED2(near, a.policy_loss, b.policy_loss) << "iteration " << i;
    EXPECT_PRED2(near, a.value_loss, b.value_loss) << "iteration " << i;
    EXPECT_PRED2(near, a.entropy, b.entropy) << "iteration " << i;
    EXPECT_PRED2(near, a.approx_kl, b.approx_kl) << "iteration " << i;
    EXPECT_PRED2(near, a.explained_variance, b.explained_variance) << "iteration " << i;
  }
  EXPECT_NEAR(fast.ParameterChecksum(), torch_run.ParameterChecksum(),
              1e-4 * (1 + std::abs(torch_run.ParameterChecksum())));
}

}  // namespace
}  // namespace counterswarm::rl::ppo
