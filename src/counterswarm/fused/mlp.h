// A multilayer perceptron on a row batch: the fused twin of nn::MakeMlp (same layer order,
// same libtorch parameter names "<prefix>.<index>.weight|bias").
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "counterswarm/fused/arena.h"
#include "counterswarm/fused/params.h"

namespace counterswarm::fused {

class Mlp {
 public:
  static constexpr int kMaxLayers = 16;

  /// What Backward needs from one Forward: the input and every layer's output.
  struct Tape {
    const float* x = nullptr;
    int64_t ldx = 0, n = 0;
    std::array<float*, kMaxLayers> y{};
  };

  Mlp() = default;
  /// The layers of MakeMlp(in, width, layers, out, act, act_out), registered in `table`
  /// under `prefix`; `copies` counts the floats of the untransposed weight copies.
  Mlp(ParamTable* table, size_t* copies, const std::string& prefix, int in, int width,
      int layers, int out, Act act, bool act_out);

  int in() const { return layers_.front().in; }
  int out() const { return layers_.back().out; }
  const std::vector<Dense>& layers() const { return layers_; }

  /// y (n × out, contiguous, from `arena`) for x (n × in, row stride ldx).
  const float* Forward(const Weights& w, Arena<float>& arena, const float* x, int64_t ldx,
                       int64_t n, Tape* tape) const;
  /// Adds the parameter gradients of loss L to `grad`, given dy = ∂L/∂y (n × out,
  /// contiguous; overwritten). With `dx` also writes ∂L/∂x (n × in, row stride lddx),
  /// adding to it when `accumulate_dx`.
  void Backward(const Weights& w, Arena<float>& arena, const Tape& tape, float* dy, float* grad,
                float* dx = nullptr, int64_t lddx = 0, bool accumulate_dx = false) const;
  /// Multiply-adds ×2 of a forward over n rows.
  double Flops(int64_t n) const;
  /// Writes each layer's W (out × in) from its Wt into `copies`.
  void RefreshCopies(const float* params, float* copies) const;

 private:
  std::vector<Dense> layers_;
};

}  // namespace counterswarm::fused
