// Actor-critic network for parameter-sharing PPO on set observations.
//
//   actor:  Embedding_π(obs) → Linear [→ tanh if bound_mean] → μ (B × A);  σ = exp(log_std), log_std a learned
//           state-independent vector (B-independent, A entries). The policy is an
//           unsquashed diagonal Gaussian N(μ, σ²); the environment bounds the action itself
//           (displacement = max_speed·dt·a / max(1, |a|)), so log-probabilities stay exact and
//           no tanh Jacobian is needed. Deterministic execution uses μ.
//   critic: Embedding_V(obs) [⊕ global features] → Linear → V (B).
//
// `share_embedding` = false (default) gives the critic its own embedding (of kind
// `critic_embedding`: mean by default, whatever the actor's kind): the value targets
// (returns of ±100-scale team events) and the policy gradient then do not fight over one
// trunk, at the cost of a second embedding forward. `true` shares one embedding (cheaper).
// `critic_extra_dim` > 0 appends centralized (MAPPO-style) inputs to the critic only; the
// actor never sees them, so execution stays decentralized.
//
// Orthogonal init everywhere; the policy output layer has gain 0.01 (initial μ ≈ 0, so the
// first policy is near the maximum-entropy one) and the value layer gain 1.
#pragma once

#include <functional>
#include <string>

#include <torch/torch.h>

#include "counterswarm/nn/embedding.h"

namespace counterswarm::nn {

/// [model] section of a train config: the embedding plus the heads.
struct ModelConfig {
  EmbeddingConfig embedding;
  // Separate critic embedding (false: shared trunk, see header).
  bool share_embedding = false;
  // Kind of the critic's embedding: "same" (the actor's kind) or concat | mean | attention.
  // The critic only shapes training (execution uses the actor alone), so it may differ
  // from the actor's. Default "mean": a permutation-invariant critic of the global view
  // for every actor, ~2.5x cheaper than an attention critic, and the attention actor
  // learned better with it (docs/reproduction-fig3.2.md, critic ablation).
  std::string critic_embedding = "mean";
  // Initial log σ of the Gaussian policy. −0.5 → σ ≈ 0.6 of the unit action: enough
  // exploration while most samples stay inside the |a| ≤ 1 disc the env does not clip.
  double init_log_std = -0.5;
  // μ = tanh(Linear(h)) instead of Linear(h). The env clips |a| to 1, so without a bound the
  // mean can drift far outside the unit disc where every sample gives the same (max-speed)
  // move: exploration dies and the policy can lock into a degenerate "all defenders run one
  // way" behaviour (seen with concat and one attention seed, docs/ppo.md). Off by default:
  // the committed Figure 3.2 runs used the unbounded mean.
  bool bound_mean = false;
  // Training backend: "fused" (fused/: hand-derived kernels, several times faster on a
  // CPU, docs/performance.md) or "torch" (libtorch autograd, the reference). Both compute
  // the same network from the same initial weights and read and write the same
  // checkpoints, so a run may switch backends on --resume.
  std::string backend = "fused";

  template <class V>
  void Visit(V& v) {
    embedding.Visit(v);
    v("share_embedding", share_embedding);
    v("critic_embedding", critic_embedding);
    v("init_log_std", init_log_std);
    v("bound_mean", bound_mean);
    v("backend", backend);
  }
  void Validate() const;
};

/// Policy and value network (see header).
class ActorCriticImpl : public torch::nn::Module {
 public:
  ActorCriticImpl(const ModelConfig& config, const SetDims& dims, int action_dim,
                  int critic_extra_dim);

  /// Gaussian mean (B × A) from the actor embedding.
  torch::Tensor Mean(const SetBatch& obs);
  /// State value (B) from the critic embedding and `critic_extra` (B × extra, or undefined
  /// when critic_extra_dim = 0).
  torch::Tensor Value(const SetBatch& obs, const torch::Tensor& critic_extra);
  /// Both at once (shares the embedding forward when share_embedding).
  std::pair<torch::Tensor, torch::Tensor> MeanAndValue(const SetBatch& obs,
                                                       const torch::Tensor& critic_extra);
  /// log σ (A).
  const torch::Tensor& log_std() const { return log_std_; }

  /// Σ_a log N(action | mean, σ²) per row (B).
  torch::Tensor LogProb(const torch::Tensor& mean, const torch::Tensor& action) const;
  /// Entropy of the diagonal Gaussian (scalar; state independent).
  torch::Tensor Entropy() const;

  const ModelConfig& config() const { return config_; }
  const SetDims& dims() const { return dims_; }
  int action_dim() const { return action_dim_; }
  int critic_extra_dim() const { return critic_extra_dim_; }
  /// Kind of the actor's embedding ("concat", "mean", "attention").
  std::string embedding_kind() const { return actor_embedding_->kind(); }
  /// The actor's parts (shared, not copied): what an inference-only policy keeps.
  const Embedding& actor_embedding() const { return actor_embedding_; }
  const torch::nn::Linear& mu_head() const { return mu_head_; }

 private:
  torch::Tensor ValueFrom(const torch::Tensor& features, const torch::Tensor& critic_extra);
  torch::Tensor MuFrom(const torch::Tensor& features);

 public:
  /// The critic's input: `obs` itself, or with a centralized critic the global view:
  /// critic_extra in place of self, and the sets as the env's critic_sets rewrites them
  /// (unchanged when unset). The perimeter shifts relative sets to region-centred
  /// coordinates, a view no single defender can change by moving relative to the others
  /// (docs/ppo.md, "collapse").
  SetBatch CriticView(const SetBatch& obs, const torch::Tensor& critic_extra) const;
  /// The env's rewrite of the sets for the centralized critic (the env adapter's).
  using CriticSetsFn = std::function<SetBatch(const SetBatch& obs)>;
  void set_critic_sets(CriticSetsFn fn) { critic_sets_ = std::move(fn); }

 private:
  CriticSetsFn critic_sets_;

  ModelConfig config_;
  SetDims dims_;
  int action_dim_, critic_extra_dim_;
  Embedding actor_embedding_, critic_embedding_;  // the same object when shared
  torch::nn::Linear mu_head_{nullptr}, value_head_{nullptr};
  torch::Tensor log_std_;
};
TORCH_MODULE(ActorCritic);

}  // namespace counterswarm::nn
