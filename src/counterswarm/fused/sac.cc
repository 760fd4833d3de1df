#include "counterswarm/fused/sac.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>
#include <random>

#include "counterswarm/common/check.h"

namespace counterswarm::fused {
namespace {

constexpr float kLogStdMin = -20.f, kLogStdMax = 2.f;
constexpr float kSquashEps = 1e-6f;

// Rows [0, n) of x (n × dx) and y (n × dy) side by side into out (n × (dx + dy)).
void Concat(const float* x, int dx, const float* y, int dy, int64_t n, float* out) {
  const int d = dx + dy;
  for (int64_t i = 0; i < n; ++i) {
    std::memcpy(out + i * d, x + i * dx, sizeof(float) * dx);
    if (y) std::memcpy(out + i * d + dx, y + i * dy, sizeof(float) * dy);
  }
}

void InitUniform(const Mlp& mlp, std::mt19937_64& gen, float* params) {
  for (const Dense& d : mlp.layers()) {
    // torch::nn::Linear::reset_parameters: kaiming_uniform(a = √5) gives U(±1/√in) for
    // the weight, and the bias is U(±1/√in) too.
    const float bound = 1.f / std::sqrt(static_cast<float>(d.in));
    std::uniform_real_distribution<float> u(-bound, bound);
    for (int64_t j = 0; j < int64_t{d.in} * d.out; ++j) params[d.wt + j] = u(gen);
    for (int j = 0; j < d.out; ++j) params[d.b + j] = u(gen);
  }
}

// W (out × in) from Wt (in × out) for every layer of `mlp`, in 16 × 16 tiles: the plain
// loop of Mlp::RefreshCopies writes with stride `in` and cost ~8 % of an update at 256 wide.
void RefreshCopiesTiled(const Mlp& mlp, const float* params, float* copies) {
  constexpr int kTile = 16;
  for (const Dense& d : mlp.layers()) {
    const float* wt = params + d.wt;
    float* w = copies + d.w;
    for (int k0 = 0; k0 < d.in; k0 += kTile) {
      const int k1 = std::min(d.in, k0 + kTile);
      for (int j0 = 0; j0 < d.out; j0 += kTile) {
        const int j1 = std::min(d.out, j0 + kTile);
        for (int k = k0; k < k1; ++k) {
          for (int j = j0; j < j1; ++j) w[int64_t{j} * d.in + k] = wt[int64_t{k} * d.out + j];
        }
      }
    }
  }
}

}  // namespace

SacLearner::SacLearner(const SacConfig& c)
    : config_(c), actor_adam_(0), critic_adam_(0), alpha_adam_(1) {
  ThrowUnless(c.obs_dim >= 1, "fused SAC: obs_dim must be >= 1, got {}", c.obs_dim);
  ThrowUnless(c.act_dim >= 1, "fused SAC: act_dim must be >= 1, got {}", c.act_dim);
  ThrowUnless(c.hidden >= 1, "fused SAC: hidden must be >= 1, got {}", c.hidden);
  ThrowUnless(c.hidden_layers >= 0 && c.hidden_layers < Mlp::kMaxLayers,
              "fused SAC: hidden_layers must be in [0, {}), got {}", Mlp::kMaxLayers,
              c.hidden_layers);
  ThrowUnless(c.gamma >= 0 && c.gamma <= 1, "fused SAC: gamma must be in [0, 1], got {}",
              c.gamma);
  ThrowUnless(c.tau >= 0 && c.tau <= 1, "fused SAC: tau must be in [0, 1], got {}", c.tau);
  ThrowUnless(c.actor_lr > 0 && c.critic_lr > 0 && c.alpha_lr > 0,
              "fused SAC: learning rates must be > 0 (actor {}, critic {}, alpha {})",
              c.actor_lr, c.critic_lr, c.alpha_lr);
  ThrowUnless(c.threads >= 1 && c.threads <= 256, "fused SAC: threads must be in [1, 256], got {}",
              c.threads);
  target_entropy_ = c.target_entropy.value_or(-static_cast<double>(c.act_dim));
  workers_.resize(c.threads);
  pool_ = OwnPool(c.threads);
  log_alpha_ = static_cast<float>(c.initial_log_alpha);
  actor_ = Mlp(&actor_table_, &actor_copies_n_, "actor", c.obs_dim, c.hidden, c.hidden_layers,
               2 * c.act_dim, Act::kRelu, false);
  const int qin = c.obs_dim + c.act_dim;
  qf1_ = Mlp(&critic_table_, &critic_copies_n_, "qf1", qin, c.hidden, c.hidden_layers, 1,
             Act::kRelu, false);
  qf2_ = Mlp(&critic_table_, &critic_copies_n_, "qf2", qin, c.hidden, c.hidden_layers, 1,
             Act::kRelu, false);
  actor_params_.assign(actor_table_.size(), 0.f);
  critic_params_.assign(critic_table_.size(), 0.f);
  target_params_.assign(critic_table_.size(), 0.f);
  actor_grad_.assign(actor_table_.size(), 0.f);
  critic_grad_.assign(critic_table_.size(), 0.f);
  actor_copies_.assign(actor_copies_n_, 0.f);
  critic_copies_.assign(critic_copies_n_, 0.f);
  actor_adam_ = Adam(actor_table_.size());
  critic_adam_ = Adam(critic_table_.size());
}

void SacLearner::InitParams(uint64_t seed) {
  std::mt19937_64 gen(seed);
  InitUniform(actor_, gen, actor_params_.data());
  InitUniform(qf1_, gen, critic_params_.data());
  InitUniform(qf2_, gen, critic_params_.data());
  target_params_ = critic_params_;
  RefreshCopies();
}

void SacLearner::RefreshCopies() {
  RefreshCopiesTiled(actor_, actor_params_.data(), actor_copies_.data());
  RefreshCopiesTiled(qf1_, critic_params_.data(), critic_copies_.data());
  RefreshCopiesTiled(qf2_, critic_params_.data(), critic_copies_.data());
}

void SacLearner::set_lr_scale(double scale) {
  ThrowUnless(scale >= 0 && scale <= 1, "fused SAC: the learning-rate scale must be in [0, 1], got {}",
              scale);
  lr_scale_ = scale;
}

void SacLearner::Reserve(int64_t n) {
  if (n <= capacity_) return;
  capacity_ = n;
  const size_t a = config_.act_dim;
  y_.resize(n);
  logp_.resize(n);
  sigma_.resize(n * a);
  const int64_t chunks = (n + kChunk - 1) / kChunk;
  chunk_grads_.resize(chunks * std::max(actor_table_.size(), critic_table_.size()));
  chunk_sums_.resize(chunks);
}

size_t SacLearner::scratch_capacity() const {
  size_t c = 0;
  for (const Worker& w : workers_) c += w.arena.capacity();
  return c;
}

void SacLearner::ForChunks(int64_t n, const std::function<void(int64_t, Worker&)>& fn) {
  const int64_t chunks = (n + kChunk - 1) / kChunk;
  const int64_t parts = static_cast<int64_t>(workers_.size());
  if (!pool_.get() || chunks < 2) {
    for (int64_t c = 0; c < chunks; ++c) fn(c, workers_[0]);
    return;
  }
  pool_.get()->ParallelFor(parts, [&](int64_t t0, int64_t t1) {
    for (int64_t t = t0; t < t1; ++t) {
      for (int64_t c = t; c < chunks; c += parts) fn(c, workers_[t]);
    }
  });
}

void SacLearner::SumChunkGradients(int64_t chunks, size_t size, float* out) const {
  const size_t stride = std::max(actor_table_.size(), critic_table_.size());
  std::copy_n(chunk_grads_.data(), size, out);
  for (int64_t c = 1; c < chunks; ++c) {
    const float* g = chunk_grads_.data() + c * stride;
    for (size_t j = 0; j < size; ++j) out[j] += g[j];
  }
}

void SacLearner::Sample(const float* out, const float* eps, int64_t n, float* a, int64_t lda,
                        float* logp, float* sigma) const {
  const int na = config_.act_dim;
  const float log_sqrt_2pi = static_cast<float>(0.5 * std::log(2.0 * std::numbers::pi));
  for (int64_t i = 0; i < n; ++i) {
    const float* mu = out + i * 2 * na;
    const float* raw_ls = mu + na;
    const float* e = eps + i * na;
    float lp = 0.f;
    for (int k = 0; k < na; ++k) {
      const float ls = std::clamp(raw_ls[k], kLogStdMin, kLogStdMax);
      const float s = std::exp(ls);
      // std::tanh, not the kernels' approximation: near saturation 1 − a² is tiny and the
      // log below would magnify the approximation's error.
      const float act = std::tanh(mu[k] + s * e[k]);
      // log N(u; μ, σ) with (u − μ)/σ = ε exactly.
      lp += -0.5f * e[k] * e[k] - ls - log_sqrt_2pi - std::log(1.f - act * act + kSquashEps);
      a[i * lda + k] = act;
      if (sigma) sigma[i * na + k] = s;
    }
    logp[i] = lp;
  }
}

void SacLearner::InputGrad(const Mlp& mlp, const float* copies, const Mlp::Tape& tape,
                           float* dy, float* dx, int64_t lddx, bool accumulate,
                           Arena<float>& arena) const {
  const int64_t n = tape.n;
  const auto& layers = mlp.layers();
  for (size_t l = layers.size(); l-- > 0;) {
    const Dense& d = layers[l];
    ActivationBackward(d.act, tape.y[l], d.out, dy, d.out, n, d.out);
    if (l > 0) {
      float* dprev = arena.Take(static_cast<size_t>(n) * d.in);
      LinearInputGrad(dy, d.out, n, d.out, copies + d.w, d.in, dprev, d.in, false);
      dy = dprev;
    } else {
      LinearInputGrad(dy, d.out, n, d.out, copies + d.w, d.in, dx, lddx, accumulate);
    }
  }
}

// Rows of chunk c of a batch of n: [begin, begin + m).
namespace {
struct Rows {
  int64_t begin, m;
};
Rows ChunkRows(int64_t c, int64_t n) {
  const int64_t begin = c * SacLearner::kChunk;
  return {begin, std::min(SacLearner::kChunk, n - begin)};
}
}  // namespace

void SacLearner::TargetChunk(const SacBatch& b, const float* eps_next, float alpha, int64_t c,
                             Arena<float>& arena) {
  const auto [begin, m] = ChunkRows(c, batch_n_);
  const int na = config_.act_dim, no = config_.obs_dim, dq = no + na;
  arena.Reset();
  Mlp::Tape tape;
  const float* next_obs = b.next_obs + begin * no;
  const float* out =
      actor_.Forward({actor_params_.data(), nullptr}, arena, next_obs, no, m, &tape);
  float* qin = arena.Take(static_cast<size_t>(m) * dq);
  Concat(next_obs, no, nullptr, na, m, qin);
  float* logp = logp_.data() + begin;
  Sample(out, eps_next + begin * na, m, qin + no, dq, logp, nullptr);
  const Weights wt{target_params_.data(), nullptr};
  const float* q1 = qf1_.Forward(wt, arena, qin, dq, m, &tape);
  const float* q2 = qf2_.Forward(wt, arena, qin, dq, m, &tape);
  const float gamma = static_cast<float>(config_.gamma);
  for (int64_t i = 0; i < m; ++i) {
    const float v = std::min(q1[i], q2[i]) - alpha * logp[i];
    y_[begin + i] = b.reward[begin + i] + (1.f - b.done[begin + i]) * gamma * v;
  }
  arena.Reset();
}

void SacLearner::CriticChunk(const SacBatch& b, int64_t c, Arena<float>& arena) {
  const auto [begin, m] = ChunkRows(c, batch_n_);
  const int na = config_.act_dim, no = config_.obs_dim, dq = no + na;
  const float inv_n = 1.f / static_cast<float>(batch_n_);
  arena.Reset();
  const Weights w{critic_params_.data(), critic_copies_.data()};
  float* qin = arena.Take(static_cast<size_t>(m) * dq);
  Concat(b.obs + begin * no, no, b.action + begin * na, na, m, qin);
  Mlp::Tape t1, t2;
  const float* q1 = qf1_.Forward(w, arena, qin, dq, m, &t1);
  const float* q2 = qf2_.Forward(w, arena, qin, dq, m, &t2);
  float* d1 = arena.Take(m);
  float* d2 = arena.Take(m);
  ChunkSums& sums = chunk_sums_[c];
  sums = {};
  for (int64_t i = 0; i < m; ++i) {
    const float y = y_[begin + i];
    const float e1 = q1[i] - y, e2 = q2[i] - y;
    sums.l1 += double{e1} * e1;
    sums.l2 += double{e2} * e2;
    sums.qsum += q1[i];
    d1[i] = 2.f * e1 * inv_n;
    d2[i] = 2.f * e2 * inv_n;
  }
  float* grad = chunk_grads_.data() + c * std::max(actor_table_.size(), critic_table_.size());
  std::fill_n(grad, critic_table_.size(), 0.f);
  qf1_.Backward(w, arena, t1, d1, grad);
  qf2_.Backward(w, arena, t2, d2, grad);
  arena.Reset();
}

void SacLearner::ActorChunk(const SacBatch& b, const float* eps_cur, float alpha, int64_t c,
                            Arena<float>& arena) {
  const auto [begin, m] = ChunkRows(c, batch_n_);
  const int na = config_.act_dim, no = config_.obs_dim, dq = no + na;
  const float inv_n = 1.f / static_cast<float>(batch_n_);
  arena.Reset();
  Mlp::Tape ta, t1, t2;
  const Weights wa{actor_params_.data(), actor_copies_.data()};
  const Weights wc{critic_params_.data(), critic_copies_.data()};
  const float* obs = b.obs + begin * no;
  const float* eps = eps_cur + begin * na;
  float* logp = logp_.data() + begin;
  float* sigma = sigma_.data() + begin * na;
  const float* out = actor_.Forward(wa, arena, obs, no, m, &ta);
  float* qin = arena.Take(static_cast<size_t>(m) * dq);
  Concat(obs, no, nullptr, na, m, qin);
  Sample(out, eps, m, qin + no, dq, logp, sigma);
  const float* q1 = qf1_.Forward(wc, arena, qin, dq, m, &t1);
  const float* q2 = qf2_.Forward(wc, arena, qin, dq, m, &t2);
  float* d1 = arena.Take(m);
  float* d2 = arena.Take(m);
  ChunkSums& sums = chunk_sums_[c];
  sums.actor = sums.logp = 0;
  for (int64_t i = 0; i < m; ++i) {
    sums.actor += double{alpha} * logp[i] - std::min(q1[i], q2[i]);
    sums.logp += logp[i];
    // ∂(−min)/∂Q with libtorch's tie rule (half the gradient to each side).
    const float w1 = q1[i] < q2[i] ? 1.f : q1[i] == q2[i] ? 0.5f : 0.f;
    d1[i] = -w1 * inv_n;
    d2[i] = -(1.f - w1) * inv_n;
  }
  // ∂L/∂(s, ã) of both critics; only the action columns are used.
  float* dx = arena.Take(static_cast<size_t>(m) * dq);
  InputGrad(qf1_, critic_copies_.data(), t1, d1, dx, dq, false, arena);
  InputGrad(qf2_, critic_copies_.data(), t2, d2, dx, dq, true, arena);
  // Back through the sample, with u = μ + σε, a = tanh(u), c = ∂(−log(1 − a² + δ))/∂u:
  //   ∂L/∂μ     = (α/n)·c + ∂L/∂a·(1 − a²)   (the Gaussian term's μ-dependence cancels)
  //   ∂L/∂log σ = σε·∂L/∂μ − α/n             (0 where log σ is clamped)
  float* dout = arena.Take(static_cast<size_t>(m) * 2 * na);
  const float an = alpha * inv_n;
  for (int64_t i = 0; i < m; ++i) {
    const float* raw_ls = out + i * 2 * na + na;
    const float* e = eps + i * na;
    for (int k = 0; k < na; ++k) {
      const float act = qin[i * dq + no + k], one_m = 1.f - act * act;
      const float cc = 2.f * act * one_m / (one_m + kSquashEps);
      const float dmu = an * cc + dx[i * dq + no + k] * one_m;
      const bool inside = raw_ls[k] >= kLogStdMin && raw_ls[k] <= kLogStdMax;
      dout[i * 2 * na + k] = dmu;
      dout[i * 2 * na + na + k] = inside ? sigma[i * na + k] * e[k] * dmu - an : 0.f;
    }
  }
  float* grad = chunk_grads_.data() + c * std::max(actor_table_.size(), critic_table_.size());
  std::fill_n(grad, actor_table_.size(), 0.f);
  actor_.Backward(wa, arena, ta, dout, grad);
  arena.Reset();
}

SacStats SacLearner::Update(const SacBatch& b, const float* eps_next, const float* eps_cur) {
  const int64_t n = b.n;
  ThrowUnless(n >= 1, "fused SAC update: empty batch");
  ThrowUnless(b.obs && b.action && b.reward && b.next_obs && b.done,
              "fused SAC update: the batch needs obs, action, reward, next_obs and done");
  ThrowUnless(eps_next && eps_cur, "fused SAC update: missing noise (eps_next, eps_cur)");
  Reserve(n);
  batch_n_ = n;
  const int64_t chunks = (n + kChunk - 1) / kChunk;
  const float alpha = std::exp(log_alpha_);
  SacStats st;
  st.alpha = alpha;

  // 1. Critic target from the next states (no gradient).
  ForChunks(n, [&](int64_t c, Worker& w) { TargetChunk(b, eps_next, alpha, c, w.arena); });

  // 2. Critic loss Σ_j mean (Q_j − y)² and one Adam step on both critics.
  ForChunks(n, [&](int64_t c, Worker& w) { CriticChunk(b, c, w.arena); });
  SumChunkGradients(chunks, critic_table_.size(), critic_grad_.data());
  double l1 = 0, l2 = 0, qsum = 0;
  for (int64_t c = 0; c < chunks; ++c) {
    l1 += chunk_sums_[c].l1;
    l2 += chunk_sums_[c].l2;
    qsum += chunk_sums_[c].qsum;
  }
  st.qf1_loss = l1 / static_cast<double>(n);
  st.qf2_loss = l2 / static_cast<double>(n);
  st.critic_loss = st.qf1_loss + st.qf2_loss;
  st.qf1_mean = qsum / static_cast<double>(n);
  critic_adam_.Step(critic_params_.data(), critic_grad_.data(), lr_scale_ * config_.critic_lr,
                    config_.adam_eps);
  RefreshCopiesTiled(qf1_, critic_params_.data(), critic_copies_.data());
  RefreshCopiesTiled(qf2_, critic_params_.data(), critic_copies_.data());

  // 3. Actor loss mean(α log π − min(Q1, Q2)) through the updated critics.
  ForChunks(n, [&](int64_t c, Worker& w) { ActorChunk(b, eps_cur, alpha, c, w.arena); });
  SumChunkGradients(chunks, actor_table_.size(), actor_grad_.data());
  double loss = 0, lp = 0;
  for (int64_t c = 0; c < chunks; ++c) {
    loss += chunk_sums_[c].actor;
    lp += chunk_sums_[c].logp;
  }
  st.actor_loss = loss / static_cast<double>(n);
  st.log_pi = lp / static_cast<double>(n);
  actor_adam_.Step(actor_params_.data(), actor_grad_.data(), lr_scale_ * config_.actor_lr,
                   config_.adam_eps);
  RefreshCopiesTiled(actor_, actor_params_.data(), actor_copies_.data());

  // 4. Temperature: L_α = mean(−log α · (log π + H̄)), log π detached (0 without autotune).
  if (config_.autotune) {
    double s = 0;
    for (int64_t i = 0; i < n; ++i) s += logp_[i] + target_entropy_;
    const double m = s / static_cast<double>(n);
    st.alpha_loss = -double{log_alpha_} * m;
    const float g = static_cast<float>(-m);
    alpha_adam_.Step(&log_alpha_, &g, lr_scale_ * config_.alpha_lr, config_.adam_eps);
  }

  // 5. Polyak averaging of the targets (padding is 0 in both buffers and stays 0).
  const float tau = static_cast<float>(config_.tau);
  const float keep = static_cast<float>(1.0 - config_.tau);
  float* t = target_params_.data();
  const float* p = critic_params_.data();
  for (size_t j = 0; j < target_params_.size(); ++j) t[j] = tau * p[j] + keep * t[j];
  return st;
}

void SacLearner::Act(const float* obs, int64_t n, const float* eps, float* action) {
  ThrowUnless(n >= 0 && (n == 0 || (obs && action)), "fused SAC act: bad arguments");
  if (n == 0) return;
  const int na = config_.act_dim;
  Arena<float>& arena = workers_[0].arena;
  arena.Reset();
  Mlp::Tape tape;
  const float* out =
      actor_.Forward({actor_params_.data(), nullptr}, arena, obs, config_.obs_dim, n, &tape);
  if (eps) {
    float* logp = arena.Take(n);
    Sample(out, eps, n, action, na, logp, nullptr);
  } else {
    for (int64_t i = 0; i < n; ++i) {
      for (int k = 0; k < na; ++k) action[i * na + k] = std::tanh(out[i * 2 * na + k]);
    }
  }
  arena.Reset();
}

double SacLearner::UpdateFlops(int64_t n) const {
  // Forwards: actor ×2, each critic ×3 (target, loss, actor step). Backwards: the critic
  // loss's (parameter + input gradients, ≈ 2 forwards each), the actor step's critic input
  // gradients (≈ 1 forward each) and the actor's (≈ 2 forwards).
  return 4.0 * actor_.Flops(n) + 6.0 * (qf1_.Flops(n) + qf2_.Flops(n));
}

}  // namespace counterswarm::fused
