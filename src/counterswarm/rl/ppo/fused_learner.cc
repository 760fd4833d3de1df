#include "counterswarm/rl/ppo/fused_learner.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <numbers>
#include <numeric>

#include "counterswarm/common/check.h"

namespace counterswarm::rl::ppo {

FusedLearner::FusedLearner(const fused::NetSpec& spec, int threads)
    : net_(spec), adam_(net_.num_params()) {
  ThrowUnless(threads >= 1, "FusedLearner: threads must be >= 1, got {}", threads);
  if (threads > 1) pool_ = std::make_unique<ThreadPool>(threads);
  workers_.resize(threads);
  const size_t a = spec.action_dim;
  for (auto& w : workers_) {
    w.mu.resize(kChunk * a);
    w.dmu.resize(kChunk * a);
    w.value.resize(kChunk);
    w.dvalue.resize(kChunk);
    w.rows.resize(kChunk);
  }
  grad_.resize(net_.num_params());
}

void FusedLearner::Forward(const fused::AcInput& in, const int64_t* idx, int64_t n,
                           float* mu, float* value) {
  if (!idx) {
    if (static_cast<int64_t>(iota_.size()) < n) {
      iota_.resize(n);
      std::iota(iota_.begin(), iota_.end(), int64_t{0});
    }
    idx = iota_.data();
  }
  const int64_t a = net_.spec().action_dim;
  const int64_t parts = static_cast<int64_t>(workers_.size());
  auto run = [&](int64_t t) {
    // Worker t takes rows [t·n/parts, (t+1)·n/parts) in chunks (bounded scratch).
    const int64_t begin = t * n / parts, end = (t + 1) * n / parts;
    for (int64_t b = begin; b < end; b += kChunk) {
      const int64_t m = std::min(kChunk, end - b);
      net_.Forward(workers_[t].ctx, in, idx + b, m, mu ? mu + b * a : nullptr,
                   value ? value + b : nullptr);
    }
  };
  // A rollout tick at 10 v 10 is 160 rows, about 0.5 ms of work: waking the other thread
  // (tens of µs) pays from a few dozen rows per thread on.
  if (pool_ && n >= parts * kMinForwardRowsPerThread) {
    pool_->ParallelFor(parts, [&](int64_t b, int64_t e) {
      for (int64_t t = b; t < e; ++t) run(t);
    });
  } else {
    for (int64_t b = 0; b < n; b += kChunk) {
      const int64_t m = std::min(kChunk, n - b);
      net_.Forward(workers_[0].ctx, in, idx + b, m, mu ? mu + b * a : nullptr,
                   value ? value + b : nullptr);
    }
  }
}

void FusedLearner::RunChunk(Worker& w, const Rollout& r, const int64_t* idx, int64_t n,
                            int64_t chunk, const Options& o) {
  const int64_t begin = chunk * kChunk, m = std::min(kChunk, n - begin);
  const int a_dim = net_.spec().action_dim;
  const int64_t* rows = idx + begin;
  net_.Forward(w.ctx, r.in, rows, m, w.mu.data(), w.value.data());

  const float* log_std = net_.params() + net_.log_std_offset();
  float* g = chunk_grads_.data() + chunk * net_.num_params();
  std::fill_n(g, net_.num_params(), 0.f);
  float* g_log_std = g + net_.log_std_offset();
  const double log_sqrt_2pi = 0.5 * std::log(2.0 * std::numbers::pi);
  const float inv_n = 1.0f / static_cast<float>(n);
  const float lo = static_cast<float>(1.0 - o.loss.clip);
  const float hi = static_cast<float>(1.0 + o.loss.clip);
  const float vclip = static_cast<float>(o.loss.value_clip);
  const float vcoef = static_cast<float>(o.loss.value_coef);
  ChunkSums sums;
  float z[64];
  for (int64_t i = 0; i < m; ++i) {
    const int64_t row = rows[i];
    const float* mu = w.mu.data() + i * a_dim;
    const float* act = r.action + row * a_dim;
    // log N(a | μ, σ²), as nn::ActorCritic::LogProb computes it.
    float logp = 0.f;
    for (int k = 0; k < a_dim; ++k) {
      z[k] = (act[k] - mu[k]) * std::exp(-log_std[k]);
      logp += -0.5f * z[k] * z[k] - log_std[k] - static_cast<float>(log_sqrt_2pi);
    }
    const float adv = adv_[begin + i];
    const float log_ratio = logp - r.old_logp[row];
    const float ratio = std::exp(log_ratio);
    const float s1 = ratio * adv, s2 = std::clamp(ratio, lo, hi) * adv;
    sums.policy += -std::min(s1, s2);
    sums.kl += (ratio - 1.0) - log_ratio;
    sums.clipped += std::fabs(ratio - 1.0f) > static_cast<float>(o.loss.clip) ? 1 : 0;
    // ∂(−min(s1, s2))/∂ratio with libtorch's tie rule (half the gradient to each side).
    const bool inside = ratio >= lo && ratio <= hi;
    const float w1 = s1 < s2 ? 1.f : s1 == s2 ? 0.5f : 0.f;
    const float d_ratio = -inv_n * adv * (w1 + (1.f - w1) * (inside ? 1.f : 0.f));
    const float d_logp = d_ratio * ratio;
    for (int k = 0; k < a_dim; ++k) {
      w.dmu[i * a_dim + k] = d_logp * z[k] * std::exp(-log_std[k]);
      g_log_std[k] += d_logp * (z[k] * z[k] - 1.f);
    }
    // Value loss ½(V − R)², or the clipped variant's max.
    const float v = w.value[i], ret = r.returns[row];
    float dv;
    if (vclip > 0) {
      const float vold = r.old_value[row];
      const float vc = vold + std::clamp(v - vold, -vclip, vclip);
      const float l1 = (v - ret) * (v - ret), l2 = (vc - ret) * (vc - ret);
      sums.value += 0.5 * std::max(l1, l2);
      const float u1 = l1 > l2 ? 1.f : l1 == l2 ? 0.5f : 0.f;
      const bool in_clip = v - vold >= -vclip && v - vold <= vclip;
      dv = u1 * 2.f * (v - ret) + (1.f - u1) * (in_clip ? 2.f * (vc - ret) : 0.f);
      dv *= 0.5f;
    } else {
      sums.value += 0.5 * (v - ret) * (v - ret);
      dv = v - ret;
    }
    w.dvalue[i] = vcoef * dv * inv_n;
  }
  sums.flops = 3.0 * net_.Flops(w.ctx);
  chunk_sums_[chunk] = sums;
  net_.Backward(w.ctx, w.dmu.data(), w.dvalue.data(), g);
}

void FusedLearner::SortRows(const int64_t* idx, int64_t n) {
  // A minibatch of a shuffled rollout holds each row once: marking the rows in a bitmap and
  // reading it back sorts them in O(n + rows / 64), where std::sort of 4096 rows was ~2 % of
  // an update, all of it on the caller while the other threads wait. Negative or repeated
  // rows fall back to std::sort.
  sorted_.resize(n);
  int64_t max_row = 0;
  bool negative = false;
  for (int64_t i = 0; i < n; ++i) {
    max_row = std::max(max_row, idx[i]);
    negative |= idx[i] < 0;
  }
  const size_t words = static_cast<size_t>(max_row / 64 + 1);
  bool repeated = negative;
  if (!negative) {
    row_bits_.assign(words, 0);
    for (int64_t i = 0; i < n && !repeated; ++i) {
      const uint64_t bit = uint64_t{1} << (idx[i] & 63);
      uint64_t& word = row_bits_[idx[i] >> 6];
      repeated = (word & bit) != 0;
      word |= bit;
    }
  }
  if (repeated) {
    std::copy_n(idx, n, sorted_.begin());
    std::sort(sorted_.begin(), sorted_.end());
    return;
  }
  int64_t k = 0;
  for (size_t w = 0; w < words; ++w) {
    for (uint64_t bits = row_bits_[w]; bits != 0; bits &= bits - 1) {
      sorted_[k++] = static_cast<int64_t>(w * 64 + std::countr_zero(bits));
    }
  }
}

FusedLearner::Stats FusedLearner::Step(const Rollout& r, const int64_t* idx, int64_t n,
                                       const Options& o) {
  ThrowUnless(n >= 1, "FusedLearner::Step: empty minibatch");
  // The same minibatch, visited in storage order: the gathers then walk the rollout
  // forwards instead of jumping around it (the loss is a mean over the set, so only the
  // float rounding of the sums depends on the order).
  SortRows(idx, n);
  idx = sorted_.data();
  ThrowUnless(net_.spec().action_dim <= 64, "fused PPO: at most 64 action dimensions");
  const size_t p = net_.num_params();
  const int64_t chunks = (n + kChunk - 1) / kChunk;
  if (chunk_grads_.size() < chunks * p) chunk_grads_.resize(chunks * p);
  if (static_cast<int64_t>(chunk_sums_.size()) < chunks) chunk_sums_.resize(chunks);
  if (static_cast<int64_t>(adv_.size()) < n) adv_.resize(n);
  // Advantages of the minibatch, normalised as NormalizeAdvantages does (unbiased std).
  for (int64_t i = 0; i < n; ++i) adv_[i] = r.advantages[idx[i]];
  if (o.normalize_advantages && n >= 2) {
    double mean = 0;
    for (int64_t i = 0; i < n; ++i) mean += adv_[i];
    mean /= static_cast<double>(n);
    double var = 0;
    for (int64_t i = 0; i < n; ++i) var += (adv_[i] - mean) * (adv_[i] - mean);
    const double sd = std::sqrt(var / static_cast<double>(n - 1));
    for (int64_t i = 0; i < n; ++i) adv_[i] = static_cast<float>((adv_[i] - mean) / (sd + 1e-8));
  }

  const int64_t parts = static_cast<int64_t>(workers_.size());
  auto run = [&](int64_t t) {
    for (int64_t c = t; c < chunks; c += parts) RunChunk(workers_[t], r, idx, n, c, o);
  };
  if (pool_ && chunks > 1) {
    pool_->ParallelFor(parts, [&](int64_t b, int64_t e) {
      for (int64_t t = b; t < e; ++t) run(t);
    });
  } else {
    for (int64_t c = 0; c < chunks; ++c) RunChunk(workers_[0], r, idx, n, c, o);
  }

  // Sum the chunks in order (the same sum for any thread count).
  std::copy_n(chunk_grads_.data(), p, grad_.data());
  for (int64_t c = 1; c < chunks; ++c) {
    const float* g = chunk_grads_.data() + c * p;
    for (size_t j = 0; j < p; ++j) grad_[j] += g[j];
  }
  const int a_dim = net_.spec().action_dim;
  const float* log_std = net_.params() + net_.log_std_offset();
  const double entropy_c = 0.5 + 0.5 * std::log(2.0 * std::numbers::pi);
  Stats st;
  for (int k = 0; k < a_dim; ++k) {
    st.entropy += log_std[k] + entropy_c;
    grad_[net_.log_std_offset() + k] -= static_cast<float>(o.loss.entropy_coef);
  }
  for (int64_t c = 0; c < chunks; ++c) {
    st.policy += chunk_sums_[c].policy;
    st.value += chunk_sums_[c].value;
    st.approx_kl += chunk_sums_[c].kl;
    st.clip_fraction += chunk_sums_[c].clipped;
    update_flops_ += chunk_sums_[c].flops;
  }
  st.policy /= static_cast<double>(n);
  st.value /= static_cast<double>(n);
  st.approx_kl /= static_cast<double>(n);
  st.clip_fraction /= static_cast<double>(n);
  last_gradient_ = grad_;
  fused::ClipGradNorm(grad_.data(), p, o.max_grad_norm);
  adam_.Step(net_.params(), grad_.data(), o.learning_rate, o.adam_eps);
  net_.RefreshCopies();
  return st;
}

}  // namespace counterswarm::rl::ppo
