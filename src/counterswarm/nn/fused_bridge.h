// Between the fused backend and libtorch: the fused spec of an nn::ActorCritic, and the
// parameters and Adam state copied in both directions (name by name, shapes checked). The
// checkpoint format stays libtorch's: a fused run writes its state through its libtorch
// mirror, so either backend loads either backend's checkpoints.
#pragma once

#include <torch/torch.h>

#include "counterswarm/fused/actor_critic.h"
#include "counterswarm/fused/adam.h"
#include "counterswarm/nn/actor_critic.h"

namespace counterswarm::nn {

/// The fused spec of nn::ActorCritic(model, dims, action_dim, critic_extra_dim). Throws
/// Error naming what the fused backend does not support.
fused::NetSpec NetSpecOf(const ModelConfig& model, const SetDims& dims, int action_dim,
                  int critic_extra_dim);

/// The fused inputs of a libtorch batch and its critic view (contiguous float tensors;
/// they must outlive the result).
fused::SetInput SetInputOf(const SetBatch& batch);

/// Copies every parameter of `model` into `net` (and refreshes its copies); throws Error
/// when a name or shape has no counterpart.
void CopyFromTorch(ActorCriticImpl& model, fused::ActorCritic* net);
/// Copies `net`'s parameters into `model` in place (the tensors keep their identity).
void CopyToTorch(const fused::ActorCritic& net, ActorCriticImpl* model);

/// Adam's moments and step count from `optimizer` (over model->parameters()) into `adam`;
/// a fresh optimizer (no state yet) gives zeros and step 0.
void AdamFromTorch(ActorCriticImpl& model, torch::optim::Adam& optimizer,
                   const fused::ActorCritic& net, fused::Adam* adam);
/// And back, so that optimizer.save() writes the fused run's state.
void AdamToTorch(const fused::Adam& adam, const fused::ActorCritic& net, ActorCriticImpl& model,
                 torch::optim::Adam* optimizer);

}  // namespace counterswarm::nn
