// The libtorch reference of one SAC update (fused/sac.h describes the update): plain
// torch::nn::Sequential MLPs, torch::optim::Adam and autograd, written the way CleanRL's
// sac_continuous_action.py writes it, with the policy noise passed in. Shared by the
// exactness test (tests/nn/fused_sac_test.cc) and `counterswarm bench sac`, so the two
// measure and check the same thing. Header-only; needs libtorch.
#pragma once

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include <torch/torch.h>

#include "counterswarm/common/check.h"
#include "counterswarm/fused/params.h"
#include "counterswarm/fused/sac.h"

namespace counterswarm::bench {

/// Linear, ReLU, Linear, ..., Linear: parameters "0.weight", "0.bias", "2.weight", ...
inline torch::nn::Sequential SacMlp(int64_t in, int64_t hidden, int layers, int64_t out) {
  torch::nn::Sequential s;
  int64_t d = in;
  for (int l = 0; l < layers; ++l) {
    s->push_back(torch::nn::Linear(d, hidden));
    s->push_back(torch::nn::ReLU());
    d = hidden;
  }
  s->push_back(torch::nn::Linear(d, out));
  return s;
}

struct TorchSacLosses {
  double qf1_loss = 0, qf2_loss = 0, critic_loss = 0, actor_loss = 0, alpha_loss = 0;
  double alpha = 0;
};

class TorchSac {
 public:
  explicit TorchSac(const fused::SacConfig& c)
      : c_(c),
        target_entropy_(c.target_entropy.value_or(-static_cast<double>(c.act_dim))),
        actor_(SacMlp(c.obs_dim, c.hidden, c.hidden_layers, 2 * c.act_dim)),
        qf1_(SacMlp(c.obs_dim + c.act_dim, c.hidden, c.hidden_layers, 1)),
        qf2_(SacMlp(c.obs_dim + c.act_dim, c.hidden, c.hidden_layers, 1)),
        qf1_target_(SacMlp(c.obs_dim + c.act_dim, c.hidden, c.hidden_layers, 1)),
        qf2_target_(SacMlp(c.obs_dim + c.act_dim, c.hidden, c.hidden_layers, 1)),
        log_alpha_(torch::full({1}, c.initial_log_alpha, torch::kFloat32).requires_grad_(true)) {
    {
      torch::NoGradGuard no_grad;
      CopyParams(*qf1_, *qf1_target_);
      CopyParams(*qf2_, *qf2_target_);
    }
    for (auto* m : {&qf1_target_, &qf2_target_}) {
      for (auto& p : (*m)->parameters()) p.requires_grad_(false);
    }
    std::vector<torch::Tensor> q = qf1_->parameters();
    for (auto& p : qf2_->parameters()) q.push_back(p);
    actor_opt_ = std::make_unique<torch::optim::Adam>(
        actor_->parameters(), torch::optim::AdamOptions(c.actor_lr).eps(c.adam_eps));
    q_opt_ = std::make_unique<torch::optim::Adam>(
        q, torch::optim::AdamOptions(c.critic_lr).eps(c.adam_eps));
    a_opt_ = std::make_unique<torch::optim::Adam>(
        std::vector<torch::Tensor>{log_alpha_},
        torch::optim::AdamOptions(c.alpha_lr).eps(c.adam_eps));
  }

  torch::nn::Sequential& actor() { return actor_; }
  torch::nn::Sequential& qf1() { return qf1_; }
  torch::nn::Sequential& qf2() { return qf2_; }
  torch::nn::Sequential& qf1_target() { return qf1_target_; }
  torch::nn::Sequential& qf2_target() { return qf2_target_; }
  torch::Tensor& log_alpha() { return log_alpha_; }

  /// a = tanh(u), u = μ + σ·eps, and log π(a|s) (B × 1), as CleanRL's Actor.get_action
  /// (action scale 1, bias 0) but with SB3's clamp of log σ.
  std::pair<torch::Tensor, torch::Tensor> Sample(const torch::Tensor& obs,
                                                 const torch::Tensor& eps) {
    auto out = actor_->forward(obs);
    auto parts = out.chunk(2, -1);
    auto mean = parts[0];
    auto log_std = torch::clamp(parts[1], -20.0, 2.0);
    auto std = log_std.exp();
    auto x_t = mean + eps * std;  // Normal.rsample
    auto y_t = torch::tanh(x_t);
    // Normal(mean, std).log_prob(x_t), as torch.distributions writes it.
    auto log_prob = -((x_t - mean).pow(2)) / (2 * std.pow(2)) - std.log() -
                    std::log(std::sqrt(2 * std::numbers::pi));
    log_prob = log_prob - torch::log(1 - y_t.pow(2) + 1e-6);
    return {y_t, log_prob.sum(1, /*keepdim=*/true)};
  }

