// Set embeddings for swarm observations (issue 3; thesis §3.2).
//
// A defender observes three things: its own features `self` (B × S), the set M of its
// teammates (B × M × 2 relative positions, with a mask: 1 = present, 0 = padding) and the
// set O of attackers (B × O × 3: relative position and an alive flag, with a mask:
// 1 = live and sensed). An Embedding maps that observation to one feature vector
// (B × output_dim) on which the actor and critic heads sit. Three embeddings share one
// interface:
//
//   concat     flatten [self, m_1..m_M, o_1..o_O] in index order → MLP. Neither permutation
//              nor quantity invariant: it is built for one (M, O) and refuses any other
//              with a clear error.
//   mean       "adversarial mean embedding": S_O = mean_{j live} φ_O(o_j),
//              S_M = mean_{i present} φ_M(m_i), then H([self, S_O, S_M]). φ are MLPs as in
//              Deep Sets (`phi_layers` hidden layers; 0 = linear, as printed in the thesis).
//              Permutation invariant per set and invariant to padding; an empty set gives
//              S = 0.
//   attention  "adversarial attentional embedding": queries q_i = f_q(m_i) from the
//              teammates AND from the agent itself (m_0 = 0, its own relative position), keys
//              k_j = f_k(o_j), values v_j = f_v(o_j) from the attackers,
//              α_ij = softmax_j(q_i·k_j / √d) over LIVE attackers only, e_i = Σ_j α_ij v_j.
//              The agent's own row e_0 ("which attackers matter to me") and the masked mean
//              pool ē = mean_{i ∈ {0} ∪ present mates} e_i ("which matter to the team") are
//              combined with the own features: H([self, e_0, ē]).
//
// Edge cases are finite by construction: masked means divide by max(1, count); the self
// query keeps the query pool non-empty when there are no teammates; with no live attacker
// the attention weights are zeroed (not 0/0) so e_i = 0.
//
// All inputs are float32 tensors on the CPU; masks are 0/1 floats. Padding rows may hold any
// finite numbers: every set embedding multiplies by the mask before pooling, so the output
// does not depend on them (tested).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <torch/torch.h>

namespace counterswarm::nn {

/// One batch of set observations (see the header essay for shapes).
struct SetBatch {
  torch::Tensor self;       // (B × S) own features
  torch::Tensor mates;      // (B × M × mate_dim) teammates relative to self
  torch::Tensor mate_mask;  // (B × M) 1 = present, 0 = padding
  torch::Tensor foes;       // (B × O × foe_dim) attackers relative to self (+ alive flag)
  torch::Tensor foe_mask;   // (B × O) 1 = live and sensed, 0 = dead / padding

  int64_t batch_size() const { return self.size(0); }
  /// Rows `index` (a 1-D int64 tensor) of every field.
  SetBatch Index(const torch::Tensor& index) const;
  /// Throws counterswarm::Error when shapes are inconsistent with each other.
  void CheckShapes() const;
};

/// Sizes of the observation an embedding is built for.
struct SetDims {
  int self_dim = 2;   // own features
  int max_mates = 9;  // teammate slots (padded)
  int mate_dim = 2;   // features per teammate
  int max_foes = 10;  // attacker slots (padded)
  int foe_dim = 3;    // features per attacker
};

/// Architecture knobs shared by the embeddings (section [model] of a train config).
struct EmbeddingConfig {
  std::string kind = "attention";  // concat | mean | attention
  // Width of H's hidden layers and of the embedding output (the heads' input). 64 is the
  // usual PPO width (RLlib/SB3 use 64-256); small nets are what makes 2-core training fast.
  int hidden = 64;
  // Layers of H (and of concat's MLP). 2, as in RLlib's default fcnet [256, 256] shape.
  int hidden_layers = 2;
  // Width of the set features φ(o), φ(m), q, k, v (and of φ's hidden layer). 16 keeps the
  // per-element MLPs, which run on every teammate and attacker of every sample and dominate
  // the cost, ~4x cheaper than 32 (docs/ppo.md).
  int set_dim = 16;
  // Hidden layers inside φ_O, φ_M, f_q, f_k, f_v: 0 = linear (as printed in the thesis),
  // 1 = one hidden layer of set_dim (Deep Sets). Default 1: nonlinear per-element features
  // let the mean/attention recover "distance to attacker", which a linear φ cannot.
  int phi_layers = 1;
  // Hidden activation: "tanh" (PPO's classic choice, bounded) or "relu".
  std::string activation = "tanh";

