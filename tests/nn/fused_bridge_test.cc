// The fused backend (fused/) against libtorch: every network's outputs and gradients
// against autograd (padded and all-masked sets, one element, large inputs), Adam and the
// gradient clip against torch.optim, and the parameter / Adam-state bridge both ways.
#include "counterswarm/nn/fused_bridge.h"

#include <cmath>
#include <random>
#include <sstream>

#include <gtest/gtest.h>

#include "counterswarm/nn/actor_critic.h"
#include "counterswarm/fused/adam.h"
#include "counterswarm/nn/fused_bridge.h"
#include "support/error_of.h"
#include "support/random_floats.h"

namespace counterswarm::nn {
namespace {

using fused::AcInput;
using fused::Act;
using fused::Adam;
using fused::ClipGradNorm;
using fused::Context;
using fused::ParamSlot;

// ---------------------------------------------------------------- networks vs autograd

struct Case {
  std::string kind, critic = "mean", act = "tanh";
  bool share = false, bound_mean = false;
  int extra = 0;  // centralized critic input width
  bool critic_sets = false;
};

std::string Name(const Case& c) {
  std::ostringstream s;
  s << c.kind << "_critic_" << (c.share ? "shared" : c.critic) << "_" << c.act
    << (c.bound_mean ? "_bound" : "") << (c.extra ? "_central" : "")
    << (c.critic_sets ? "_sets" : "");
  return s.str();
}

ModelConfig ConfigOf(const Case& c) {
  ModelConfig m;
  m.embedding.kind = c.kind;
  m.embedding.hidden = 24;
  m.embedding.set_dim = 16;
  m.embedding.hidden_layers = 2;
  m.embedding.phi_layers = 1;
  m.embedding.activation = c.act;
  m.share_embedding = c.share;
  m.critic_embedding = c.share ? "same" : c.critic;
  m.bound_mean = c.bound_mean;
  return m;
}

// 40 samples of 5 teammate and 6 attacker slots with every mask pattern that matters: full,
// random, all-masked teammates, all-masked attackers, both empty, exactly one element, and
// large magnitudes.
SetBatch EdgeBatch(int64_t b, const SetDims& d, int seed) {
  torch::manual_seed(seed);
  SetBatch s{torch::randn({b, d.self_dim}), torch::randn({b, d.max_mates, d.mate_dim}),
             (torch::rand({b, d.max_mates}) < 0.6).to(torch::kFloat32),
             torch::randn({b, d.max_foes, d.foe_dim}),
             (torch::rand({b, d.max_foes}) < 0.6).to(torch::kFloat32)};
  s.mate_mask[0].fill_(1);
  s.foe_mask[0].fill_(1);
  s.mate_mask[1].fill_(0);
  s.foe_mask[2].fill_(0);
  s.mate_mask[3].fill_(0);
  s.foe_mask[3].fill_(0);
  s.mate_mask[4].fill_(0);
  s.mate_mask[4][2] = 1;
  s.foe_mask[4].fill_(0);
  s.foe_mask[4][5] = 1;
  s.self[5].mul_(50);
  s.mates[5].mul_(50);
  s.foes[5].mul_(50);
  return s;
}

class FusedNetworkTest : public ::testing::TestWithParam<Case> {};

TEST_P(FusedNetworkTest, OutputsAndGradientsMatchAutograd) {
  const Case c = GetParam();
  const SetDims dims{2, 5, 2, 6, 3};
  const int actions = 3;
  torch::manual_seed(7);
  ActorCritic model(ConfigOf(c), dims, actions, c.extra);
  if (c.critic_sets) {
    // A stand-in for the perimeter's rewrite: shift and scale the sets, zero the padding.
    model->set_critic_sets([](const SetBatch& o) {
      return SetBatch{o.self, (o.mates * 0.5 + 1) * o.mate_mask.unsqueeze(-1), o.mate_mask,
                      (o.foes - 0.25) * o.foe_mask.unsqueeze(-1), o.foe_mask};
    });
  }
  const int64_t b = 40;
  const SetBatch batch = EdgeBatch(b, dims, 3);
  const torch::Tensor extra = c.extra ? torch::randn({b, c.extra}) : torch::Tensor();
  const auto r_mu = torch::randn({b, actions}), r_v = torch::randn({b});

  auto [mu, value] = model->MeanAndValue(batch, extra);
  ((mu * r_mu).sum() + (value * r_v).sum()).backward();

  ActorCritic& m = model;
  ActorCriticImpl& impl = *m;
  fused::ActorCritic net(NetSpecOf(ConfigOf(c), dims, actions, c.extra));
  CopyFromTorch(impl, &net);
  const SetBatch view = model->CriticView(batch, extra);
  const SetBatch critic{view.self.contiguous(), view.mates.contiguous(),
                        view.mate_mask.contiguous(), view.foes.contiguous(),
                        view.foe_mask.contiguous()};
  const AcInput in{SetInputOf(batch), SetInputOf(critic)};
  std::vector<int64_t> idx(b);
  for (int64_t i = 0; i < b; ++i) idx[i] = b - 1 - i;  // any row order
  Context ctx;
  std::vector<float> f_mu(b * actions), f_v(b), grad(net.num_params(), 0.f);
  net.Forward(ctx, in, idx.data(), b, f_mu.data(), f_v.data());
  std::vector<float> dmu(b * actions), dv(b);
  for (int64_t i = 0; i < b; ++i) {
    for (int a = 0; a < actions; ++a) dmu[i * actions + a] = r_mu[idx[i]][a].item<float>();
    dv[i] = r_v[idx[i]].item<float>();
  }
  net.Backward(ctx, dmu.data(), dv.data(), grad.data());

  for (int64_t i = 0; i < b; ++i) {
    for (int a = 0; a < actions; ++a) {
      const float want = mu[idx[i]][a].item<float>();
      ASSERT_NEAR(f_mu[i * actions + a], want, 1e-5 * (1 + std::fabs(want))) << "row " << idx[i];
    }
    const float want = value[idx[i]].item<float>();
    ASSERT_NEAR(f_v[i], want, 1e-5 * (1 + std::fabs(want))) << "row " << idx[i];
  }
  for (const auto& item : impl.named_parameters()) {
    if (item.key() == "log_std") continue;  // the loss's, not the network's
    const ParamSlot& slot = net.table().Get(item.key());
    auto g = item.value().grad();
    ASSERT_TRUE(g.defined()) << item.key();
    if (slot.transposed) g = g.t();
    g = g.contiguous();
    const double scale = 1.0 + g.abs().max().item<double>();
    for (size_t j = 0; j < slot.size; ++j) {
      ASSERT_NEAR(grad[slot.offset + j], g.data_ptr<float>()[j], 2e-5 * scale)
          << item.key() << " element " << j;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(
    Architectures, FusedNetworkTest,
    ::testing::Values(Case{"concat"}, Case{"mean"}, Case{"attention"},
                      Case{"attention", "attention", "relu"}, Case{"mean", "concat", "relu"},
                      Case{"attention", "same", "tanh", true}, Case{"concat", "same", "tanh", true},
                      Case{"mean", "mean", "tanh", false, true},
                      Case{"attention", "mean", "tanh", false, false, 7, true},
                      Case{"concat", "attention", "tanh", false, true, 4, false}),
    [](const auto& p) { return Name(p.param); });

TEST(FusedNetwork, FlatObservationRunsAsAnMlp) {
  // An env without sets (the flight env): concat on `self` alone.
  const SetDims dims{9, 0, 1, 0, 1};
  ModelConfig cfg;
  cfg.embedding.kind = "concat";
  cfg.critic_embedding = "same";
  torch::manual_seed(2);
  ActorCritic model(cfg, dims, 4, 0);
  const SetBatch batch{torch::randn({11, 9}), torch::zeros({11, 0, 1}), torch::zeros({11, 0}),
                       torch::zeros({11, 0, 1}), torch::zeros({11, 0})};
  auto [mu, value] = model->MeanAndValue(batch, {});
  fused::ActorCritic net(NetSpecOf(cfg, dims, 4, 0));
  ActorCriticImpl& impl = *model;
  CopyFromTorch(impl, &net);
  Context ctx;
  std::vector<int64_t> idx = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10};
  std::vector<float> f_mu(44), f_v(11);
  const AcInput in{SetInputOf(batch), SetInputOf(batch)};
  net.Forward(ctx, in, idx.data(), 11, f_mu.data(), f_v.data());
  for (int i = 0; i < 11; ++i) EXPECT_NEAR(f_v[i], value[i].item<float>(), 1e-5);
  for (int i = 0; i < 44; ++i) EXPECT_NEAR(f_mu[i], mu.flatten()[i].item<float>(), 1e-5);
}

// ---------------------------------------------------------------- Adam, clip, bridge

TEST(FusedAdam, StepsEqualTorchOptimAdam) {
  torch::manual_seed(4);
  auto p = torch::randn({257}).requires_grad_(true);
  torch::optim::Adam opt({p}, torch::optim::AdamOptions(3e-3).eps(1e-5));
  std::vector<float> fp(p.data_ptr<float>(), p.data_ptr<float>() + 257);
  Adam adam(257);
  for (int step = 0; step < 6; ++step) {
    const auto g = torch::randn({257}) * (step + 1);
    p.mutable_grad() = g.clone();
    opt.step();
    adam.Step(fp.data(), g.data_ptr<float>(), 3e-3, 1e-5);
  }
  for (int i = 0; i < 257; ++i) ASSERT_NEAR(fp[i], p[i].item<float>(), 1e-6) << i;
}

TEST(FusedAdam, ClipMatchesClipGradNorm) {
  torch::manual_seed(5);
  for (double max_norm : {0.5, 1e3}) {
    auto a = torch::randn({30}).requires_grad_(true), b = torch::randn({7}).requires_grad_(true);
    a.mutable_grad() = torch::randn({30});
    b.mutable_grad() = torch::randn({7});
    std::vector<float> g(37);
    std::copy_n(a.grad().data_ptr<float>(), 30, g.begin());
    std::copy_n(b.grad().data_ptr<float>(), 7, g.begin() + 30);
    const double norm = ClipGradNorm(g.data(), g.size(), max_norm);
    const double want =
        torch::nn::utils::clip_grad_norm_(std::vector<torch::Tensor>{a, b}, max_norm);
    EXPECT_NEAR(norm, want, 1e-5 * want);
    for (int i = 0; i < 30; ++i) EXPECT_NEAR(g[i], a.grad()[i].item<float>(), 1e-6);
    for (int i = 0; i < 7; ++i) EXPECT_NEAR(g[30 + i], b.grad()[i].item<float>(), 1e-6);
  }
}

TEST(FusedBridge, ParametersAndAdamStateRoundTripThroughTorch) {
  const SetDims dims{2, 3, 2, 4, 3};
  ModelConfig cfg;
  torch::manual_seed(9);
  ActorCritic a(cfg, dims, 2, 5), b(cfg, dims, 2, 5);
  fused::ActorCritic net(NetSpecOf(cfg, dims, 2, 5));
  CopyFromTorch(*a, &net);
  CopyToTorch(net, b.get());
  const auto pa = a->parameters(), pb = b->parameters();
  ASSERT_EQ(pa.size(), pb.size());
  for (size_t i = 0; i < pa.size(); ++i) EXPECT_TRUE(torch::equal(pa[i], pb[i])) << i;

  Adam adam(net.num_params());
  const auto g = ::counterswarm::testing::RandomFloats(net.num_params(), 11);
  adam.Step(net.params(), g.data(), 1e-3, 1e-5);
  adam.Step(net.params(), g.data(), 1e-3, 1e-5);
  torch::optim::Adam opt(b->parameters(), torch::optim::AdamOptions(1e-3));
  AdamToTorch(adam, net, *b, &opt);
  // Through the serialised form, as a checkpoint does.
  std::ostringstream os;
  {
    torch::serialize::OutputArchive ar;
    opt.save(ar);
    ar.save_to(os);
  }
  torch::optim::Adam opt2(b->parameters(), torch::optim::AdamOptions(1e-3));
  {
    std::istringstream is(os.str());
    torch::serialize::InputArchive ar;
    ar.load_from(is);
    opt2.load(ar);
  }
  Adam back(net.num_params());
  AdamFromTorch(*b, opt2, net, &back);
  EXPECT_EQ(back.step(), 2);
  for (const ParamSlot& slot : net.table().slots()) {
    for (size_t j = slot.offset; j < slot.offset + slot.size; ++j) {
      ASSERT_EQ(back.exp_avg()[j], adam.exp_avg()[j]) << slot.name;
      ASSERT_EQ(back.exp_avg_sq()[j], adam.exp_avg_sq()[j]) << slot.name;
    }
  }
}

TEST(FusedBridge, UnsupportedArchitectureIsAClearError) {
  ModelConfig cfg;
  cfg.embedding.hidden_layers = 40;
  const auto msg = ::counterswarm::testing::ErrorOf([&] { NetSpecOf(cfg, SetDims{}, 2, 0); });
  EXPECT_NE(msg.find("model.hidden_layers = 40"), std::string::npos) << msg;
  EXPECT_NE(msg.find("model.backend = \"torch\""), std::string::npos) << msg;
}

}  // namespace
}  // namespace counterswarm::nn