  /// One update on (B × obs, B × A, B, B × obs, B) tensors with noise (B × A) each.
  TorchSacLosses Update(const torch::Tensor& obs, const torch::Tensor& action,
                        const torch::Tensor& reward, const torch::Tensor& next_obs,
                        const torch::Tensor& done, const torch::Tensor& eps_next,
                        const torch::Tensor& eps_cur) {
    TorchSacLosses r;
    const double alpha = log_alpha_.detach().exp().item<double>();
    r.alpha = alpha;
    torch::Tensor next_q;
    {
      torch::NoGradGuard no_grad;
      auto [next_a, next_logp] = Sample(next_obs, eps_next);
      auto x = torch::cat({next_obs, next_a}, 1);
      auto min_next = torch::min(qf1_target_->forward(x), qf2_target_->forward(x)) -
                      alpha * next_logp;
      next_q = reward.flatten() + (1 - done.flatten()) * c_.gamma * min_next.view(-1);
    }
    auto x = torch::cat({obs, action}, 1);
    auto q1 = qf1_->forward(x).view(-1), q2 = qf2_->forward(x).view(-1);
    auto l1 = torch::mse_loss(q1, next_q), l2 = torch::mse_loss(q2, next_q);
    auto qf_loss = l1 + l2;
    q_opt_->zero_grad();
    qf_loss.backward();
    q_opt_->step();
    r.qf1_loss = l1.item<double>();
    r.qf2_loss = l2.item<double>();
    r.critic_loss = qf_loss.item<double>();

    auto [pi, log_pi] = Sample(obs, eps_cur);
    auto xp = torch::cat({obs, pi}, 1);
    auto min_q_pi = torch::min(qf1_->forward(xp), qf2_->forward(xp));
    auto actor_loss = (alpha * log_pi - min_q_pi).mean();
    actor_opt_->zero_grad();
    actor_loss.backward();
    actor_opt_->step();
    r.actor_loss = actor_loss.item<double>();
    // The actor loss's backward also reached the critics' .grad; the next critic step
    // zeroes it first, so it never enters their update (as in CleanRL).

    if (c_.autotune) {
      auto alpha_loss = (-log_alpha_ * (log_pi.detach() + target_entropy_)).mean();
      a_opt_->zero_grad();
      alpha_loss.backward();
      a_opt_->step();
      r.alpha_loss = alpha_loss.item<double>();
    }
    {
      torch::NoGradGuard no_grad;
      Polyak(*qf1_, *qf1_target_);
      Polyak(*qf2_, *qf2_target_);
    }
    return r;
  }

  /// Writes every parameter into `learner` (names "actor.…", "qf1.…", "qf2.…"; the targets
  /// from qf*_target) and its log α; throws Error on a missing name or a shape mismatch.
  void CopyTo(fused::SacLearner* learner) {
    CopyModule(*actor_, "actor", learner->actor_table(), learner->actor_params());
    CopyModule(*qf1_, "qf1", learner->critic_table(), learner->critic_params());
    CopyModule(*qf2_, "qf2", learner->critic_table(), learner->critic_params());
    CopyModule(*qf1_target_, "qf1", learner->critic_table(), learner->target_params());
    CopyModule(*qf2_target_, "qf2", learner->critic_table(), learner->target_params());
    learner->set_log_alpha(log_alpha_.item<float>());
    learner->RefreshCopies();
  }

 private:
  static void CopyParams(torch::nn::Module& from, torch::nn::Module& to) {
    auto src = from.parameters();
    auto dst = to.parameters();
    for (size_t i = 0; i < src.size(); ++i) dst[i].copy_(src[i]);
  }
  void Polyak(torch::nn::Module& from, torch::nn::Module& to) {
    auto src = from.parameters();
    auto dst = to.parameters();
    for (size_t i = 0; i < src.size(); ++i) {
      dst[i].copy_(c_.tau * src[i] + (1 - c_.tau) * dst[i]);
    }
  }
  static void CopyModule(torch::nn::Module& m, const std::string& prefix,
                         const fused::ParamTable& table, float* params) {
    for (const auto& item : m.named_parameters()) {
      const fused::ParamSlot& slot = table.Get(prefix + "." + item.key());
      const torch::Tensor t = item.value().detach().contiguous();
      ThrowUnless(t.sizes().vec() == slot.shape, "SAC reference: shape mismatch at '{}'",
                  slot.name);
      const torch::Tensor src = slot.transposed ? t.t().contiguous() : t;
      std::copy_n(src.data_ptr<float>(), slot.size, params + slot.offset);
    }
  }

  fused::SacConfig c_;
  double target_entropy_;
  torch::nn::Sequential actor_, qf1_, qf2_, qf1_target_, qf2_target_;
  torch::Tensor log_alpha_;
  std::unique_ptr<torch::optim::Adam> actor_opt_, q_opt_, a_opt_;
};

}  // namespace counterswarm::bench
