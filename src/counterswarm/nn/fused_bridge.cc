#include "counterswarm/nn/fused_bridge.h"

#include <cstring>

#include <fmt/ranges.h>

#include "counterswarm/common/check.h"

namespace counterswarm::nn {

using fused::Act;
using fused::EmbeddingSpec;
using fused::Mlp;
using fused::ParamSlot;
namespace {

Act ActOf(const std::string& name) { return name == "relu" ? Act::kRelu : Act::kTanh; }

EmbeddingSpec SpecOf(const EmbeddingConfig& c, const std::string& kind) {
  EmbeddingSpec s;
  s.kind = kind;
  s.hidden = c.hidden;
  s.hidden_layers = c.hidden_layers;
  s.set_dim = c.set_dim;
  s.phi_layers = c.phi_layers;
  s.act = ActOf(c.activation);
  return s;
}

// Copies between a libtorch tensor and its slot (transposing Linear weights).
void ToSlot(const torch::Tensor& t, const ParamSlot& s, float* params) {
  const auto c = t.detach().to(torch::kFloat32).contiguous();
  ThrowUnless(c.sizes().vec() == s.shape, "parameter '{}': libtorch shape {} vs fused {}",
              s.name, fmt::join(c.sizes().vec(), "x"), fmt::join(s.shape, "x"));
  const float* src = c.data_ptr<float>();
  float* dst = params + s.offset;
  if (!s.transposed) {
    std::memcpy(dst, src, sizeof(float) * s.size);
    return;
  }
  const int64_t out = s.shape[0], in = s.shape[1];
  for (int64_t j = 0; j < out; ++j) {
    for (int64_t k = 0; k < in; ++k) dst[k * out + j] = src[j * in + k];
  }
}

torch::Tensor FromSlot(const ParamSlot& s, const float* params) {
  auto t = torch::empty(s.shape, torch::kFloat32);
  float* dst = t.data_ptr<float>();
  const float* src = params + s.offset;
  if (!s.transposed) {
    std::memcpy(dst, src, sizeof(float) * s.size);
    return t;
  }
  const int64_t out = s.shape[0], in = s.shape[1];
  for (int64_t j = 0; j < out; ++j) {
    for (int64_t k = 0; k < in; ++k) dst[j * in + k] = src[k * out + j];
  }
  return t;
}

std::string StateKey(const torch::Tensor& p) {
  return c10::guts::to_string(p.unsafeGetTensorImpl());
}

}  // namespace

fused::NetSpec NetSpecOf(const ModelConfig& model, const SetDims& dims, int action_dim,
                  int critic_extra_dim) {
  model.Validate();
  ThrowUnless(model.embedding.hidden_layers < Mlp::kMaxLayers &&
                  model.embedding.phi_layers < Mlp::kMaxLayers,
              "model.backend = \"fused\" supports at most {} layers per network (model."
              "hidden_layers = {}, model.phi_layers = {}); use model.backend = \"torch\"",
              Mlp::kMaxLayers - 1, model.embedding.hidden_layers, model.embedding.phi_layers);
  ThrowUnless(dims.max_foes <= 256,
              "model.backend = \"fused\" supports at most 256 opponent slots, the env has {}; use "
              "model.backend = \"torch\"",
              dims.max_foes);
  fused::NetSpec s;
  s.actor = SpecOf(model.embedding, model.embedding.kind);
  const std::string critic =
      model.critic_embedding == "same" ? model.embedding.kind : model.critic_embedding;
  s.critic = SpecOf(model.embedding, critic);
  s.share_embedding = model.share_embedding;
  s.bound_mean = model.bound_mean;
  s.dims = {dims.self_dim, dims.max_mates, dims.mate_dim, dims.max_foes, dims.foe_dim};
  s.action_dim = action_dim;
  s.critic_extra_dim = critic_extra_dim;
  return s;
}

fused::SetInput SetInputOf(const SetBatch& b) {
  auto ptr = [](const torch::Tensor& t) -> const float* {
    if (!t.defined() || t.numel() == 0) return nullptr;
    ThrowUnless(t.is_contiguous() && t.scalar_type() == torch::kFloat32,
                "fused backend: observation tensors must be contiguous float32");
    return t.data_ptr<float>();
  };
  fused::SetInput in;
  in.dims.self_dim = static_cast<int>(b.self.size(1));
  in.dims.max_mates = static_cast<int>(b.mates.size(1));
  in.dims.mate_dim = static_cast<int>(b.mates.size(2));
  in.dims.max_foes = static_cast<int>(b.foes.size(1));
  in.dims.foe_dim = static_cast<int>(b.foes.size(2));
  in.self = ptr(b.self);
  in.mates = ptr(b.mates);
  in.mate_mask = ptr(b.mate_mask);
  in.foes = ptr(b.foes);
  in.foe_mask = ptr(b.foe_mask);
  return in;
}

void CopyFromTorch(ActorCriticImpl& model, fused::ActorCritic* net) {
  const auto named = model.named_parameters();
  ThrowUnless(named.size() == net->table().slots().size(),
              "the libtorch network has {} parameter tensors, the fused one {}", named.size(),
              net->table().slots().size());
  for (const auto& item : named) ToSlot(item.value(), net->table().Get(item.key()), net->params());
  net->RefreshCopies();
}

void CopyToTorch(const fused::ActorCritic& net, ActorCriticImpl* model) {
  torch::NoGradGuard no_grad;
  for (auto& item : model->named_parameters()) {
    item.value().copy_(FromSlot(net.table().Get(item.key()), net.params()));
  }
}

void AdamFromTorch(ActorCriticImpl& model, torch::optim::Adam& optimizer,
                   const fused::ActorCritic& net, fused::Adam* adam) {
  std::fill(adam->exp_avg().begin(), adam->exp_avg().end(), 0.f);
  std::fill(adam->exp_avg_sq().begin(), adam->exp_avg_sq().end(), 0.f);
  adam->set_step(0);
  auto& state = optimizer.state();
  for (const auto& item : model.named_parameters()) {
    const auto it = state.find(StateKey(item.value()));
    if (it == state.end()) continue;
    const auto& s = static_cast<const torch::optim::AdamParamState&>(*it->second);
    const ParamSlot& slot = net.table().Get(item.key());
    ToSlot(s.exp_avg(), slot, adam->exp_avg().data());
    ToSlot(s.exp_avg_sq(), slot, adam->exp_avg_sq().data());
    adam->set_step(s.step());
  }
}

void AdamToTorch(const fused::Adam& adam, const fused::ActorCritic& net, ActorCriticImpl& model,
                 torch::optim::Adam* optimizer) {
  if (adam.step() == 0) return;
  auto& state = optimizer->state();
  for (const auto& item : model.named_parameters()) {
    const ParamSlot& slot = net.table().Get(item.key());
    auto s = std::make_unique<torch::optim::AdamParamState>();
    s->step(adam.step());
    s->exp_avg(FromSlot(slot, adam.exp_avg().data()));
    s->exp_avg_sq(FromSlot(slot, adam.exp_avg_sq().data()));
    state[StateKey(item.value())] = std::move(s);
  }
}

}  // namespace counterswarm::nn
