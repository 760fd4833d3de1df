// The arithmetic core of PPO (Schulman et al. 2017), free of any environment:
// generalized advantage estimation and the clipped surrogate / value / entropy loss.
#pragma once

#include <cstdint>

#include <torch/torch.h>

namespace counterswarm::rl::ppo {

/// GAE(λ) over a rollout of T steps × N parallel agents, row-major (t·N + n):
///   δ_t = r_t + γ (1 − done_t) V_{t+1} − V_t,   A_t = δ_t + γλ (1 − done_t) A_{t+1},
///   R_t = A_t + V_t  (the value target),
/// with V_T = last_values (N). done_t = 1 means the episode ended at step t (a truncated
/// episode's bootstrap must already be folded into r_t). Writes advantages and returns
/// (T·N each).
void ComputeGae(const float* rewards, const float* values, const float* dones,
                const float* last_values, int64_t steps, int64_t agents, double gamma,
                double lambda, float* advantages, float* returns);

/// Advantage normalisation of one minibatch (ppo.normalize_advantages): zero mean and unit
/// sample standard deviation, (A − mean(A)) / (std(A) + 1e-8), with torch's unbiased std
/// (n − 1). The 1e-8 keeps a constant batch finite (it becomes all zeros). A batch of fewer
/// than two samples has no spread and is returned unchanged.
torch::Tensor NormalizeAdvantages(const torch::Tensor& advantages);

/// Loss terms of one PPO minibatch.
struct PpoLoss {
  torch::Tensor total;   // policy + value_coef·value − entropy_coef·entropy (scalar, has grad)
  torch::Tensor policy;  // −mean(min(ρA, clip(ρ, 1−ε, 1+ε)A))
  torch::Tensor value;   // ½·mean((V − R)²), or the clipped variant
  torch::Tensor entropy; // policy entropy (mean per sample)
  double approx_kl = 0;  // mean((ρ − 1) − log ρ), the low-variance KL(old‖new) estimator
  double clip_fraction = 0;  // fraction of samples with |ρ − 1| > ε
};

/// Options of PpoLossTerms.
struct PpoLossOptions {
  double clip = 0.2;          // ε
  double value_clip = 0.0;    // > 0: clip V − V_old to ±value_clip (PPO2 style); 0: plain MSE
  double value_coef = 0.5;
  double entropy_coef = 0.0;
};

/// Computes the PPO loss from new/old log-probabilities (B), advantages (B, already
/// normalised if wanted), new/old values and returns (B) and the entropy (scalar or B).
PpoLoss PpoLossTerms(const torch::Tensor& new_logp, const torch::Tensor& old_logp,
                     const torch::Tensor& advantages, const torch::Tensor& values,
                     const torch::Tensor& old_values, const torch::Tensor& returns,
                     const torch::Tensor& entropy, const PpoLossOptions& options);

}  // namespace counterswarm::rl::ppo
