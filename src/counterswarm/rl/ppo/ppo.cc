#include "counterswarm/rl/ppo/ppo.h"

#include <dlfcn.h>
#include <malloc.h>
#include <sys/mman.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <cmath>
#include <numbers>
#include <sstream>

#include <fmt/format.h>

#include "counterswarm/common/check.h"
#include "counterswarm/common/config.h"
#include "counterswarm/io/atomic_file.h"
#include "counterswarm/io/run_dir.h"
#include "counterswarm/nn/fused_bridge.h"

namespace counterswarm::rl::ppo {

namespace {

constexpr int64_t kCheckpointFormat = 1;

double Seconds(std::chrono::steady_clock::time_point a) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count();
}

// OpenBLAS (libblas.so.3 under libtorch) keeps its own thread pool that
// torch::set_num_threads does not control; pin it too so "1 torch thread" means 1 core.
void SetBlasThreads(int n) {
  using Fn = void (*)(int);
  if (auto fn = reinterpret_cast<Fn>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads"))) fn(n);
}

// libtorch allocates and frees the minibatch temporaries (a few hundred KB to MB) every
// step; above glibc's default mmap threshold each one is a fresh mmap + page faults + munmap.
// Keeping them on the heap cut the system time of a training run ~8x and the wall time ~2x
// on the 2-core box (docs/ppo.md). Process-wide, set once, harmless for other code.
void TuneMalloc() {
  static const bool once = [] {
    mallopt(M_MMAP_THRESHOLD, 32 << 20);  // glibc's maximum on 64-bit
    mallopt(M_TRIM_THRESHOLD, 512 << 20);
    return true;
  }();
  (void)once;
}

// A zeroed float tensor on transparent huge pages where the kernel offers them (madvise
// mode). The rollout storage is tens of MB that every minibatch gathers rows from at
// random: with 4 KiB pages nearly every row costs a TLB miss (measured: +4 % env steps/s
// at 10 v 10 with the mean embedding).
torch::Tensor HugePageZeros(const std::vector<int64_t>& shape) {
  constexpr size_t kHuge = size_t{2} << 20;
  int64_t numel = 1;
  for (int64_t d : shape) numel *= d;
  const size_t bytes = std::max<size_t>(kHuge, (numel * sizeof(float) + kHuge - 1) / kHuge * kHuge);
  void* p = std::aligned_alloc(kHuge, bytes);
  ThrowUnless(p != nullptr, "out of memory allocating {} bytes of rollout storage", bytes);
  madvise(p, bytes, MADV_HUGEPAGE);  // advice only: without THP the pages stay small
  std::memset(p, 0, bytes);
  return torch::from_blob(p, shape, [](void* q) { std::free(q); }, torch::kFloat32);
}

std::span<float> Span(const torch::Tensor& t) {
  return {t.data_ptr<float>(), static_cast<size_t>(t.numel())};
}

std::vector<int64_t> Shape(int64_t rows, const env::ObsField& f) {
  std::vector<int64_t> s = {rows};
  for (int d : f.shape) s.push_back(d);
  return s;
}

}  // namespace

// ------------------------------------------------------------------ configs

void PpoConfig::Validate() const {
  ThrowUnless(num_envs >= 1, "ppo.num_envs must be >= 1, got {}", num_envs);
  ThrowUnless(rollout_steps >= 1, "ppo.rollout_steps must be >= 1, got {}", rollout_steps);
  ThrowUnless(epochs >= 1, "ppo.epochs must be >= 1, got {}", epochs);
  ThrowUnless(minibatch_size >= 1, "ppo.minibatch_size must be >= 1, got {}", minibatch_size);
  ThrowUnless(gamma > 0 && gamma <= 1, "ppo.gamma must be in (0, 1], got {}", gamma);
  ThrowUnless(gae_lambda >= 0 && gae_lambda <= 1, "ppo.gae_lambda must be in [0, 1], got {}",
              gae_lambda);
  ThrowUnless(clip > 0 && clip < 1, "ppo.clip must be in (0, 1), got {}", clip);
  ThrowUnless(value_clip >= 0, "ppo.value_clip must be >= 0 (0 = off), got {}", value_clip);
  ThrowUnless(value_coef >= 0, "ppo.value_coef must be >= 0, got {}", value_coef);
  ThrowUnless(entropy_coef >= 0, "ppo.entropy_coef must be >= 0, got {}", entropy_coef);
  ThrowUnless(learning_rate > 0 && learning_rate < 1, "ppo.learning_rate must be in (0, 1), got {}",
              learning_rate);
  ThrowUnless(adam_eps > 0, "ppo.adam_eps must be > 0, got {}", adam_eps);
  ThrowUnless(max_grad_norm > 0, "ppo.max_grad_norm must be > 0, got {}", max_grad_norm);
  ThrowUnless(reward_scale > 0, "ppo.reward_scale must be > 0, got {}", reward_scale);
}

void RunConfig::Validate() const {
  ThrowUnless(total_env_steps >= 1, "run.total_env_steps must be >= 1, got {}", total_env_steps);
  ThrowUnless(log_interval_env_steps >= 1, "run.log_interval_env_steps must be >= 1, got {}",
              log_interval_env_steps);
  ThrowUnless(checkpoint_interval_env_steps >= 1,
              "run.checkpoint_interval_env_steps must be >= 1, got {}",
              checkpoint_interval_env_steps);
  ThrowUnless(metrics_window_env_steps >= 1, "run.metrics_window_env_steps must be >= 1, got {}",
              metrics_window_env_steps);
  ThrowUnless(torch_threads >= 1 && torch_threads <= 256,
              "run.torch_threads must be in [1, 256], got {}", torch_threads);
  ThrowUnless(env_threads >= 1 && env_threads <= 256, "run.env_threads must be in [1, 256], got {}",
              env_threads);
  ThrowUnless(learner_threads >= 0 && learner_threads <= 256,
              "run.learner_threads must be in [0, 256] (0 = all cores), got {}", learner_threads);
}

// ------------------------------------------------------------------ observation layout

ObsLayout ObsLayout::Of(const env::EnvSpec& spec) {
  ObsLayout l;
  int self_dim = 0;
  for (size_t f = 0; f < spec.obs.size(); ++f) {
    const auto& field = spec.obs[f];
    const int i = static_cast<int>(f);
    if (field.kind == env::FieldKind::kVector) {
      l.vector_fields.push_back(i);
      self_dim += static_cast<int>(field.size());
    } else if (field.kind == env::FieldKind::kSet) {
      int* slot = field.role == "teammates" ? &l.mates : field.role == "opponents" ? &l.foes : nullptr;
      ThrowUnless(slot != nullptr,
                  "env '{}': set '{}' has role '{}'; PPO embeds sets of role 'teammates' or "
                  "'opponents'",
                  spec.name, field.name, field.role);
      ThrowUnless(*slot < 0, "env '{}': two sets of role '{}'", spec.name, field.role);
      *slot = i;
      (field.role == "teammates" ? l.mate_mask : l.foe_mask) = spec.FieldIndex(field.mask);
    }
  }
  ThrowUnless(!l.vector_fields.empty(), "env '{}' has no vector field for the agent's own "
              "features", spec.name);
  l.dims.self_dim = self_dim;
  l.dims.max_mates = l.mates >= 0 ? spec.obs[l.mates].shape[0] : 0;
  l.dims.mate_dim = l.mates >= 0 ? spec.obs[l.mates].shape[1] : 1;
  l.dims.max_foes = l.foes >= 0 ? spec.obs[l.foes].shape[0] : 0;
  l.dims.foe_dim = l.foes >= 0 ? spec.obs[l.foes].shape[1] : 1;
  return l;
}

ObsTensors ObsTensors::Zeros(int64_t rows, const env::EnvSpec& spec) {
  ObsTensors o;
  for (const auto& f : spec.obs) o.fields.push_back(torch::zeros(Shape(rows, f)));
  return o;
}

nn::SetBatch ObsTensors::Batch(const ObsLayout& l) const {
  const int64_t rows = fields[l.vector_fields[0]].size(0);
  torch::Tensor self;
  if (l.vector_fields.size() == 1) {
    self = fields[l.vector_fields[0]];
  } else {
    std::vector<torch::Tensor> parts;
    for (int f : l.vector_fields) parts.push_back(fields[f].reshape({rows, -1}));
    self = torch::cat(parts, 1);
  }
  auto set = [&](int f) { return f >= 0 ? fields[f] : torch::zeros({rows, 0, 1}); };
  auto mask = [&](int f) { return f >= 0 ? fields[f] : torch::zeros({rows, 0}); };
  return {self, set(l.mates), mask(l.mate_mask), set(l.foes), mask(l.foe_mask)};
}

std::vector<std::span<float>> ObsTensors::Spans() const {
  std::vector<std::span<float>> out;
  for (const auto& t : fields) out.push_back(Span(t));
  return out;
}

// ------------------------------------------------------------------ trainer

Ppo::Ppo(PpoSetup setup) : setup_(std::move(setup)) {
  const auto& run = setup_.run;
  run.Validate();
  setup_.model.Validate();
  setup_.ppo.Validate();
  ThrowUnless(static_cast<bool>(setup_.make_batch), "Ppo: no env batch factory");
  TuneMalloc();
  torch::set_num_threads(run.torch_threads);
  SetBlasThreads(run.torch_threads);
  torch::manual_seed(run.seed);  // parameter init
  num_envs_ = setup_.ppo.num_envs;
  if (run.env_threads > 1) pool_ = std::make_unique<ThreadPool>(run.env_threads);
  batch_ = std::make_unique<env::BatchedEnv>(setup_.make_batch(run.seed, pool_.get()));
  ThrowUnless(batch_->num_envs() == num_envs_, "Ppo: the batch has {} envs, ppo.num_envs is {}",
              batch_->num_envs(), num_envs_);
  const env::EnvSpec& spec = batch_->spec();
  layout_ = ObsLayout::Of(spec);
  agents_ = spec.agents_per_env;
  rows_ = num_envs_ * agents_;
  if (layout_.foes < 0) {
    const std::string critic =
        setup_.model.critic_embedding == "same" ? setup_.model.embedding.kind
                                                : setup_.model.critic_embedding;
    ThrowUnless(setup_.model.embedding.kind == "concat" && critic == "concat",
                "env '{}' has no set fields: use model.embedding = \"concat\" and "
                "model.critic_embedding = \"same\" (an MLP on the flat observation); got '{}' "
                "and '{}'",
                spec.name, setup_.model.embedding.kind, setup_.model.critic_embedding);
  }
  central_ = setup_.ppo.centralized_critic && setup_.adapter.critic_extra_dim > 0;
  const int extra = central_ ? setup_.adapter.critic_extra_dim : 0;
  model_ = nn::ActorCritic(setup_.model, layout_.dims, spec.action.dim, extra);
  model_->set_critic_sets(setup_.adapter.critic_sets);
  optimizer_ = std::make_unique<torch::optim::Adam>(
      model_->parameters(),
      torch::optim::AdamOptions(setup_.ppo.learning_rate).eps(setup_.ppo.adam_eps));
  rng_.Seed(run.seed, 0x5050'0000ull);
  if (setup_.model.backend == "fused") {
    const int threads = run.learner_threads > 0 ? run.learner_threads : ThreadPool::DefaultThreads();
    fused_ = std::make_unique<FusedLearner>(
        nn::NetSpecOf(setup_.model, layout_.dims, spec.action.dim, extra), threads);
    // The same initial weights as the torch backend (torch's init under the same seed).
    nn::CopyFromTorch(*model_, &fused_->net());
  }

  obs_ = ObsTensors::Zeros(rows_, spec);
  final_obs_ = ObsTensors::Zeros(rows_, spec);
  reward_ = torch::zeros({rows_});
  terminated_.assign(num_envs_, 0);
  truncated_.assign(num_envs_, 0);

  const int64_t t = setup_.ppo.rollout_steps;
  const auto f = torch::TensorOptions().dtype(torch::kFloat32);
  for (const auto& field : spec.obs) {
    auto shape = Shape(rows_, field);
    shape.insert(shape.begin(), t);
    store_obs_.fields.push_back(HugePageZeros(shape));
  }
  if (extra > 0) store_extra_ = HugePageZeros({t, rows_, extra});
  store_action_ = torch::zeros({t, rows_, spec.action.dim}, f);
  store_logp_ = torch::zeros({t, rows_}, f);
  store_value_ = torch::zeros({t, rows_}, f);
  store_reward_ = torch::zeros({t, rows_}, f);
  store_done_ = torch::zeros({t, rows_}, f);
  last_value_ = torch::zeros({rows_}, f);

  batch_->Reset(Buffers());
}

env::BatchBuffers Ppo::Buffers() {
  env::BatchBuffers b;
  b.obs = obs_.Spans();
  b.reward = Span(reward_);
  b.terminated = terminated_;
  b.truncated = truncated_;
  b.final_obs = final_obs_.Spans();
  return b;
}

torch::Tensor Ppo::CriticInput(const nn::SetBatch& obs, int64_t envs) const {
  if (!central_) return {};
  return setup_.adapter.critic_input(obs, envs, agents_);
}

IterationStats Ppo::Iterate() {
  IterationStats stats;
  auto t0 = std::chrono::steady_clock::now();
  CollectRollout(&stats);
  stats.rollout_seconds = Seconds(t0);
  auto t1 = std::chrono::steady_clock::now();
  Update(&stats);
  stats.update_seconds = Seconds(t1);
  ++iteration_;
  return stats;
}

void Ppo::CollectRollout(IterationStats* stats) {
  torch::NoGradGuard no_grad;
  const auto& p = setup_.ppo;
  const int64_t steps = p.rollout_steps;
  const int64_t a_dim = spec().action.dim;
  const auto buffers = Buffers();
  // The sampling, log-probabilities and stores of a tick are loops over raw buffers: at
  // 160 rows each libtorch op cost more in dispatch than in arithmetic.
  const auto log_std_t = model_->log_std().contiguous();
  const float* log_std = log_std_t.data_ptr<float>();
  std::vector<float> sigma(a_dim), inv_sigma(a_dim);
  for (int64_t k = 0; k < a_dim; ++k) {
    sigma[k] = std::exp(log_std[k]);
    inv_sigma[k] = std::exp(-log_std[k]);
  }
  const float log_sqrt_2pi = static_cast<float>(0.5 * std::log(2.0 * std::numbers::pi));
  mean_.resize(rows_ * a_dim);
  std::vector<int64_t> trunc_rows;
  trunc_rows.reserve(rows_);

  for (int64_t t = 0; t < steps; ++t) {
    // Store s_t, act on it.
    for (size_t f = 0; f < obs_.fields.size(); ++f) {
      const auto src = Span(obs_.fields[f]);
      std::copy(src.begin(), src.end(), Span(store_obs_.fields[f][t]).begin());
    }
    const auto batch = obs_.Batch(layout_);
    const torch::Tensor extra = CriticInput(batch, num_envs_);
    if (central_) {
      const auto src = Span(extra);
      std::copy(src.begin(), src.end(), Span(store_extra_[t]).begin());
    }
    float* value = store_value_.data_ptr<float>() + t * rows_;
    if (fused_) {
      FusedForward(batch, extra, nullptr, rows_, mean_.data(), value);
    } else {
      const auto [mean, v] = model_->MeanAndValue(batch, extra);
      const auto m = Span(mean.contiguous()), vs = Span(v.contiguous());
      std::copy(m.begin(), m.end(), mean_.begin());
      std::copy(vs.begin(), vs.end(), value);
    }
    float* action = store_action_.data_ptr<float>() + t * rows_ * a_dim;
    float* logp = store_logp_.data_ptr<float>() + t * rows_;
    for (int64_t r = 0; r < rows_; ++r) {
      // a = μ + σ ε and log N(a | μ, σ²), as nn::ActorCritic::LogProb computes it.
      float lp = 0.f;
      for (int64_t k = 0; k < a_dim; ++k) {
        const int64_t i = r * a_dim + k;
        const float eps = static_cast<float>(rng_.Normal());
        action[i] = mean_[i] + eps * sigma[k];
        const float z = (action[i] - mean_[i]) * inv_sigma[k];
        lp += -0.5f * z * z - log_std[k] - log_sqrt_2pi;
      }
      logp[r] = lp;
    }

    batch_->Step({action, static_cast<size_t>(rows_ * a_dim)}, buffers);

    // Rewards (scaled), done flags, and the bootstrap of truncated episodes.
    auto r = store_reward_[t];
    {
      const float* rew = reward_.data_ptr<float>();
      float* out = r.data_ptr<float>();
      const float scale = static_cast<float>(p.reward_scale);
      for (int64_t i = 0; i < rows_; ++i) out[i] = rew[i] * scale;
    }
    float* done_row = store_done_.data_ptr<float>() + t * rows_;
    trunc_rows.clear();
    for (int64_t e = 0; e < num_envs_; ++e) {
      const bool done = terminated_[e] || truncated_[e];
      for (int64_t d = 0; d < agents_; ++d) done_row[e * agents_ + d] = done ? 1.f : 0.f;
      if (truncated_[e] && !terminated_[e] && p.bootstrap_truncated) {
        for (int64_t d = 0; d < agents_; ++d) trunc_rows.push_back(e * agents_ + d);
      }
    }
    if (!trunc_rows.empty()) {
      auto idx = torch::from_blob(trunc_rows.data(), {static_cast<int64_t>(trunc_rows.size())},
                                  torch::kInt64)
                     .clone();
      const auto fb = final_obs_.Batch(layout_).Index(idx);
      const torch::Tensor fextra =
          CriticInput(fb, static_cast<int64_t>(trunc_rows.size()) / agents_);
      torch::Tensor v;
      if (fused_) {
        v = torch::empty({idx.size(0)});
        FusedForward(fb, fextra, nullptr, idx.size(0), nullptr, v.data_ptr<float>());
      } else {
        v = model_->Value(fb, fextra);
      }
      r.index_add_(0, idx, v * p.gamma);
    }
    const int64_t now = env_steps_ + (t + 1) * num_envs_;
    for (auto& ep_stats : batch_->TakeFinishedEpisodes()) {
      finished_.emplace_back(now, ep_stats);
      ++episodes_;
    }
  }
  {
    const auto batch = obs_.Batch(layout_);
    const auto extra = CriticInput(batch, num_envs_);
    if (fused_) {
      FusedForward(batch, extra, nullptr, rows_, nullptr, last_value_.data_ptr<float>());
    } else {
      last_value_.copy_(model_->Value(batch, extra));
    }
  }
  stats->env_steps = steps * num_envs_;
  stats->agent_steps = steps * rows_;
  env_steps_ += stats->env_steps;
  agent_steps_ += stats->agent_steps;
}

void Ppo::Update(IterationStats* stats) {
  const auto& p = setup_.ppo;
  const int64_t steps = p.rollout_steps;
  const int64_t total = steps * rows_;

  // Advantages and value targets.
  auto adv = torch::empty({total});
  auto ret = torch::empty({total});
  ComputeGae(store_reward_.data_ptr<float>(), store_value_.data_ptr<float>(),
             store_done_.data_ptr<float>(), last_value_.data_ptr<float>(), steps, rows_, p.gamma,
             p.gae_lambda, adv.data_ptr<float>(), ret.data_ptr<float>());

  ObsTensors flat_fields;
  const auto& spec = batch_->spec();
  for (size_t f = 0; f < spec.obs.size(); ++f)
    flat_fields.fields.push_back(store_obs_.fields[f].view(Shape(total, spec.obs[f])));
  const nn::SetBatch flat = flat_fields.Batch(layout_);
  const auto extra_flat = central_ ? store_extra_.view({total, -1}) : torch::Tensor();
  const auto act_flat = store_action_.view({total, spec.action.dim});
  const auto logp_flat = store_logp_.view({total});
  const auto value_flat = store_value_.view({total});
  {
    // Explained variance of the rollout values (before the update).
    const double var_ret = ret.var().item<double>();
    stats->explained_variance =
        var_ret > 0 ? 1.0 - (ret - value_flat).var().item<double>() / var_ret : 0.0;
  }

  // Linear step-size decay to 10% over the run.
  double lr = p.learning_rate;
  if (p.lr_decay) lr = p.learning_rate * (1.0 - 0.9 * LrProgress(env_steps_));
  for (auto& group : optimizer_->param_groups()) {
    static_cast<torch::optim::AdamOptions&>(group.options()).lr(lr);
  }
  stats->learning_rate = lr;

  // One minibatch step of the active backend on rows idx[0..n) of the flat rollout.
  FusedRollout fused_rollout;
  FusedLearner::Options fused_options;
  if (fused_) {
    fused_rollout = FusedRolloutOf(flat, extra_flat, adv, ret, act_flat, logp_flat, value_flat);
    fused_options.loss = {p.clip, p.value_clip, p.value_coef, p.entropy_coef};
    fused_options.normalize_advantages = p.normalize_advantages;
    fused_options.learning_rate = lr;
    fused_options.adam_eps = p.adam_eps;
    fused_options.max_grad_norm = p.max_grad_norm;
  }
  const PpoLossOptions loss_options{p.clip, p.value_clip, p.value_coef, p.entropy_coef};
  auto step = [&](int64_t* rows, int64_t n) -> FusedLearner::Stats {
    if (fused_) return fused_->Step(fused_rollout.view, rows, n, fused_options);
    auto idx = torch::from_blob(rows, {n}, torch::kInt64).clone();
    const auto mb = flat.Index(idx);
    const auto mb_extra = central_ ? extra_flat.index_select(0, idx) : torch::Tensor();
    auto mb_adv = adv.index_select(0, idx);
    if (p.normalize_advantages) mb_adv = NormalizeAdvantages(mb_adv);
    auto [mean, value] = model_->MeanAndValue(mb, mb_extra);
    const auto new_logp = model_->LogProb(mean, act_flat.index_select(0, idx));
    const auto loss =
        PpoLossTerms(new_logp, logp_flat.index_select(0, idx), mb_adv, value,
                     value_flat.index_select(0, idx), ret.index_select(0, idx),
                     model_->Entropy(), loss_options);
    optimizer_->zero_grad();
    loss.total.backward();
    torch::nn::utils::clip_grad_norm_(model_->parameters(), p.max_grad_norm);
    optimizer_->step();
    return {loss.policy.item<double>(), loss.value.item<double>(), loss.entropy.item<double>(),
            loss.approx_kl, loss.clip_fraction};
  };

  const int64_t num_mb = std::max<int64_t>(1, (total + p.minibatch_size / 2) / p.minibatch_size);
  std::vector<int64_t> perm(total);
  double sum_pl = 0, sum_vl = 0, sum_ent = 0, sum_kl = 0, sum_cf = 0;
  int64_t count = 0;
  for (int epoch = 0; epoch < p.epochs; ++epoch) {
    for (int64_t i = 0; i < total; ++i) perm[i] = i;
    for (int64_t i = total - 1; i > 0; --i) {
      const int64_t j = static_cast<int64_t>(rng_.UniformInt(static_cast<uint64_t>(i + 1)));
      std::swap(perm[i], perm[j]);
    }
    for (int64_t m = 0; m < num_mb; ++m) {
      const int64_t begin = m * total / num_mb, end = (m + 1) * total / num_mb;
      const auto st = step(perm.data() + begin, end - begin);
      sum_pl += st.policy;
      sum_vl += st.value;
      sum_ent += st.entropy;
      sum_kl += st.approx_kl;
      sum_cf += st.clip_fraction;
      ++count;
    }
  }
  stats->policy_loss = sum_pl / count;
  stats->value_loss = sum_vl / count;
  stats->entropy = sum_ent / count;
  stats->approx_kl = sum_kl / count;
  stats->clip_fraction = sum_cf / count;
  if (fused_) {
    // The libtorch mirror: parameters (model(), checksums, eval) and Adam's state
    // (checkpoints).
    nn::CopyToTorch(fused_->net(), model_.get());
    nn::AdamToTorch(fused_->adam(), fused_->net(), *model_, optimizer_.get());
  }
}

namespace {

nn::SetBatch Contiguous(const nn::SetBatch& b) {
  return {b.self.contiguous(), b.mates.contiguous(), b.mate_mask.contiguous(),
          b.foes.contiguous(), b.foe_mask.contiguous()};
}

}  // namespace

void Ppo::FusedForward(const nn::SetBatch& batch, const torch::Tensor& extra,
                       const int64_t* idx, int64_t n, float* mu, float* value) {
  const nn::SetBatch actor = Contiguous(batch);
  const nn::SetBatch view = Contiguous(model_->CriticView(batch, extra));
  fused_->Forward({nn::SetInputOf(actor), nn::SetInputOf(view)}, idx, n, mu, value);
}

Ppo::FusedRollout Ppo::FusedRolloutOf(const nn::SetBatch& flat, const torch::Tensor& extra_flat,
                                      const torch::Tensor& adv, const torch::Tensor& ret,
                                      const torch::Tensor& act, const torch::Tensor& logp,
                                      const torch::Tensor& value) {
  FusedRollout r;
  r.actor = Contiguous(flat);
  // The critic's view of the whole rollout, once (it does not depend on the parameters).
  r.critic = Contiguous(model_->CriticView(flat, extra_flat));
  // Sets the critic view computed anew go to huge-page storage too (see HugePageZeros).
  auto persistent = [](const torch::Tensor& fresh, torch::Tensor* store) {
    if (fresh.numel() == 0) return fresh;
    if (!store->defined() || store->sizes() != fresh.sizes()) *store = HugePageZeros(fresh.sizes().vec());
    store->copy_(fresh);
    return *store;
  };
  if (r.critic.mates.data_ptr() != r.actor.mates.data_ptr())
    r.critic.mates = persistent(r.critic.mates, &critic_mates_);
  if (r.critic.foes.data_ptr() != r.actor.foes.data_ptr())
    r.critic.foes = persistent(r.critic.foes, &critic_foes_);
  r.tensors = {act.contiguous(), logp.contiguous(), value.contiguous(), ret.contiguous(),
               adv.contiguous()};
  r.view.in = {nn::SetInputOf(r.actor), nn::SetInputOf(r.critic)};
  r.view.action = r.tensors[0].data_ptr<float>();
  r.view.old_logp = r.tensors[1].data_ptr<float>();
  r.view.old_value = r.tensors[2].data_ptr<float>();
  r.view.returns = r.tensors[3].data_ptr<float>();
  r.view.advantages = r.tensors[4].data_ptr<float>();
  return r;
}

std::vector<std::pair<int64_t, env::EpisodeStats>> Ppo::TakeFinishedEpisodes() {
  auto out = std::move(finished_);
  finished_.clear();
  return out;
}

double Ppo::LrProgress(int64_t env_steps) const {
  // From a fresh start (anchor 0, 0) this is exactly min(1, t / T).
  const double t = static_cast<double>(env_steps), ta = static_cast<double>(lr_anchor_steps_);
  const double total = static_cast<double>(setup_.run.total_env_steps);
  if (total <= ta) return 1.0;
  return std::min(1.0, lr_anchor_progress_ + (1.0 - lr_anchor_progress_) * (t - ta) / (total - ta));
}

std::vector<std::string> Ppo::MetricColumns() const {
  return {"policy_loss", "value_loss",         "entropy",      "approx_kl",
          "clip_fraction", "explained_variance", "learning_rate"};
}

rl::IterationInfo Ppo::Iterate(io::MetricsRow* row) {
  const IterationStats st = Iterate();
  row->Set("policy_loss", st.policy_loss);
  row->Set("value_loss", st.value_loss);
  row->Set("entropy", st.entropy);
  row->Set("approx_kl", st.approx_kl);
  row->Set("clip_fraction", st.clip_fraction);
  row->Set("explained_variance", st.explained_variance);
  row->Set("learning_rate", st.learning_rate);
  return {st.env_steps, st.agent_steps, st.rollout_seconds, st.update_seconds};
}

void Ppo::SaveTo(io::Checkpoint* checkpoint) const { checkpoint->Set("ppo", CheckpointBytes()); }

const std::string& PpoSection(const io::Checkpoint& c, const std::string& what) {
  if (const std::string* legacy = c.Find("legacy")) return *legacy;
  return c.Get("ppo", what);
}

void Ppo::LoadFrom(const io::Checkpoint& checkpoint, const std::string& what) {
  try {
    LoadCheckpointBytes(PpoSection(checkpoint, what));
  } catch (const Error& e) {
    throw Error(fmt::format("{}: {}", what, e.what()));
  }
}

double Ppo::ParameterChecksum() const {
  torch::NoGradGuard no_grad;
  double sum = 0;
  int64_t k = 1;
  for (const auto& param : model_->parameters()) {
    sum += (param.to(torch::kFloat64).flatten() *
            torch::arange(1, param.numel() + 1, torch::kFloat64).mul_(1e-3 * double(k++)).sin())
               .sum()
               .item<double>();
  }
  return sum;
}

// ------------------------------------------------------------------ checkpoints

namespace {

void WriteInt(torch::serialize::OutputArchive& ar, const std::string& key, int64_t v) {
  ar.write(key, c10::IValue(v));
}
int64_t ReadInt(torch::serialize::InputArchive& ar, const std::string& key) {
  c10::IValue v;
  ThrowUnless(ar.try_read(key, v) && v.isInt(), "checkpoint lacks '{}'", key);
  return v.toInt();
}
std::string ReadString(torch::serialize::InputArchive& ar, const std::string& key) {
  c10::IValue v;
  ThrowUnless(ar.try_read(key, v) && v.isString(), "checkpoint lacks '{}'", key);
  return v.toStringRef();
}

void LoadArchive(torch::serialize::InputArchive* ar, const std::string& bytes,
                 const std::string& what) {
  try {
    std::istringstream is(bytes);
    ar->load_from(is);
  } catch (const c10::Error& e) {
    throw Error(fmt::format("{} is not a counterswarm PPO checkpoint (torch: {})", what,
                            std::string(e.what_without_backtrace()).substr(0, 200)));
  }
}

CheckpointInfo ReadInfo(torch::serialize::InputArchive& ar, const std::string& what) {
  c10::IValue format;
  ThrowUnless(ar.try_read("format_version", format) && format.isInt(),
              "{} is not a counterswarm PPO checkpoint (no format_version)", what);
  ThrowUnless(format.toInt() == kCheckpointFormat,
              "{} has checkpoint format {}, this build reads format {}", what, format.toInt(),
              kCheckpointFormat);
  CheckpointInfo info;
  info.embedding = ReadString(ar, "embedding");
  info.config_toml = ReadString(ar, "config_toml");
  info.env_steps = ReadInt(ar, "env_steps");
  info.agent_steps = ReadInt(ar, "agent_steps");
  info.iteration = ReadInt(ar, "iteration");
  info.episodes = ReadInt(ar, "episodes");
  return info;
}

}  // namespace

std::string ArchitectureOf(const nn::ModelConfig& m, bool centralized) {
  const auto& e = m.embedding;
  // The critic's effective kind, named only when it differs from the actor's ("same" and
  // the actor's own kind build the same network).
  const std::string critic = m.critic_embedding == "same" ? e.kind : m.critic_embedding;
  return fmt::format("hidden={} hidden_layers={} set_dim={} phi_layers={} activation={} "
                     "share_embedding={} centralized_critic={}{}{}",
                     e.hidden, e.hidden_layers, e.set_dim, e.phi_layers, e.activation,
                     m.share_embedding, centralized, m.bound_mean ? " bound_mean" : "",
                     critic == e.kind ? "" : " critic_embedding=" + critic);
}

std::string Ppo::CheckpointBytes() const {
  torch::serialize::OutputArchive ar;
  WriteInt(ar, "format_version", kCheckpointFormat);
  ar.write("embedding", c10::IValue(model_->embedding_kind()));
  ar.write("config_toml", c10::IValue(setup_.config_toml));
  ar.write("architecture", c10::IValue(ArchitectureOf(setup_.model, central_)));
  WriteInt(ar, "env_steps", env_steps_);
  WriteInt(ar, "agent_steps", agent_steps_);
  WriteInt(ar, "iteration", iteration_);
  WriteInt(ar, "episodes", episodes_);
  WriteInt(ar, "lr_anchor_steps", lr_anchor_steps_);
  ar.write("lr_anchor_progress", c10::IValue(lr_anchor_progress_));
  WriteInt(ar, "lr_total_env_steps", setup_.run.total_env_steps);
  WriteInt(ar, "max_mates", layout_.dims.max_mates);
  WriteInt(ar, "max_foes", layout_.dims.max_foes);
  torch::serialize::OutputArchive model_ar, opt_ar;
  model_->save(model_ar);
  optimizer_->save(opt_ar);
  ar.write("model", model_ar);
  ar.write("optimizer", opt_ar);
  std::ostringstream os;
  ar.save_to(os);
  return os.str();
}

void Ppo::LoadCheckpointBytes(const std::string& bytes) {
  torch::serialize::InputArchive ar;
  LoadArchive(&ar, bytes, "checkpoint");
  const CheckpointInfo info = ReadInfo(ar, "checkpoint");
  ThrowUnless(info.embedding == model_->embedding_kind(),
              "the checkpoint holds a '{}' embedding but '{}' was requested; resume with "
              "--embedding {} or start a new run directory",
              info.embedding, model_->embedding_kind(), info.embedding);
  const std::string arch = ReadString(ar, "architecture");
  const std::string want = ArchitectureOf(setup_.model, central_);
  ThrowUnless(arch == want, "the checkpoint's network ({}) differs from the requested one ({})",
              arch, want);
  if (info.embedding == "concat") {
    const int64_t mates = ReadInt(ar, "max_mates"), foes = ReadInt(ar, "max_foes");
    ThrowUnless(mates == layout_.dims.max_mates && foes == layout_.dims.max_foes,
                "the checkpoint's concat policy was trained with {} teammate and {} attacker "
                "slots; this env has {} and {} (concatenation cannot change swarm size)",
                mates, foes, layout_.dims.max_mates, layout_.dims.max_foes);
  }
  torch::serialize::InputArchive model_ar, opt_ar;
  ar.read("model", model_ar);
  ar.read("optimizer", opt_ar);
  model_->load(model_ar);
  optimizer_->load(opt_ar);
  if (fused_) {
    nn::CopyFromTorch(*model_, &fused_->net());
    nn::AdamFromTorch(*model_, *optimizer_, fused_->net(), &fused_->adam());
  }
  env_steps_ = info.env_steps;
  agent_steps_ = info.agent_steps;
  iteration_ = info.iteration;
  episodes_ = info.episodes;
  // The step-size schedule continues from the rate at the checkpoint (see the header).
  // Checkpoints from before the anchor keys decayed over their config's total from 0.
  c10::IValue v;
  const int64_t anchor_steps = ar.try_read("lr_anchor_steps", v) && v.isInt() ? v.toInt() : 0;
  const double anchor_progress =
      ar.try_read("lr_anchor_progress", v) && v.isDouble() ? v.toDouble() : 0.0;
  int64_t old_total = 0;
  if (ar.try_read("lr_total_env_steps", v) && v.isInt()) {
    old_total = v.toInt();
  } else {
    const toml::table t = config::ParseToml(info.config_toml, "checkpoint config");
    old_total = t["run"]["total_env_steps"].value_or(RunConfig{}.total_env_steps);
  }
  const double ta = static_cast<double>(anchor_steps), t = static_cast<double>(env_steps_);
  lr_anchor_progress_ =
      old_total <= anchor_steps
          ? 1.0
          : std::min(1.0, anchor_progress + (1.0 - anchor_progress) * (t - ta) /
                                                (static_cast<double>(old_total) - ta));
  lr_anchor_steps_ = env_steps_;
  // Continue with fresh, iteration-dependent streams (the envs restart their episodes):
  // a resumed run is a faithful continuation, not a bit-identical replay.
  rng_.Seed(setup_.run.seed, 0x5050'0000ull + static_cast<uint64_t>(iteration_));
  batch_ = std::make_unique<env::BatchedEnv>(setup_.make_batch(
      HashCombine(setup_.run.seed, static_cast<uint64_t>(iteration_)), pool_.get()));
  batch_->Reset(Buffers());
}

CheckpointInfo ReadCheckpointInfo(const std::filesystem::path& path) {
  const io::Checkpoint ckpt = io::ReadCheckpoint(path, "ppo");
  torch::serialize::InputArchive ar;
  LoadArchive(&ar, PpoSection(ckpt, path.string()), path.string());
  return ReadInfo(ar, path.string());
}

nn::ActorCritic LoadModel(const std::string& archive, const nn::ModelConfig& model_config,
                          const nn::SetDims& dims, int action_dim, int critic_extra_dim,
                          const nn::ActorCriticImpl::CriticSetsFn& critic_sets,
                          const std::string& what) {
  torch::serialize::InputArchive ar;
  LoadArchive(&ar, archive, what);
  ReadInfo(ar, what);
  nn::ActorCritic model(model_config, dims, action_dim, critic_extra_dim);
  model->set_critic_sets(critic_sets);
  try {
    torch::serialize::InputArchive model_ar;
    ar.read("model", model_ar);
    model->load(model_ar);
  } catch (const c10::Error& e) {
    throw Error(fmt::format("{}: the stored parameters do not match the network its config "
                            "describes (torch: {})",
                            what, e.what_without_backtrace()));
  }
  model->eval();
  return model;
}

// ------------------------------------------------------------------ one training run

rl::TrainerOptions PpoTrainerOptions(const RunConfig& run, std::string label,
                                     std::vector<std::string> episode_stats, bool show_progress) {
  rl::TrainerOptions o;
  o.label = std::move(label);
  o.checkpoint_kind = "ppo";
  o.total_env_steps = run.total_env_steps;
  o.log_interval_env_steps = run.log_interval_env_steps;
  o.checkpoint_interval_env_steps = run.checkpoint_interval_env_steps;
  o.metrics_window_env_steps = run.metrics_window_env_steps;
  o.episode_stats = std::move(episode_stats);
  o.show_progress = show_progress;
  return o;
}

TrainSummary TrainPpoRun(Ppo& ppo, const rl::TrainerOptions& options, const RunConfig& run,
                         const std::string& config_toml, const nlohmann::json& meta,
                         const std::filesystem::path& out, bool resume,
                         const std::string& command_line) {
  rl::TrainerState resumed;
  if (resume) resumed = rl::ResumeTrainer(ppo, options, out);
  io::RunDir dir(out, config_toml, command_line);
  nlohmann::json m = meta;
  m["seed"] = run.seed;
  m["torch_threads"] = run.torch_threads;
  // What ran the networks and on how many threads (the numbers a speed claim depends on).
  m["backend"] = ppo.fused_learner() != nullptr ? "fused" : "torch";
  m["learner_threads"] = ppo.fused_learner() != nullptr ? ppo.fused_learner()->threads() : 0;
  m["env_threads"] = run.env_threads;
  m["resumed_from_env_steps"] = ppo.env_steps();
  dir.UpdateMeta(m);
  const TrainSummary summary = rl::RunTrainer(ppo, options, out, resume ? &resumed : nullptr);
  dir.Finish({{"env_steps", summary.env_steps},
              {"wall_seconds", summary.wall_seconds},
              {"final_team_reward", summary.final_team_reward},
              {"final_win_rate", summary.final_win_rate}});
  return summary;
}

}  // namespace counterswarm::rl::ppo
