#include "counterswarm/fused/actor_critic.h"

#include <algorithm>
#include <cstring>

#include "counterswarm/common/check.h"

namespace counterswarm::fused {
namespace {

Dense MakeDense(ParamTable* table, size_t* copies, const std::string& name, int in, int out,
                Act act) {
  Dense d;
  d.in = in;
  d.out = out;
  d.act = act;
  d.wt = table->Add(name + ".weight", {out, in}, true);
  d.b = table->Add(name + ".bias", {out}, false);
  d.w = *copies;
  *copies += static_cast<size_t>(in) * out;
  return d;
}

void Transpose(const Dense& d, const float* params, float* copies) {
  const float* wt = params + d.wt;
  float* w = copies + d.w;
  for (int k = 0; k < d.in; ++k) {
    for (int j = 0; j < d.out; ++j) w[int64_t{j} * d.in + k] = wt[int64_t{k} * d.out + j];
  }
}

}  // namespace

ActorCritic::ActorCritic(const NetSpec& spec) : spec_(spec) {
  ThrowUnless(spec.action_dim >= 1, "fused network: action_dim must be >= 1, got {}",
              spec.action_dim);
  ThrowUnless(spec.critic_extra_dim >= 0, "fused network: critic_extra_dim must be >= 0");
  ThrowUnless(!(spec.share_embedding && spec.critic_extra_dim > 0),
              "fused network: a shared embedding cannot read a centralized critic input");
  actor_ = MakeSetEmbedding(spec.actor, spec.dims, "actor_embedding", &table_, &num_copies_);
  int critic_out = actor_->output_dim();
  if (!spec.share_embedding) {
    Dims cdims = spec.dims;
    if (spec.critic_extra_dim > 0) cdims.self_dim = spec.critic_extra_dim;
    critic_ = MakeSetEmbedding(spec.critic, cdims, "critic_embedding", &table_, &num_copies_);
    critic_out = critic_->output_dim();
  }
  mu_head_ = MakeDense(&table_, &num_copies_, "mu_head", actor_->output_dim(), spec.action_dim,
                       spec.bound_mean ? Act::kTanh : Act::kNone);
  value_head_ = MakeDense(&table_, &num_copies_, "value_head",
                          critic_out + spec.critic_extra_dim, 1, Act::kNone);
  log_std_ = table_.Add("log_std", {spec.action_dim}, false);
  params_.assign(table_.size(), 0.f);
  copies_.assign(num_copies_, 0.f);
}

void ActorCritic::RefreshCopies() {
  actor_->RefreshCopies(params_.data(), copies_.data());
  if (critic_) critic_->RefreshCopies(params_.data(), copies_.data());
  Transpose(mu_head_, params_.data(), copies_.data());
  Transpose(value_head_, params_.data(), copies_.data());
}

void ActorCritic::Forward(Context& ctx, const AcInput& in, const int64_t* idx, int64_t n,
                          float* mu, float* value) const {
  ctx.floats.Reset();
  ctx.ints.Reset();
  ctx.n = n;
  const Weights w{params_.data(), copies_.data()};
  const float* fa = nullptr;
  if (mu || spec_.share_embedding) {
    fa = actor_->Forward(w, ctx.floats, ctx.ints, in.actor, idx, n, &ctx.actor);
  }
  if (mu) {
    float* m = ctx.floats.Take(static_cast<size_t>(n) * spec_.action_dim);
    LinearForward(fa, mu_head_.in, n, mu_head_.in, w.params + mu_head_.wt,
                  w.params + mu_head_.b, spec_.action_dim, mu_head_.act, m, spec_.action_dim);
    std::memcpy(mu, m, sizeof(float) * n * spec_.action_dim);
    ctx.mu = m;
  }
  if (value) {
    const float* fc =
        critic_ ? critic_->Forward(w, ctx.floats, ctx.ints, in.critic, idx, n, &ctx.critic) : fa;
    const int x = spec_.critic_extra_dim, f = value_head_.in - x;
    const float* vin = fc;
    if (x > 0) {
      float* cat = ctx.floats.Take(static_cast<size_t>(n) * value_head_.in);
      for (int64_t s = 0; s < n; ++s) {
        float* row = cat + s * value_head_.in;
        for (int c = 0; c < f; ++c) row[c] = fc[s * f + c];
        const float* extra = in.critic.self + idx[s] * x;
        for (int c = 0; c < x; ++c) row[f + c] = extra[c];
      }
      vin = cat;
    }
    ctx.value_in = vin;
    LinearForward(vin, value_head_.in, n, value_head_.in, w.params + value_head_.wt,
                  w.params + value_head_.b, 1, Act::kNone, value, 1);
  }
}

double ActorCritic::Flops(const Context& ctx) const {
  const double n = static_cast<double>(ctx.n);
  double f = actor_->Flops(ctx.actor) + 2.0 * n * (mu_head_.in * mu_head_.out + value_head_.in);
  if (critic_) f += critic_->Flops(ctx.critic);
  return f;
}

void ActorCritic::Backward(Context& ctx, const float* dmu, const float* dvalue,
                           float* grad) const {
  const int64_t n = ctx.n;
  const Weights w{params_.data(), copies_.data()};
  const int a = spec_.action_dim, fa_dim = mu_head_.in, fc_dim = value_head_.in -
                                                                  spec_.critic_extra_dim;
  // μ head.
  float* dm = ctx.floats.Take(static_cast<size_t>(n) * a);
  std::memcpy(dm, dmu, sizeof(float) * n * a);
  ActivationBackward(mu_head_.act, ctx.mu, a, dm, a, n, a);
  LinearParamGrad(ctx.actor.out, fa_dim, dm, a, n, fa_dim, a, grad + mu_head_.wt,
                  grad + mu_head_.b);
  float* dfa = ctx.floats.Take(static_cast<size_t>(n) * fa_dim);
  LinearInputGrad(dm, a, n, a, w.copies + mu_head_.w, fa_dim, dfa, fa_dim, false);
  // Value head.
  LinearParamGrad(ctx.value_in, value_head_.in, dvalue, 1, n, value_head_.in, 1,
                  grad + value_head_.wt, grad + value_head_.b);
  float* dvin = ctx.floats.Take(static_cast<size_t>(n) * value_head_.in);
  LinearInputGrad(dvalue, 1, n, 1, w.copies + value_head_.w, value_head_.in, dvin,
                  value_head_.in, false);
  if (!critic_) {
    for (int64_t s = 0; s < n; ++s) {
      for (int c = 0; c < fc_dim; ++c) dfa[s * fa_dim + c] += dvin[s * value_head_.in + c];
    }
    actor_->Backward(w, ctx.floats, ctx.actor, dfa, grad);
    return;
  }
  actor_->Backward(w, ctx.floats, ctx.actor, dfa, grad);
  float* dfc = ctx.floats.Take(static_cast<size_t>(n) * fc_dim);
  for (int64_t s = 0; s < n; ++s) {
    std::memcpy(dfc + s * fc_dim, dvin + s * value_head_.in, sizeof(float) * fc_dim);
  }
  critic_->Backward(w, ctx.floats, ctx.critic, dfc, grad);
}

}  // namespace counterswarm::fused
