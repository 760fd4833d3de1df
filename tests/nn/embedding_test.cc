// Set embeddings and the actor-critic: invariances, edge cases, shapes, bad input.
#include "counterswarm/nn/embedding.h"

#include <array>
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "counterswarm/common/check.h"
#include "counterswarm/nn/actor_critic.h"
#include "support/error_of.h"

namespace counterswarm::nn {
namespace {

SetDims Dims(int mates, int foes) { return {2, mates, 2, foes, 3}; }

int64_t ParameterCount(const ActorCritic& ac) {
  int64_t n = 0;
  for (const auto& p : ac->parameters()) n += p.numel();
  return n;
}

EmbeddingConfig Config(const std::string& kind) {
  EmbeddingConfig c;
  c.kind = kind;
  c.hidden = 16;
  c.set_dim = 8;
  return c;
}

// A random batch; row b has live_mates[b] present teammates and live_foes[b] live attackers
// in the first slots, padding after.
SetBatch RandomBatch(int64_t b, int64_t m, int64_t o, int seed) {
  torch::manual_seed(seed);
  SetBatch s{torch::randn({b, 2}), torch::randn({b, m, 2}), torch::ones({b, m}),
             torch::randn({b, o, 3}), torch::ones({b, o})};
  s.foes.select(2, 2).fill_(1.0);  // alive flags
  return s;
}

torch::Tensor Forward(Embedding& e, const SetBatch& b) {
  torch::NoGradGuard g;
  return e->forward(b);
}

class SetEmbeddingTest : public ::testing::TestWithParam<std::string> {};

TEST_P(SetEmbeddingTest, InvariantToPermutingEachSet) {
  torch::manual_seed(1);
  auto e = MakeEmbedding(Config(GetParam()), Dims(5, 6));
  auto b = RandomBatch(4, 5, 6, 2);
  b.mate_mask[1][4] = 0;  // some padding too
  b.foe_mask[2][0] = 0;
  const auto y = Forward(e, b);
  auto pm = torch::tensor({3, 0, 4, 1, 2}, torch::kInt64);
  auto po = torch::tensor({5, 2, 0, 1, 4, 3}, torch::kInt64);
  SetBatch p{b.self, b.mates.index_select(1, pm), b.mate_mask.index_select(1, pm),
             b.foes.index_select(1, po), b.foe_mask.index_select(1, po)};
  EXPECT_TRUE(torch::allclose(y, Forward(e, p), 1e-5, 1e-5));
}

TEST_P(SetEmbeddingTest, InvariantToPaddingAndMaskedContent) {
  torch::manual_seed(1);
  auto e = MakeEmbedding(Config(GetParam()), Dims(3, 4));
  auto b = RandomBatch(3, 3, 4, 3);
  const auto y = Forward(e, b);
  // Append padded slots full of garbage, masked out.
  SetBatch padded{b.self, torch::cat({b.mates, 100 * torch::randn({3, 4, 2})}, 1),
                  torch::cat({b.mate_mask, torch::zeros({3, 4})}, 1),
                  torch::cat({b.foes, -50 * torch::randn({3, 7, 3})}, 1),
                  torch::cat({b.foe_mask, torch::zeros({3, 7})}, 1)};
  EXPECT_TRUE(torch::allclose(y, Forward(e, padded), 1e-5, 1e-5));
}

TEST_P(SetEmbeddingTest, VariableCountsMatchUnpaddedRows) {
  // Rows with different numbers of live entries in one padded batch give the same output as
  // each row alone, unpadded.
  torch::manual_seed(1);
  auto e = MakeEmbedding(Config(GetParam()), Dims(4, 5));
  auto b = RandomBatch(3, 4, 5, 4);
  const int live_m[3] = {4, 2, 0}, live_o[3] = {5, 1, 3};
  for (int r = 0; r < 3; ++r) {
    b.mate_mask[r].slice(0, live_m[r]).fill_(0);
    b.foe_mask[r].slice(0, live_o[r]).fill_(0);
  }
  const auto y = Forward(e, b);
  for (int r = 0; r < 3; ++r) {
    SetBatch one{b.self.slice(0, r, r + 1), b.mates.slice(0, r, r + 1).slice(1, 0, live_m[r]),
                 torch::ones({1, live_m[r]}), b.foes.slice(0, r, r + 1).slice(1, 0, live_o[r]),
                 torch::ones({1, live_o[r]})};
    EXPECT_TRUE(torch::allclose(y[r], Forward(e, one)[0], 1e-5, 1e-5)) << "row " << r;
  }
}

TEST_P(SetEmbeddingTest, DiffersWhenTheSetDiffers) {
  torch::manual_seed(1);
  auto e = MakeEmbedding(Config(GetParam()), Dims(3, 4));
  auto b = RandomBatch(2, 3, 4, 5);
  const auto y = Forward(e, b);
  auto moved = b;
  moved.foes = b.foes.clone();
  moved.foes[0][1][0] += 0.5;  // one attacker of row 0 moves
  const auto y2 = Forward(e, moved);
  EXPECT_GT((y[0] - y2[0]).abs().max().item<float>(), 1e-4);
  EXPECT_TRUE(torch::allclose(y[1], y2[1]));
  auto killed = b;
  killed.foe_mask = b.foe_mask.clone();
  killed.foe_mask[0][2] = 0;  // one attacker fewer
  EXPECT_GT((y[0] - Forward(e, killed)[0]).abs().max().item<float>(), 1e-4);
  auto mate = b;
  mate.mates = b.mates.clone();
  mate.mates[0][0][1] -= 0.7;
  EXPECT_GT((y[0] - Forward(e, mate)[0]).abs().max().item<float>(), 1e-4);
}

TEST_P(SetEmbeddingTest, EdgeCasesAreFiniteWithFiniteGradients) {
  torch::manual_seed(1);
  for (int mates : {0, 1, 4}) {
    auto e = MakeEmbedding(Config(GetParam()), Dims(mates, 3));
    auto b = RandomBatch(4, mates, 3, 6);
    b.foe_mask[0].fill_(0);      // all attackers dead
    b.foe_mask[1].fill_(0);
    b.foe_mask[1][2] = 1;        // a single live attacker
    if (mates > 0) b.mate_mask[2].fill_(0);  // no teammate heard
    b.mate_mask[3].fill_(0);
    b.foe_mask[3].fill_(0);      // everything masked
    auto y = e->forward(b);
    EXPECT_EQ(y.size(0), 4);
    EXPECT_EQ(y.size(1), e->output_dim());
    EXPECT_TRUE(torch::isfinite(y).all().item<bool>()) << "mates " << mates;
    y.sum().backward();
    for (const auto& p : e->parameters()) {
      if (p.grad().defined()) {
        EXPECT_TRUE(torch::isfinite(p.grad()).all().item<bool>());
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Sets, SetEmbeddingTest, ::testing::Values("mean", "attention"));

TEST(AttentionEmbedding, WeightsAreASoftmaxOverLiveAttackersOnly) {
  torch::manual_seed(1);
  auto cfg = Config("attention");
  AttentionEmbeddingImpl e(cfg, Dims(2, 4));
  auto b = RandomBatch(2, 2, 4, 7);
  b.foe_mask[0][1] = 0;
  b.foe_mask[1].fill_(0);
  torch::NoGradGuard g;
  e.forward(b);
  const auto& w = e.last_weights();  // B × 3 × 4
  ASSERT_EQ(w.size(1), 3);
  EXPECT_NEAR(w[0].sum(1).min().item<float>(), 1.0f, 1e-5);
  EXPECT_NEAR(w[0].sum(1).max().item<float>(), 1.0f, 1e-5);
  EXPECT_EQ(w[0].select(1, 1).abs().max().item<float>(), 0.0f);  // dead attacker: weight 0
  EXPECT_EQ(w[1].abs().max().item<float>(), 0.0f);               // no live attacker: all 0
}

TEST(MaskedMean, EmptySetIsZeroAndMeanOtherwise) {
  auto x = torch::tensor({1.f, 2.f, 3.f, 4.f}).reshape({2, 2, 1});
  auto mask = torch::tensor({1.f, 1.f, 0.f, 0.f}).reshape({2, 2});
  auto m = MaskedMean(x, mask);
  EXPECT_FLOAT_EQ(m[0][0].item<float>(), 1.5f);
  EXPECT_FLOAT_EQ(m[1][0].item<float>(), 0.0f);
}

TEST(ConcatEmbedding, RefusesAnotherSwarmSizeClearly) {
  auto e = MakeEmbedding(Config("concat"), Dims(9, 10));
  auto ok = RandomBatch(2, 9, 10, 8);
  EXPECT_EQ(Forward(e, ok).size(1), 16);
  auto bigger = RandomBatch(2, 19, 20, 8);
  const std::string msg = testing::ErrorOf([&] { Forward(e, bigger); });
  EXPECT_NE(msg.find("concat"), std::string::npos) << msg;
  EXPECT_NE(msg.find("10 defenders vs 10 attackers"), std::string::npos) << msg;
}

TEST(ConcatEmbedding, IsNotPermutationInvariant) {
  // Sanity check of the invariance test above: flattening in index order does see order.
  torch::manual_seed(3);
  auto e = MakeEmbedding(Config("concat"), Dims(2, 3));
  auto b = RandomBatch(1, 2, 3, 9);
  auto p = b;
  p.foes = b.foes.flip({1});
  EXPECT_GT((Forward(e, b) - Forward(e, p)).abs().max().item<float>(), 1e-4);
}

TEST(Embedding, BadConfigAndShapesAreErrors) {
  auto c = Config("transformer");
  EXPECT_THROW(MakeEmbedding(c, Dims(2, 2)), Error);
  auto mean = MakeEmbedding(Config("mean"), Dims(2, 2));
  auto b = RandomBatch(1, 2, 2, 1);
  b.foes = torch::randn({1, 2, 4});  // wrong feature width
  EXPECT_THROW(Forward(mean, b), Error);
  SetBatch missing;
  EXPECT_THROW(missing.CheckShapes(), Error);
}

TEST(ActorCritic, GaussianLogProbAndEntropyMatchTheFormula) {
  ModelConfig mc;
  mc.embedding = Config("mean");
  mc.init_log_std = -0.3;
  ActorCritic ac(mc, Dims(2, 3), 2, 0);
  auto mean = torch::tensor({{0.1f, -0.2f}});
  auto act = torch::tensor({{0.5f, 0.3f}});
  const double s = std::exp(-0.3);
  double expect = 0;
  for (auto [m, a] : {std::pair{0.1, 0.5}, std::pair{-0.2, 0.3}}) {
    const double z = (a - m) / s;
    expect += -0.5 * z * z - std::log(s) - 0.5 * std::log(2 * std::numbers::pi);
  }
  EXPECT_NEAR(ac->LogProb(mean, act).item<double>(), expect, 1e-5);
  EXPECT_NEAR(ac->Entropy().item<double>(),
              2 * (0.5 + 0.5 * std::log(2 * std::numbers::pi) + std::log(s)), 1e-5);
}

TEST(ActorCritic, ShapesInitAndSharing) {
  ModelConfig mc;
  mc.embedding = Config("attention");
  ActorCritic separate(mc, Dims(3, 4), 2, 3);
  auto b = RandomBatch(5, 3, 4, 2);
  auto extra = torch::randn({5, 3});
  auto [mu, v] = separate->MeanAndValue(b, extra);
  EXPECT_EQ(mu.sizes(), (std::vector<int64_t>{5, 2}));
  EXPECT_EQ(v.sizes(), (std::vector<int64_t>{5}));
  // Policy output layer gain 0.01: the initial mean action is close to 0.
  EXPECT_LT(mu.abs().max().item<float>(), 0.1f);
  EXPECT_TRUE(torch::allclose(separate->Value(b, extra), v));
  EXPECT_THROW(separate->Value(b, torch::Tensor()), Error);  // centralized input missing
  // The centralized critic reads the global view: team features in place of `self`, the
  // sets as observed unless the env rewrites them.
  const auto view = separate->CriticView(b, extra);
  EXPECT_TRUE(torch::allclose(view.self, extra));
  EXPECT_TRUE(torch::equal(view.foes, b.foes));
  separate->set_critic_sets([](const SetBatch& o) {
    return SetBatch{o.self, o.mates, o.mate_mask, o.foes * 2, o.foe_mask};
  });
  EXPECT_TRUE(torch::allclose(separate->CriticView(b, extra).foes, b.foes * 2));
  EXPECT_TRUE(torch::allclose(separate->CriticView(b, extra).self, extra));
  mc.share_embedding = true;
  EXPECT_THROW(ActorCritic(mc, Dims(3, 4), 2, 0), Error);  // one trunk cannot be two kinds
  mc.critic_embedding = "same";
  EXPECT_THROW(ActorCritic(mc, Dims(3, 4), 2, 3), Error);  // shared trunk + global critic
  ActorCritic shared(mc, Dims(3, 4), 2, 0);
  ModelConfig unshared = mc;
  unshared.share_embedding = false;
  ActorCritic separate0(unshared, Dims(3, 4), 2, 0);
  EXPECT_LT(ParameterCount(shared), ParameterCount(separate0));
}

}  // namespace
}  // namespace counterswarm::nn

namespace counterswarm::nn {
namespace {

TEST(ActorCritic, CriticMayUseAnotherEmbeddingKind) {
  ModelConfig same;
  same.embedding = Config("attention");
  same.critic_embedding = "same";
  ModelConfig mean_critic = same;
  mean_critic.critic_embedding = "mean";
  ActorCritic a(same, Dims(3, 4), 2, 5);
  ActorCritic b(mean_critic, Dims(3, 4), 2, 5);
  EXPECT_LT(ParameterCount(b), ParameterCount(a));  // mean φ_O, φ_M instead of f_q, f_k, f_v
  EXPECT_EQ(b->embedding_kind(), "attention");  // the actor keeps its own kind
  const auto obs = RandomBatch(6, 3, 4, 3);
  EXPECT_EQ(b->Mean(obs).sizes(), (std::vector<int64_t>{6, 2}));
  const auto extra = torch::randn({6, 5});
  EXPECT_EQ(b->Value(obs, extra).sizes(), (std::vector<int64_t>{6}));
  mean_critic.critic_embedding = "lstm";
  EXPECT_THROW(mean_critic.Validate(), Error);
  mean_critic.critic_embedding = "mean";
  mean_critic.share_embedding = true;
  EXPECT_THROW(mean_critic.Validate(), Error);  // one trunk cannot be two kinds
}

TEST(SmallBmm, MatchesTorchBmmInValueAndGradient) {
  torch::manual_seed(4);
  // (n, k, m): the generic path and the fixed widths 10, 16, 32 (forward and both grads).
  for (auto [n, k, m] : {std::array<int64_t, 3>{3, 5, 4}, {10, 16, 10}, {11, 10, 16},
                         {4, 16, 32}}) {
    auto a = torch::randn({7, n, k}, torch::requires_grad());
    auto b = torch::randn({7, k, m}, torch::requires_grad());
    auto w = torch::randn({7, n, m});
    auto y = SmallBmm(a, b);
    EXPECT_TRUE(torch::allclose(y, torch::bmm(a, b), 1e-5, 1e-5)) << n << " " << k << " " << m;
    (y * w).sum().backward();
    auto ga = a.grad().clone(), gb = b.grad().clone();
    a.grad().zero_();
    b.grad().zero_();
    (torch::bmm(a, b) * w).sum().backward();
    EXPECT_TRUE(torch::allclose(ga, a.grad(), 1e-5, 1e-5)) << n << " " << k << " " << m;
    EXPECT_TRUE(torch::allclose(gb, b.grad(), 1e-5, 1e-5)) << n << " " << k << " " << m;
  }
  auto a = torch::randn({7, 3, 5});
  // Non-contiguous inputs (a transposed view) work too.
  auto bt = torch::randn({7, 4, 5});
  EXPECT_TRUE(torch::allclose(SmallBmm(a, bt.transpose(1, 2)), torch::bmm(a, bt.transpose(1, 2)),
                              1e-5, 1e-5));
  EXPECT_THROW(SmallBmm(a, a), Error);
}

}  // namespace
}  // namespace counterswarm::nn

namespace counterswarm::nn {
namespace {

TEST(ActorCritic, BoundMeanKeepsTheMeanInsideTheUnitBox) {
  ModelConfig mc;
  mc.embedding = Config("mean");
  mc.bound_mean = true;
  ActorCritic ac(mc, Dims(2, 3), 2, 0);
  {
    torch::NoGradGuard g;
    for (auto& p : ac->named_parameters()) {
      if (p.key().find("mu_head") != std::string::npos) p.value().fill_(10.0);  // huge raw μ
    }
  }
  auto mu = ac->Mean(RandomBatch(4, 2, 3, 1));
  EXPECT_LE(mu.abs().max().item<float>(), 1.0f);
  EXPECT_GT(mu.abs().max().item<float>(), 0.9f);
}

}  // namespace
}  // namespace counterswarm::nn
