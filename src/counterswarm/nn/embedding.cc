#include "counterswarm/nn/embedding.h"

#include <algorithm>
#include <cmath>

#include "counterswarm/common/check.h"

namespace counterswarm::nn {

SetBatch SetBatch::Index(const torch::Tensor& index) const {
  return {self.index_select(0, index), mates.index_select(0, index),
          mate_mask.index_select(0, index), foes.index_select(0, index),
          foe_mask.index_select(0, index)};
}

void SetBatch::CheckShapes() const {
  ThrowUnless(self.defined() && mates.defined() && mate_mask.defined() && foes.defined() &&
                  foe_mask.defined(),
              "SetBatch: every field (self, mates, mate_mask, foes, foe_mask) must be set");
  ThrowUnless(self.dim() == 2 && mates.dim() == 3 && mate_mask.dim() == 2 && foes.dim() == 3 &&
                  foe_mask.dim() == 2,
              "SetBatch: expected self (B×S), mates (B×M×F), mate_mask (B×M), foes (B×O×F), "
              "foe_mask (B×O); got ranks {}, {}, {}, {}, {}",
              self.dim(), mates.dim(), mate_mask.dim(), foes.dim(), foe_mask.dim());
  const int64_t b = self.size(0);
  ThrowUnless(mates.size(0) == b && mate_mask.size(0) == b && foes.size(0) == b &&
                  foe_mask.size(0) == b,
              "SetBatch: all fields need the same batch size {}", b);
  ThrowUnless(mate_mask.size(1) == mates.size(1), "SetBatch: mate_mask has {} slots, mates {}",
              mate_mask.size(1), mates.size(1));
  ThrowUnless(foe_mask.size(1) == foes.size(1), "SetBatch: foe_mask has {} slots, foes {}",
              foe_mask.size(1), foes.size(1));
}

const std::vector<std::string>& EmbeddingKinds() {
  static const std::vector<std::string> kinds = {"concat", "mean", "attention"};
  return kinds;
}

void EmbeddingConfig::Validate() const {
  const auto& k = EmbeddingKinds();
  ThrowUnless(std::find(k.begin(), k.end(), kind) != k.end(),
              "model.embedding must be one of concat, mean, attention; got '{}'", kind);
  ThrowUnless(hidden >= 1, "model.hidden must be >= 1, got {}", hidden);
  ThrowUnless(hidden_layers >= 1, "model.hidden_layers must be >= 1, got {}", hidden_layers);
  ThrowUnless(set_dim >= 1, "model.set_dim must be >= 1, got {}", set_dim);
  ThrowUnless(phi_layers >= 0, "model.phi_layers must be >= 0, got {}", phi_layers);
  ThrowUnless(activation == "tanh" || activation == "relu",
              "model.activation must be 'tanh' or 'relu', got '{}'", activation);
}

torch::nn::Sequential MakeMlp(int64_t in, int64_t width, int layers, int64_t out,
                              const std::string& activation, bool act_out) {
  torch::nn::Sequential seq;
  auto add_act = [&] {
    if (activation == "relu") {
      seq->push_back(torch::nn::ReLU());
    } else {
      seq->push_back(torch::nn::Tanh());
    }
  };
  int64_t d = in;
  for (int l = 0; l < layers; ++l) {
    seq->push_back(torch::nn::Linear(d, width));
    add_act();
    d = width;
  }
  seq->push_back(torch::nn::Linear(d, out));
  if (act_out) add_act();
  return seq;
}

void OrthogonalInit(torch::nn::Module& module, const std::string& activation) {
  const double gain = activation == "relu" ? std::sqrt(2.0) : 5.0 / 3.0;
  torch::NoGradGuard no_grad;
  for (auto& m : module.modules(/*include_self=*/false)) {
    if (auto* lin = m->as<torch::nn::Linear>()) {
      torch::nn::init::orthogonal_(lin->weight, gain);
      if (lin->bias.defined()) lin->bias.zero_();
    }
  }
}

namespace {

// out[b] = x[b] · y[b] for contiguous float tensors x (B×n×k), y (B×k×m).
torch::Tensor SmallBmmKernel(const torch::Tensor& x_in, const torch::Tensor& y_in) {
  const auto x = x_in.contiguous(), y = y_in.contiguous();
  const int64_t batch = x.size(0), n = x.size(1), k = x.size(2), m = y.size(2);
  auto out = torch::zeros({batch, n, m}, x.options());
  const float* xp = x.data_ptr<float>();
  const float* yp = y.data_ptr<float>();
  float* op = out.data_ptr<float>();
  for (int64_t b = 0; b < batch; ++b) {
    const float* xb = xp + b * n * k;
    const float* yb = yp + b * k * m;
    float* ob = op + b * n * m;
    for (int64_t i = 0; i < n; ++i) {
      float* orow = ob + i * m;
      for (int64_t l = 0; l < k; ++l) {
        const float s = xb[i * k + l];
        const float* yrow = yb + l * m;
        for (int64_t j = 0; j < m; ++j) orow[j] += s * yrow[j];
      }
    }
  }
  return out;
}

struct SmallBmmFunction : public torch::autograd::Function<SmallBmmFunction> {
  static torch::Tensor forward(torch::autograd::AutogradContext* ctx, const torch::Tensor& a,
                               const torch::Tensor& b) {
    ctx->save_for_backward({a, b});
    return SmallBmmKernel(a, b);
  }
  static torch::autograd::tensor_list backward(torch::autograd::AutogradContext* ctx,
                                               torch::autograd::tensor_list grads) {
    const auto saved = ctx->get_saved_variables();
    const auto& a = saved[0];
    const auto& b = saved[1];
    const auto& g = grads[0];  // B × n × m
    return {SmallBmmKernel(g, b.transpose(1, 2)), SmallBmmKernel(a.transpose(1, 2), g)};
  }
};

}  // namespace

torch::Tensor SmallBmm(const torch::Tensor& a, const torch::Tensor& b) {
  ThrowUnless(a.dim() == 3 && b.dim() == 3 && a.size(0) == b.size(0) && a.size(2) == b.size(1) &&
                  a.scalar_type() == torch::kFloat32 && b.scalar_type() == torch::kFloat32,
              "SmallBmm: expected float (B×n×k)·(B×k×m)");
  return SmallBmmFunction::apply(a, b);
}

torch::Tensor MaskedMean(const torch::Tensor& x, const torch::Tensor& mask) {
  const auto m = mask.unsqueeze(-1);                           // B × N × 1
  const auto count = mask.sum(1, /*keepdim=*/true).clamp_min(1.0);  // B × 1
  return (x * m).sum(1) / count;
}

// ---------------------------------------------------------------- concat

ConcatEmbeddingImpl::ConcatEmbeddingImpl(const EmbeddingConfig& c, const SetDims& dims)
    : dims_(dims), out_dim_(c.hidden) {
  const int64_t in = dims.self_dim + int64_t{dims.max_mates} * dims.mate_dim +
                     int64_t{dims.max_foes} * dims.foe_dim;
  mlp_ = register_module("mlp", MakeMlp(in, c.hidden, c.hidden_layers - 1, c.hidden,
                                        c.activation, /*act_out=*/true));
  OrthogonalInit(*this, c.activation);
}

torch::Tensor ConcatEmbeddingImpl::forward(const SetBatch& b) {
  const int64_t mates = b.mates.size(1), foes = b.foes.size(1);
  ThrowUnless(mates == dims_.max_mates && foes == dims_.max_foes &&
                  b.self.size(1) == dims_.self_dim && b.mates.size(2) == dims_.mate_dim &&
                  b.foes.size(2) == dims_.foe_dim,
              "the concat embedding was trained for {} teammates and {} attackers per defender "
              "({} defenders vs {} attackers) and cannot run with {} teammates and {} attackers; "
              "concatenation is not quantity invariant: use the mean or attention embedding "
              "to change the swarm size",
              dims_.max_mates, dims_.max_foes, dims_.max_mates + 1, dims_.max_foes, mates, foes);
  const int64_t n = b.batch_size();
  // An env without sets (a single drone): concat is an MLP on the flat observation.
  if (mates == 0 && foes == 0) return mlp_->forward(b.self);
  // Padding rows are zeroed so the network sees a fixed value for absent entries.
  auto m = (b.mates * b.mate_mask.unsqueeze(-1)).reshape({n, mates * b.mates.size(2)});
  auto o = (b.foes * b.foe_mask.unsqueeze(-1)).reshape({n, foes * b.foes.size(2)});
  return mlp_->forward(torch::cat({b.self, m, o}, 1));
}

// ---------------------------------------------------------------- mean

MeanEmbeddingImpl::MeanEmbeddingImpl(const EmbeddingConfig& c, const SetDims& dims)
    : dims_(dims), out_dim_(c.hidden) {
  phi_foe_ = register_module(
      "phi_foe", MakeMlp(dims.foe_dim, c.set_dim, c.phi_layers, c.set_dim, c.activation, false));
  phi_mate_ = register_module(
      "phi_mate",
      MakeMlp(dims.mate_dim, c.set_dim, c.phi_layers, c.set_dim, c.activation, false));
  h_ = register_module("h", MakeMlp(dims.self_dim + 2 * c.set_dim, c.hidden, c.hidden_layers - 1,
                                    c.hidden, c.activation, true));
  OrthogonalInit(*this, c.activation);
}

torch::Tensor MeanEmbeddingImpl::forward(const SetBatch& b) {
  ThrowUnless(b.self.size(1) == dims_.self_dim && b.mates.size(2) == dims_.mate_dim &&
                  b.foes.size(2) == dims_.foe_dim,
              "mean embedding: expected self_dim {}, mate_dim {}, foe_dim {}; got {}, {}, {}",
              dims_.self_dim, dims_.mate_dim, dims_.foe_dim, b.self.size(1), b.mates.size(2),
              b.foes.size(2));
  const auto s_o = MaskedMean(phi_foe_->forward(b.foes), b.foe_mask);
  const auto s_m = MaskedMean(phi_mate_->forward(b.mates), b.mate_mask);
  return h_->forward(torch::cat({b.self, s_o, s_m}, 1));
}

// ---------------------------------------------------------------- attention

AttentionEmbeddingImpl::AttentionEmbeddingImpl(const EmbeddingConfig& c, const SetDims& dims)
    : dims_(dims), out_dim_(c.hidden), set_dim_(c.set_dim) {
  f_query_ = register_module(
      "f_query",
      MakeMlp(dims.mate_dim, c.set_dim, c.phi_layers, c.set_dim, c.activation, false));
  f_key_ = register_module(
      "f_key", MakeMlp(dims.foe_dim, c.set_dim, c.phi_layers, c.set_dim, c.activation, false));
  f_value_ = register_module(
      "f_value", MakeMlp(dims.foe_dim, c.set_dim, c.phi_layers, c.set_dim, c.activation, false));
  h_ = register_module("h", MakeMlp(dims.self_dim + 2 * c.set_dim, c.hidden, c.hidden_layers - 1,
                                    c.hidden, c.activation, true));
  OrthogonalInit(*this, c.activation);
}

torch::Tensor AttentionEmbeddingImpl::forward(const SetBatch& b) {
  ThrowUnless(b.self.size(1) == dims_.self_dim && b.mates.size(2) == dims_.mate_dim &&
                  b.foes.size(2) == dims_.foe_dim,
              "attention embedding: expected self_dim {}, mate_dim {}, foe_dim {}; got {}, {}, {}",
              dims_.self_dim, dims_.mate_dim, dims_.foe_dim, b.self.size(1), b.mates.size(2),
              b.foes.size(2));
  const int64_t n = b.batch_size();
  // Queries: the agent itself (relative position 0) first, then its teammates.
  auto self_query_in = torch::zeros({n, 1, b.mates.size(2)}, b.mates.options());
  auto q_in = torch::cat({self_query_in, b.mates}, 1);                      // B × (1+M) × 2
  auto q_mask = torch::cat({torch::ones({n, 1}, b.mate_mask.options()), b.mate_mask}, 1);
  auto q = f_query_->forward(q_in);                                        // B × (1+M) × d
  auto k = f_key_->forward(b.foes);                                        // B × O × d
  auto v = f_value_->forward(b.foes);                                      // B × O × d
  auto scores = SmallBmm(q, k.transpose(1, 2)) / std::sqrt(double(set_dim_));  // B×(1+M)×O
  // Softmax over live attackers only: dead/padded slots get a large negative score, and the
  // weights are multiplied by the mask afterwards so that with no live attacker α = 0
  // (instead of a uniform distribution over dead slots).
  auto fmask = b.foe_mask.unsqueeze(1);                                    // B × 1 × O
  auto alpha = torch::softmax(scores.masked_fill(fmask <= 0.5, -1e9), 2) * fmask;
  last_weights_ = alpha.detach();
  auto e = SmallBmm(alpha, v);                                           // B × (1+M) × d
  auto e_self = e.select(1, 0);
  auto e_pool = MaskedMean(e, q_mask);
  return h_->forward(torch::cat({b.self, e_self, e_pool}, 1));
}

Embedding MakeEmbedding(const EmbeddingConfig& config, const SetDims& dims) {
  config.Validate();
  // Mean and attention pool over the opponents' set; concat also runs without sets.
  const int min_foes = config.kind == "concat" ? 0 : 1;
  ThrowUnless(dims.self_dim >= 1 && dims.mate_dim >= 1 && dims.foe_dim >= 1 &&
                  dims.max_mates >= 0 && dims.max_foes >= min_foes,
              "embedding dims must be positive: self_dim {}, mate_dim {}, foe_dim {}, "
              "max_mates {}, max_foes {}",
              dims.self_dim, dims.mate_dim, dims.foe_dim, dims.max_mates, dims.max_foes);
  if (config.kind == "concat") return std::make_shared<ConcatEmbeddingImpl>(config, dims);
  if (config.kind == "mean") return std::make_shared<MeanEmbeddingImpl>(config, dims);
  return std::make_shared<AttentionEmbeddingImpl>(config, dims);
}

}  // namespace counterswarm::nn
