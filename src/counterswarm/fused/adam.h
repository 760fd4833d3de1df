// Adam on a flat parameter buffer, step for step torch.optim.Adam's (no weight decay, no
// AMSGrad), and the global gradient-norm clip of torch::nn::utils::clip_grad_norm_.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace counterswarm::fused {

class Adam {
 public:
  explicit Adam(size_t n, double beta1 = 0.9, double beta2 = 0.999)
      : beta1_(beta1), beta2_(beta2), m_(n, 0.f), v_(n, 0.f) {}

  /// p ← p − lr/(1 − β1ᵗ) · m / (√v / √(1 − β2ᵗ) + eps), after updating the moments with g.
  void Step(float* params, const float* grad, double lr, double eps);

  int64_t step() const { return step_; }
  void set_step(int64_t step) { step_ = step; }
  std::vector<float>& exp_avg() { return m_; }
  std::vector<float>& exp_avg_sq() { return v_; }
  const std::vector<float>& exp_avg() const { return m_; }
  const std::vector<float>& exp_avg_sq() const { return v_; }

 private:
  double beta1_, beta2_;
  int64_t step_ = 0;
  std::vector<float> m_, v_;
};

/// Scales grad by max_norm / (‖grad‖₂ + 1e-6) when that is below 1; returns ‖grad‖₂.
double ClipGradNorm(float* grad, size_t n, double max_norm);

}  // namespace counterswarm::fused
