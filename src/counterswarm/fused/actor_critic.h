// The fused twin of nn::ActorCritic (nn/actor_critic.h): actor embedding → μ head
// [→ tanh], critic embedding [⊕ centralized input] → value head, a learned log σ; same
// parameter names and shapes, so the two convert into each other (nn/fused_bridge.h).
//
// It holds the parameters (one buffer, ParamTable layout) and their untransposed weight
// copies; a forward/backward pass runs on any chunk of rows with a caller-owned Context
// (one per thread), so several threads can run chunks at once on the same parameters.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "counterswarm/fused/arena.h"
#include "counterswarm/fused/params.h"
#include "counterswarm/fused/set_embedding.h"

namespace counterswarm::fused {

/// Architecture (nn::ModelConfig + the sizes nn::ActorCritic is built with).
struct NetSpec {
  EmbeddingSpec actor;
  EmbeddingSpec critic;          // ignored when share_embedding
  bool share_embedding = false;
  bool bound_mean = false;
  Dims dims;                     // the actor's observation
  int action_dim = 2;
  int critic_extra_dim = 0;      // > 0: the critic reads this centralized input as `self`
};

/// One batch of network inputs: the actor's observation and the critic's view of it (the
/// same arrays, or with a centralized critic the global input as `self` and the env's
/// rewritten sets).
struct AcInput {
  SetInput actor;
  SetInput critic;
};

/// A thread's scratch and the tape of its last forward.
struct Context {
  Arena<float> floats;
  Arena<int32_t> ints;
  EmbeddingTape actor, critic;
  int64_t n = 0;
  const float* value_in = nullptr;  // critic features ⊕ centralized input (n × value in)
  const float* mu = nullptr;        // n × A (after the optional tanh)
};

class ActorCritic {
 public:
  /// Throws Error naming the unsupported part of a spec.
  explicit ActorCritic(const NetSpec& spec);

  const NetSpec& spec() const { return spec_; }
  const ParamTable& table() const { return table_; }
  /// The parameter buffer (ParamTable layout); call RefreshCopies() after changing it.
  float* params() { return params_.data(); }
  const float* params() const { return params_.data(); }
  size_t num_params() const { return params_.size(); }
  void RefreshCopies();
  /// Offset of log σ (A floats) in the buffer.
  size_t log_std_offset() const { return log_std_; }

  /// μ (n × A) and V (n) of rows idx[0..n) of `in`; either output may be null (then that
  /// head is not evaluated). Resets ctx's arenas; keeps the tape in `ctx` for Backward.
  void Forward(Context& ctx, const AcInput& in, const int64_t* idx, int64_t n, float* mu,
               float* value) const;
  /// Adds ∂L/∂params to `grad` (num_params floats) for the last Forward of `ctx` (which
  /// computed both heads), given ∂L/∂μ (n × A) and ∂L/∂V (n). log σ's gradient is the
  /// caller's (it does not pass through the network).
  void Backward(Context& ctx, const float* dmu, const float* dvalue, float* grad) const;
  /// Floating-point operations of ctx's last Forward of both heads (a backward costs about
  /// twice as much: the parameter and the input gradients).
  double Flops(const Context& ctx) const;

 private:
  NetSpec spec_;
  ParamTable table_;
  size_t num_copies_ = 0;
  std::unique_ptr<SetEmbedding> actor_, critic_;  // critic_ null when shared
  Dense mu_head_, value_head_;
  size_t log_std_ = 0;
  std::vector<float> params_, copies_;
};

}  // namespace counterswarm::fused
