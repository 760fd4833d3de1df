// The fused SAC update (fused/sac.h) against the libtorch reference (bench/sac_torch_
// reference.h: torch::nn::Sequential, autograd, torch::optim::Adam): from the same weights,
// batches and noise, three updates give the same losses and the same parameters (actor,
// both critics, both targets, log α), on batches with terminal flags, stored actions at and
// near ±1 and policy samples deep in tanh's tails; and the rollout action (Act).
//
// Tolerances: the two sides sum in different orders (FMA kernels vs OpenBLAS), so values
// agree to float rounding amplified by three Adam steps. Losses: 1e-4 relative. Parameters:
// |fused − torch| ≤ 1e-4·max|torch| of the tensor + 1e-3·lr — the second term because Adam
// moves a parameter by about lr whatever its gradient's size, so a gradient that is zero up
// to rounding (a ReLU unit hit by one sample) may step differently on the two sides.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <torch/torch.h>

#include "counterswarm/fused/sac.h"
#include "sac_torch_reference.h"

namespace counterswarm::bench {
namespace {

using fused::SacBatch;
using fused::SacConfig;
using fused::SacLearner;

struct Batch {
  torch::Tensor obs, action, reward, next_obs, done, eps_next, eps_cur;
};

Batch MakeBatch(const SacConfig& c, int64_t n, int seed) {
  torch::manual_seed(seed);
  Batch b;
  b.obs = torch::randn({n, c.obs_dim});
  b.next_obs = b.obs + 0.1 * torch::randn({n, c.obs_dim});
  b.action = torch::tanh(2 * torch::randn({n, c.act_dim}));
  // Stored actions at the bounds and just inside them.
  b.action[0].fill_(1.f);
  b.action[1].fill_(-1.f);
  b.action[2].fill_(0.9999f);
  b.action[3].fill_(-0.9995f);
  b.reward = torch::randn({n});
  b.done = (torch::rand({n}) < 0.25).to(torch::kFloat32);
  b.done[0] = 1.f;
  b.done[1] = 0.f;
  b.eps_next = torch::randn({n, c.act_dim});
  b.eps_cur = torch::randn({n, c.act_dim});
  // Policy samples far out (|u| ≈ 3-4: 1 − a² ≈ 1e-3 still well above the 1e-6 floor, so
  // one ulp of tanh does not decide the log).
  b.eps_cur[4].fill_(4.f);
  b.eps_cur[5].fill_(-4.f);
  b.eps_next[6].fill_(4.f);
  return b;
}

SacBatch ViewOf(const Batch& b) {
  SacBatch v;
  v.n = b.obs.size(0);
  v.obs = b.obs.data_ptr<float>();
  v.action = b.action.data_ptr<float>();
  v.reward = b.reward.data_ptr<float>();
  v.next_obs = b.next_obs.data_ptr<float>();
  v.done = b.done.data_ptr<float>();
  return v;
}

// Every parameter of `m` against its fused slot; keeps the worst |diff| / max|tensor|.
void CompareModule(torch::nn::Module& m, const std::string& prefix,
                   const fused::ParamTable& table, const float* params, double lr,
                   double* worst) {
  for (const auto& item : m.named_parameters()) {
    const fused::ParamSlot& slot = table.Get(prefix + "." + item.key());
    torch::Tensor t = item.value().detach().contiguous();
    if (slot.transposed) t = t.t().contiguous();
    const float* tp = t.data_ptr<float>();
    const double scale = t.abs().max().item<double>();
    const double tol = 1e-4 * scale + 1e-3 * lr;
    for (size_t j = 0; j < slot.size; ++j) {
      const double d = std::fabs(double{params[slot.offset + j]} - tp[j]);
      *worst = std::max(*worst, d / scale);
      EXPECT_LE(d, tol) << slot.name << "[" << j << "]: fused " << params[slot.offset + j]
                        << " torch " << tp[j];
      if (d > tol) return;  // one message per tensor is enough
    }
  }
}

struct Case {
  std::string name;
  int obs_dim, act_dim, hidden, layers;
  int64_t batch;
};

class FusedSacTest : public ::testing::TestWithParam<Case> {};

TEST_P(FusedSacTest, ThreeUpdatesMatchLibtorch) {
  const Case k = GetParam();
  torch::set_num_threads(1);
  SacConfig c;
  c.obs_dim = k.obs_dim;
  c.act_dim = k.act_dim;
  c.hidden = k.hidden;
  c.hidden_layers = k.layers;
  // A larger τ than the default so the targets move measurably in three steps.
  c.tau = 0.1;
  torch::manual_seed(11);
  TorchSac ref(c);
  SacLearner fused(c);
  ref.CopyTo(&fused);
  {
    // The rollout's action: the same squashed sample as the reference's.
    const Batch b = MakeBatch(c, k.batch, 99);
    torch::NoGradGuard no_grad;
    const torch::Tensor want = ref.Sample(b.obs, b.eps_cur).first.contiguous();
    std::vector<float> got(k.batch * c.act_dim);
    fused.Act(b.obs.data_ptr<float>(), k.batch, b.eps_cur.data_ptr<float>(), got.data());
    for (size_t j = 0; j < got.size(); ++j) {
      ASSERT_NEAR(got[j], want.data_ptr<float>()[j], 1e-5) << j;
    }
  }
  for (int step = 0; step < 3; ++step) {
    const Batch b = MakeBatch(c, k.batch, 100 + step);
    const auto want = ref.Update(b.obs, b.action, b.reward, b.next_obs, b.done, b.eps_next,
                                 b.eps_cur);
    const auto got =
        fused.Update(ViewOf(b), b.eps_next.data_ptr<float>(), b.eps_cur.data_ptr<float>());
    auto near = [](double x, double y) { return std::fabs(x - y) <= 1e-4 * (1 + std::fabs(y)); };
    EXPECT_TRUE(near(got.qf1_loss, want.qf1_loss)) << step << ": " << got.qf1_loss << " vs "
                                                   << want.qf1_loss;
    EXPECT_TRUE(near(got.qf2_loss, want.qf2_loss)) << step << ": " << got.qf2_loss << " vs "
                                                   << want.qf2_loss;
    EXPECT_TRUE(near(got.critic_loss, want.critic_loss)) << step;
    EXPECT_TRUE(near(got.actor_loss, want.actor_loss)) << step << ": " << got.actor_loss
                                                       << " vs " << want.actor_loss;
    EXPECT_TRUE(near(got.alpha_loss, want.alpha_loss)) << step << ": " << got.alpha_loss
                                                       << " vs " << want.alpha_loss;
    EXPECT_NEAR(got.alpha, want.alpha, 1e-6 * want.alpha) << step;
  }
  double worst = 0;
  CompareModule(*ref.actor(), "actor", fused.actor_table(), fused.actor_params(), c.actor_lr,
                &worst);
  CompareModule(*ref.qf1(), "qf1", fused.critic_table(), fused.critic_params(), c.critic_lr,
                &worst);
  CompareModule(*ref.qf2(), "qf2", fused.critic_table(), fused.critic_params(), c.critic_lr,
                &worst);
  CompareModule(*ref.qf1_target(), "qf1", fused.critic_table(), fused.target_params(),
                c.critic_lr, &worst);
  CompareModule(*ref.qf2_target(), "qf2", fused.critic_table(), fused.target_params(),
                c.critic_lr, &worst);
  EXPECT_NEAR(fused.log_alpha(), ref.log_alpha().item<float>(), 1e-6);
  std::printf("worst |fused - torch| / max|tensor| over all parameters: %.3g\n", worst);
}

INSTANTIATE_TEST_SUITE_P(Sizes, FusedSacTest,
                         ::testing::Values(Case{"small", 5, 3, 32, 2, 48},
                                           Case{"one_layer", 7, 2, 24, 1, 33},
                                           Case{"dogfight", 16, 4, 256, 2, 256},
                                           // 3 chunks of the fused update, the last partial
                                           Case{"chunks", 6, 2, 32, 2, 300}),
                         [](const auto& p) { return p.param.name; });

}  // namespace
}  // namespace counterswarm::bench