  template <class V>
  void Visit(V& v) {
    v("embedding", kind);
    v("hidden", hidden);
    v("hidden_layers", hidden_layers);
    v("set_dim", set_dim);
    v("phi_layers", phi_layers);
    v("activation", activation);
  }
  void Validate() const;
};

/// Names accepted by EmbeddingConfig::kind.
const std::vector<std::string>& EmbeddingKinds();

/// Interface of every set embedding.
class EmbeddingImpl : public torch::nn::Module {
 public:
  ~EmbeddingImpl() override = default;
  /// (B × output_dim) features of a batch of observations.
  virtual torch::Tensor forward(const SetBatch& batch) = 0;
  /// Width of forward()'s output.
  virtual int64_t output_dim() const = 0;
  /// "concat", "mean" or "attention".
  virtual std::string kind() const = 0;
};
using Embedding = std::shared_ptr<EmbeddingImpl>;

/// An MLP: Linear → act → ... (`layers` hidden layers of `width`), then Linear to `out`
/// with activation on the output iff `act_out`. layers = 0 gives one Linear.
torch::nn::Sequential MakeMlp(int64_t in, int64_t width, int layers, int64_t out,
                              const std::string& activation, bool act_out);

/// Orthogonal init (gain √2 for ReLU, 5/3 for tanh hidden layers), zero biases, applied to
/// every Linear in `module`.
void OrthogonalInit(torch::nn::Module& module, const std::string& activation);

/// Builds the embedding named by `config.kind` for observations of size `dims`.
/// Throws counterswarm::Error for an unknown kind.
Embedding MakeEmbedding(const EmbeddingConfig& config, const SetDims& dims);

/// Flatten-and-MLP; refuses another (max_mates, max_foes) than it was built for.
class ConcatEmbeddingImpl : public EmbeddingImpl {
 public:
  ConcatEmbeddingImpl(const EmbeddingConfig& config, const SetDims& dims);
  torch::Tensor forward(const SetBatch& batch) override;
  int64_t output_dim() const override { return out_dim_; }
  std::string kind() const override { return "concat"; }

 private:
  SetDims dims_;
  int64_t out_dim_;
  torch::nn::Sequential mlp_{nullptr};
};

/// Adversarial mean embedding (Deep Sets style).
class MeanEmbeddingImpl : public EmbeddingImpl {
 public:
  MeanEmbeddingImpl(const EmbeddingConfig& config, const SetDims& dims);
  torch::Tensor forward(const SetBatch& batch) override;
  int64_t output_dim() const override { return out_dim_; }
  std::string kind() const override { return "mean"; }

 private:
  SetDims dims_;
  int64_t out_dim_;
  torch::nn::Sequential phi_foe_{nullptr}, phi_mate_{nullptr}, h_{nullptr};
};

/// Adversarial attentional embedding (teammate queries, attacker keys/values).
class AttentionEmbeddingImpl : public EmbeddingImpl {
 public:
  AttentionEmbeddingImpl(const EmbeddingConfig& config, const SetDims& dims);
  torch::Tensor forward(const SetBatch& batch) override;
  int64_t output_dim() const override { return out_dim_; }
  std::string kind() const override { return "attention"; }
  /// The attention weights α (B × (1+M) × O) of the last forward() (row 0 = self query).
  const torch::Tensor& last_weights() const { return last_weights_; }

 private:
  SetDims dims_;
  int64_t out_dim_, set_dim_;
  torch::nn::Sequential f_query_{nullptr}, f_key_{nullptr}, f_value_{nullptr}, h_{nullptr};
  torch::Tensor last_weights_;
};

/// Batched matrix product (B × n × k)·(B × k × m) → (B × n × m) with autograd, computed by
/// plain loops. For the tiny per-sample matrices of set attention (n, m ≈ 10, k ≈ 16) over
/// thousands of samples, libtorch 1.13's bmm issues one BLAS call per sample and is several
/// times slower (docs/ppo.md). Same values as torch::bmm up to float rounding.
torch::Tensor SmallBmm(const torch::Tensor& a, const torch::Tensor& b);

/// Masked mean over dim 1: x (B × N × F), mask (B × N) → (B × F); empty sets give 0.
torch::Tensor MaskedMean(const torch::Tensor& x, const torch::Tensor& mask);

}  // namespace counterswarm::nn
