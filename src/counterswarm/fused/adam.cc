#include "counterswarm/fused/adam.h"

#include <cmath>

namespace counterswarm::fused {

namespace {

// One clone per instruction set, picked by the CPU at load time (GCC target_clones); the
// file is compiled with -fno-math-errno so that sqrt vectorises. Every operation is an
// IEEE-rounded sqrt, division, product or sum in torch.optim.Adam's order, uncontracted, so
// every clone gives the same bits.
[[gnu::target_clones("avx512f", "avx2", "default")]] void AdamLoop(
    float* params, const float* grad, float* m, float* v, size_t n, float b1, float b2,
    float a1, float a2, float sqrt_bc2, float e, float step_size) {
  for (size_t i = 0; i < n; ++i) {
    m[i] = m[i] * b1 + a1 * grad[i];
    v[i] = v[i] * b2 + a2 * grad[i] * grad[i];
    const float denom = std::sqrt(v[i]) / sqrt_bc2 + e;
    params[i] += -step_size * (m[i] / denom);
  }
}

}  // namespace

void Adam::Step(float* params, const float* grad, double lr, double eps) {
  ++step_;
  const double bc1 = 1.0 - std::pow(beta1_, static_cast<double>(step_));
  const double bc2 = 1.0 - std::pow(beta2_, static_cast<double>(step_));
  const float b1 = static_cast<float>(beta1_), b2 = static_cast<float>(beta2_);
  const float a1 = static_cast<float>(1.0 - beta1_), a2 = static_cast<float>(1.0 - beta2_);
  const float sqrt_bc2 = static_cast<float>(std::sqrt(bc2)), e = static_cast<float>(eps);
  const float step_size = static_cast<float>(lr / bc1);
  AdamLoop(params, grad, m_.data(), v_.data(), m_.size(), b1, b2, a1, a2, sqrt_bc2, e,
           step_size);
}

double ClipGradNorm(float* grad, size_t n, double max_norm) {
  double sum = 0;
  for (size_t i = 0; i < n; ++i) sum += static_cast<double>(grad[i]) * grad[i];
  const double norm = std::sqrt(sum);
  const double coef = max_norm / (norm + 1e-6);
  if (coef < 1) {
    const float c = static_cast<float>(coef);
    for (size_t i = 0; i < n; ++i) grad[i] *= c;
  }
  return norm;
}

}  // namespace counterswarm::fused
