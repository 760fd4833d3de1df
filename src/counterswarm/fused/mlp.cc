#include "counterswarm/fused/mlp.h"

#include <fmt/format.h>

#include "counterswarm/common/check.h"

namespace counterswarm::fused {

Mlp::Mlp(ParamTable* table, size_t* copies, const std::string& prefix, int in, int width,
         int layers, int out, Act act, bool act_out) {
  ThrowUnless(layers + 1 <= kMaxLayers, "fused MLP '{}': at most {} layers, got {}", prefix,
              kMaxLayers, layers + 1);
  int d = in;
  // Sequential indices: Linear, activation, Linear, ... (activations have no parameters).
  for (int l = 0; l <= layers; ++l) {
    Dense layer;
    layer.in = d;
    layer.out = l < layers ? width : out;
    layer.act = l < layers || act_out ? act : Act::kNone;
    const std::string name = fmt::format("{}.{}", prefix, 2 * l);
    layer.wt = table->Add(name + ".weight", {layer.out, layer.in}, /*transposed=*/true);
    layer.b = table->Add(name + ".bias", {layer.out}, false);
    layer.w = *copies;
    *copies += static_cast<size_t>(layer.in) * layer.out;
    layers_.push_back(layer);
    d = layer.out;
  }
}

const float* Mlp::Forward(const Weights& w, Arena<float>& arena, const float* x, int64_t ldx,
                          int64_t n, Tape* tape) const {
  tape->x = x;
  tape->ldx = ldx;
  tape->n = n;
  const float* in = x;
  int64_t ld = ldx;
  for (size_t l = 0; l < layers_.size(); ++l) {
    const Dense& d = layers_[l];
    float* y = arena.Take(static_cast<size_t>(n) * d.out);
    LinearForward(in, ld, n, d.in, w.params + d.wt, w.params + d.b, d.out, d.act, y, d.out);
    tape->y[l] = y;
    in = y;
    ld = d.out;
  }
  return in;
}

void Mlp::Backward(const Weights& w, Arena<float>& arena, const Tape& tape, float* dy,
                   float* grad, float* dx, int64_t lddx, bool accumulate_dx) const {
  const int64_t n = tape.n;
  for (size_t l = layers_.size(); l-- > 0;) {
    const Dense& d = layers_[l];
    ActivationBackward(d.act, tape.y[l], d.out, dy, d.out, n, d.out);
    const float* x = l > 0 ? tape.y[l - 1] : tape.x;
    const int64_t ldx = l > 0 ? layers_[l - 1].out : tape.ldx;
    LinearParamGrad(x, ldx, dy, d.out, n, d.in, d.out, grad + d.wt, grad + d.b);
    if (l > 0) {
      float* dprev = arena.Take(static_cast<size_t>(n) * d.in);
      LinearInputGrad(dy, d.out, n, d.out, w.copies + d.w, d.in, dprev, d.in, false);
      dy = dprev;
    } else if (dx) {
      LinearInputGrad(dy, d.out, n, d.out, w.copies + d.w, d.in, dx, lddx, accumulate_dx);
    }
  }
}

double Mlp::Flops(int64_t n) const {
  double f = 0;
  for (const Dense& d : layers_) f += 2.0 * static_cast<double>(n) * d.in * d.out;
  return f;
}

void Mlp::RefreshCopies(const float* params, float* copies) const {
  for (const Dense& d : layers_) {
    const float* wt = params + d.wt;
    float* wc = copies + d.w;
    for (int k = 0; k < d.in; ++k) {
      for (int j = 0; j < d.out; ++j) wc[int64_t{j} * d.in + k] = wt[int64_t{k} * d.out + j];
    }
  }
}

}  // namespace counterswarm::fused
