#include "counterswarm/nn/actor_critic.h"

#include <cmath>
#include <numbers>

#include "counterswarm/common/check.h"

namespace counterswarm::nn {

void ModelConfig::Validate() const {
  embedding.Validate();
  ThrowUnless(critic_embedding == "same" || critic_embedding == "concat" ||
                  critic_embedding == "mean" || critic_embedding == "attention",
              "model.critic_embedding must be one of same, concat, mean, attention; got '{}'",
              critic_embedding);
  ThrowUnless(!share_embedding || critic_embedding == "same" ||
                  critic_embedding == embedding.kind,
              "model.share_embedding = true needs model.critic_embedding = \"same\" (one trunk "
              "for actor and critic); got '{}'",
              critic_embedding);
  ThrowUnless(backend == "fused" || backend == "torch",
              "model.backend must be \"fused\" or \"torch\"; got '{}'", backend);
  ThrowUnless(std::isfinite(init_log_std) && init_log_std > -5 && init_log_std < 2,
              "model.init_log_std must be in (-5, 2), got {}", init_log_std);
}

ActorCriticImpl::ActorCriticImpl(const ModelConfig& config, const SetDims& dims, int action_dim,
                                 int critic_extra_dim)
    : config_(config), dims_(dims), action_dim_(action_dim), critic_extra_dim_(critic_extra_dim) {
  config_.Validate();
  ThrowUnless(action_dim >= 1, "action_dim must be >= 1, got {}", action_dim);
  ThrowUnless(critic_extra_dim >= 0, "critic_extra_dim must be >= 0, got {}", critic_extra_dim);
  actor_embedding_ = register_module("actor_embedding", MakeEmbedding(config.embedding, dims));
  ThrowUnless(!(config.share_embedding && critic_extra_dim > 0),
              "model.share_embedding = true cannot be combined with the centralized critic "
              "(ppo.centralized_critic = true, the default): that critic reads the global view, "
              "not the actor's input; set ppo.centralized_critic = false to share the embedding");
  if (config.share_embedding) {
    critic_embedding_ = actor_embedding_;
  } else {
    // A centralized critic reads the global view: team features in place of `self`, the
    // sets as the env rewrites them (see CriticView).
    SetDims cdims = dims;
    if (critic_extra_dim > 0) cdims.self_dim = critic_extra_dim;
    EmbeddingConfig critic = config.embedding;
    if (config.critic_embedding != "same") critic.kind = config.critic_embedding;
    critic_embedding_ = register_module("critic_embedding", MakeEmbedding(critic, cdims));
  }
  mu_head_ = register_module("mu_head",
                             torch::nn::Linear(actor_embedding_->output_dim(), action_dim));
  value_head_ = register_module(
      "value_head", torch::nn::Linear(critic_embedding_->output_dim() + critic_extra_dim, 1));
  {
    torch::NoGradGuard no_grad;
    torch::nn::init::orthogonal_(mu_head_->weight, 0.01);
    mu_head_->bias.zero_();
    torch::nn::init::orthogonal_(value_head_->weight, 1.0);
    value_head_->bias.zero_();
  }
  log_std_ = register_parameter("log_std", torch::full({action_dim}, config.init_log_std));
}

torch::Tensor ActorCriticImpl::MuFrom(const torch::Tensor& features) {
  auto mu = mu_head_->forward(features);
  return config_.bound_mean ? torch::tanh(mu) : mu;
}

torch::Tensor ActorCriticImpl::Mean(const SetBatch& obs) {
  return MuFrom(actor_embedding_->forward(obs));
}

torch::Tensor ActorCriticImpl::ValueFrom(const torch::Tensor& features,
                                         const torch::Tensor& critic_extra) {
  if (critic_extra_dim_ == 0) return value_head_->forward(features).squeeze(-1);
  ThrowUnless(critic_extra.defined() && critic_extra.dim() == 2 &&
                  critic_extra.size(1) == critic_extra_dim_ &&
                  critic_extra.size(0) == features.size(0),
              "critic expects {} extra (centralized) inputs per row", critic_extra_dim_);
  return value_head_->forward(torch::cat({features, critic_extra}, 1)).squeeze(-1);
}

SetBatch ActorCriticImpl::CriticView(const SetBatch& obs, const torch::Tensor& critic_extra) const {
  if (critic_extra_dim_ == 0) return obs;
  ThrowUnless(critic_extra.defined() && critic_extra.dim() == 2 &&
                  critic_extra.size(1) == critic_extra_dim_ &&
                  critic_extra.size(0) == obs.batch_size(),
              "critic expects {} extra (centralized) inputs per row", critic_extra_dim_);
  if (!critic_sets_) return {critic_extra, obs.mates, obs.mate_mask, obs.foes, obs.foe_mask};
  const SetBatch v = critic_sets_(obs);
  return {critic_extra, v.mates, v.mate_mask, v.foes, v.foe_mask};
}

torch::Tensor ActorCriticImpl::Value(const SetBatch& obs, const torch::Tensor& critic_extra) {
  return ValueFrom(critic_embedding_->forward(CriticView(obs, critic_extra)), critic_extra);
}

std::pair<torch::Tensor, torch::Tensor> ActorCriticImpl::MeanAndValue(
    const SetBatch& obs, const torch::Tensor& critic_extra) {
  auto actor_features = actor_embedding_->forward(obs);
  auto critic_features = config_.share_embedding
                             ? actor_features
                             : critic_embedding_->forward(CriticView(obs, critic_extra));
  return {MuFrom(actor_features), ValueFrom(critic_features, critic_extra)};
}

torch::Tensor ActorCriticImpl::LogProb(const torch::Tensor& mean,
                                       const torch::Tensor& action) const {
  const double log_sqrt_2pi = 0.5 * std::log(2.0 * std::numbers::pi);
  auto z = (action - mean) * torch::exp(-log_std_);
  return (-0.5 * z * z - log_std_ - log_sqrt_2pi).sum(-1);
}

torch::Tensor ActorCriticImpl::Entropy() const {
  const double c = 0.5 + 0.5 * std::log(2.0 * std::numbers::pi);
  return (log_std_ + c).sum();
}

}  // namespace counterswarm::nn
