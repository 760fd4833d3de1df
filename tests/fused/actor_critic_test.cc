// The fused actor-critic on its own (no libtorch, so the sanitizer build runs it): analytic
// gradients against central finite differences for every embedding, outputs that do not
// depend on padding, on the order of set elements or on how rows are cut into chunks, and
// clear errors for unsupported specs. (Exactness against libtorch autograd:
// tests/nn/fused_bridge_test.cc.)
#include "counterswarm/fused/actor_critic.h"

#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "counterswarm/fused/adam.h"
#include "support/error_of.h"

namespace counterswarm::fused {
namespace {

constexpr int kActions = 2;

NetSpec Spec(const std::string& actor, const std::string& critic, int extra) {
  NetSpec s;
  s.actor.kind = actor;
  s.critic.kind = critic;
  for (EmbeddingSpec* e : {&s.actor, &s.critic}) {
    e->hidden = 8;
    e->set_dim = 16;
  }
  s.dims = {2, 3, 2, 4, 3};
  s.action_dim = kActions;
  s.critic_extra_dim = extra;
  return s;
}

// Observation arrays for `rows` samples, masks with every edge case in the first rows.
struct Obs {
  std::vector<float> self, mates, mate_mask, foes, foe_mask, extra;
  SetInput actor, critic;
};

Obs MakeObs(const NetSpec& spec, int64_t rows, uint32_t seed) {
  std::mt19937 gen(seed);
  std::normal_distribution<float> n(0.f, 1.f);
  std::bernoulli_distribution present(0.6);
  const Dims& d = spec.dims;
  Obs o;
  auto fill = [&](std::vector<float>& v, size_t size) {
    v.resize(size);
    for (auto& x : v) x = n(gen);
  };
  fill(o.self, rows * d.self_dim);
  fill(o.mates, rows * d.max_mates * d.mate_dim);
  fill(o.foes, rows * d.max_foes * d.foe_dim);
  fill(o.extra, rows * std::max(1, spec.critic_extra_dim));
  o.mate_mask.resize(rows * d.max_mates);
  o.foe_mask.resize(rows * d.max_foes);
  for (auto& m : o.mate_mask) m = present(gen) ? 1.f : 0.f;
  for (auto& m : o.foe_mask) m = present(gen) ? 1.f : 0.f;
  for (int j = 0; j < d.max_mates; ++j) o.mate_mask[0 * d.max_mates + j] = 0;  // no mates
  for (int j = 0; j < d.max_foes; ++j) o.foe_mask[1 * d.max_foes + j] = 0;    // no foes
  for (int j = 0; j < d.max_foes; ++j) o.foe_mask[2 * d.max_foes + j] = j == 1;  // one foe
  o.actor = {d, o.self.data(), o.mates.data(), o.mate_mask.data(), o.foes.data(),
             o.foe_mask.data()};
  o.critic = o.actor;
  if (spec.critic_extra_dim > 0) {
    o.critic.dims.self_dim = spec.critic_extra_dim;
    o.critic.self = o.extra.data();
  }
  return o;
}

void RandomParams(ActorCritic& net, uint32_t seed) {
  std::mt19937 gen(seed);
  std::normal_distribution<float> n(0.f, 0.4f);
  for (const auto& slot : net.table().slots()) {
    for (size_t j = 0; j < slot.size; ++j) net.params()[slot.offset + j] = n(gen);
  }
  net.RefreshCopies();
}

// L = Σ wμ·μ + Σ wv·V over the rows (the weights are fixed random numbers).
double Loss(ActorCritic& net, const Obs& o, const std::vector<int64_t>& idx,
            const std::vector<float>& wmu, const std::vector<float>& wv) {
  Context ctx;
  const int64_t n = static_cast<int64_t>(idx.size());
  std::vector<float> mu(n * kActions), v(n);
  net.Forward(ctx, {o.actor, o.critic}, idx.data(), n, mu.data(), v.data());
  double l = 0;
  for (int64_t i = 0; i < n * kActions; ++i) l += double{wmu[i]} * mu[i];
  for (int64_t i = 0; i < n; ++i) l += double{wv[i]} * v[i];
  return l;
}

struct GradCase {
  std::string actor, critic;
  int extra;
};

class FusedGradientTest : public ::testing::TestWithParam<GradCase> {};

TEST_P(FusedGradientTest, AnalyticGradientMatchesFiniteDifferences) {
  const GradCase c = GetParam();
  ActorCritic net(Spec(c.actor, c.critic, c.extra));
  RandomParams(net, 3);
  const int64_t n = 12;
  const Obs o = MakeObs(net.spec(), n, 5);
  std::vector<int64_t> idx(n);
  for (int64_t i = 0; i < n; ++i) idx[i] = (i * 5) % n;
  std::mt19937 gen(9);
  std::normal_distribution<float> nd(0.f, 1.f);
  std::vector<float> wmu(n * kActions), wv(n);
  for (auto& x : wmu) x = nd(gen);
  for (auto& x : wv) x = nd(gen);

  Context ctx;
  std::vector<float> mu(n * kActions), v(n), grad(net.num_params(), 0.f);
  net.Forward(ctx, {o.actor, o.critic}, idx.data(), n, mu.data(), v.data());
  net.Backward(ctx, wmu.data(), wv.data(), grad.data());

  int checked = 0;
  for (const auto& slot : net.table().slots()) {
    if (slot.name == "log_std") continue;  // not part of the network's forward
    for (size_t j = 0; j < slot.size; j += 1 + slot.size / 6) {
      float& p = net.params()[slot.offset + j];
      const float saved = p;
      const float eps = 1e-2f;
      p = saved + eps;
      net.RefreshCopies();
      const double up = Loss(net, o, idx, wmu, wv);
      p = saved - eps;
      net.RefreshCopies();
      const double down = Loss(net, o, idx, wmu, wv);
      p = saved;
      net.RefreshCopies();
      const double numeric = (up - down) / (2.0 * eps);
      const double analytic = grad[slot.offset + j];
      EXPECT_NEAR(analytic, numeric, 3e-3 + 2e-2 * std::fabs(numeric))
          << slot.name << " element " << j;
      ++checked;
    }
  }
  EXPECT_GT(checked, 40);
}

INSTANTIATE_TEST_SUITE_P(Embeddings, FusedGradientTest,
                         ::testing::Values(GradCase{"concat", "concat", 0},
                                           GradCase{"mean", "mean", 5},
                                           GradCase{"attention", "mean", 5},
                                           GradCase{"attention", "attention", 0}),
                         [](const auto& p) { return p.param.actor + "_" + p.param.critic; });

std::vector<float> Outputs(ActorCritic& net, const Obs& o, const std::vector<int64_t>& idx,
                           int64_t chunk) {
  Context ctx;
  const int64_t n = static_cast<int64_t>(idx.size());
  std::vector<float> out(n * (kActions + 1));
  std::vector<float> mu(chunk * kActions), v(chunk);
  for (int64_t b = 0; b < n; b += chunk) {
    const int64_t m = std::min(chunk, n - b);
    net.Forward(ctx, {o.actor, o.critic}, idx.data() + b, m, mu.data(), v.data());
    for (int64_t i = 0; i < m; ++i) {
      for (int a = 0; a < kActions; ++a) out[(b + i) * (kActions + 1) + a] = mu[i * kActions + a];
      out[(b + i) * (kActions + 1) + kActions] = v[i];
    }
  }
  return out;
}

TEST(FusedActorCritic, OutputsDoNotDependOnChunkingPaddingOrElementOrder) {
  for (const std::string kind : {"mean", "attention"}) {
    ActorCritic net(Spec(kind, kind, 0));
    RandomParams(net, 4);
    const int64_t n = 37;
    Obs o = MakeObs(net.spec(), n, 6);
    std::vector<int64_t> idx(n);
    for (int64_t i = 0; i < n; ++i) idx[i] = i;
    const auto whole = Outputs(net, o, idx, 64);
    // Rows are independent: cutting them into chunks of 5 changes nothing, bit for bit.
    EXPECT_EQ(Outputs(net, o, idx, 5), whole) << kind;
    // Padding (masked slots) may hold anything.
    const Dims& d = net.spec().dims;
    for (size_t j = 0; j < o.foe_mask.size(); ++j) {
      if (o.foe_mask[j] < 0.5f) {
        for (int c = 0; c < d.foe_dim; ++c) o.foes[j * d.foe_dim + c] = 1e6f;
      }
    }
    EXPECT_EQ(Outputs(net, o, idx, 64), whole) << kind;
    // Reversing every row's attacker slots permutes the set: same outputs up to rounding.
    for (int64_t r = 0; r < n; ++r) {
      for (int j = 0; j < d.max_foes / 2; ++j) {
        const int k = d.max_foes - 1 - j;
        std::swap(o.foe_mask[r * d.max_foes + j], o.foe_mask[r * d.max_foes + k]);
        for (int c = 0; c < d.foe_dim; ++c) {
          std::swap(o.foes[(r * d.max_foes + j) * d.foe_dim + c],
                    o.foes[(r * d.max_foes + k) * d.foe_dim + c]);
        }
      }
    }
    const auto permuted = Outputs(net, o, idx, 64);
    for (size_t i = 0; i < whole.size(); ++i) EXPECT_NEAR(permuted[i], whole[i], 1e-5) << kind;
  }
}

TEST(FusedActorCritic, UnsupportedSpecsAreClearErrors) {
  NetSpec s = Spec("attention", "mean", 4);
  s.share_embedding = true;
  EXPECT_NE(testing::ErrorOf([&] { ActorCritic net(s); }).find("shared embedding"),
            std::string::npos);
  s = Spec("transformer", "mean", 0);
  EXPECT_NE(testing::ErrorOf([&] { ActorCritic net(s); }).find("no embedding 'transformer'"),
            std::string::npos);
}

TEST(FusedAdam, FirstStepMovesEachParameterByTheStepSize) {
  // Adam's first step is lr·sign(g) (up to eps): m̂ = g, v̂ = g².
  Adam adam(3);
  std::vector<float> p = {1.f, 2.f, 3.f};
  const std::vector<float> g = {0.5f, -2.f, 0.f};
  adam.Step(p.data(), g.data(), 0.1, 1e-8);
  EXPECT_NEAR(p[0], 0.9f, 1e-6);
  EXPECT_NEAR(p[1], 2.1f, 1e-6);
  EXPECT_EQ(p[2], 3.f);
  EXPECT_EQ(adam.step(), 1);
  std::vector<float> big = {3.f, 4.f};
  EXPECT_NEAR(ClipGradNorm(big.data(), 2, 1.0), 5.0, 1e-9);
  EXPECT_NEAR(big[0], 0.6f, 1e-6);
  EXPECT_NEAR(big[1], 0.8f, 1e-6);
}

}  // namespace
}  // namespace counterswarm::fused
