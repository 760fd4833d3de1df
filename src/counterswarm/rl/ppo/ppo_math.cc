#include "counterswarm/rl/ppo/ppo_math.h"

namespace counterswarm::rl::ppo {

void ComputeGae(const float* rewards, const float* values, const float* dones,
                const float* last_values, int64_t steps, int64_t agents, double gamma,
                double lambda, float* advantages, float* returns) {
  for (int64_t n = 0; n < agents; ++n) {
    double gae = 0.0;
    double next_value = last_values[n];
    for (int64_t t = steps - 1; t >= 0; --t) {
      const int64_t i = t * agents + n;
      const double not_done = 1.0 - dones[i];
      const double delta = rewards[i] + gamma * not_done * next_value - values[i];
      gae = delta + gamma * lambda * not_done * gae;
      advantages[i] = static_cast<float>(gae);
      returns[i] = static_cast<float>(gae + values[i]);
      next_value = values[i];
    }
  }
}

torch::Tensor NormalizeAdvantages(const torch::Tensor& advantages) {
  if (advantages.size(0) < 2) return advantages;
  return (advantages - advantages.mean()) / (advantages.std() + 1e-8);
}

PpoLoss PpoLossTerms(const torch::Tensor& new_logp, const torch::Tensor& old_logp,
                     const torch::Tensor& advantages, const torch::Tensor& values,
                     const torch::Tensor& old_values, const torch::Tensor& returns,
                     const torch::Tensor& entropy, const PpoLossOptions& o) {
  PpoLoss out;
  const auto log_ratio = new_logp - old_logp;
  const auto ratio = torch::exp(log_ratio);
  const auto surr1 = ratio * advantages;
  const auto surr2 = torch::clamp(ratio, 1.0 - o.clip, 1.0 + o.clip) * advantages;
  out.policy = -torch::min(surr1, surr2).mean();
  if (o.value_clip > 0) {
    const auto v_clipped =
        old_values + torch::clamp(values - old_values, -o.value_clip, o.value_clip);
    out.value =
        0.5 * torch::max((values - returns).pow(2), (v_clipped - returns).pow(2)).mean();
  } else {
    out.value = 0.5 * (values - returns).pow(2).mean();
  }
  out.entropy = entropy.mean();
  out.total = out.policy + o.value_coef * out.value - o.entropy_coef * out.entropy;
  {
    torch::NoGradGuard no_grad;
    out.approx_kl = ((ratio - 1.0) - log_ratio).mean().item<double>();
    out.clip_fraction =
        ((ratio - 1.0).abs() > o.clip).to(torch::kFloat32).mean().item<double>();
  }
  return out;
}

}  // namespace counterswarm::rl::ppo
