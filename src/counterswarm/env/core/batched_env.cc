#include "counterswarm/env/core/batched_env.h"

#include <algorithm>
#include <cstring>

#include "counterswarm/common/check.h"

namespace counterswarm::env {

BatchedEnv::BatchedEnv(std::vector<std::unique_ptr<Env>> envs, uint64_t seed, ThreadPool* pool)
    : envs_(std::move(envs)), pool_(pool) {
  ThrowUnless(!envs_.empty(), "BatchedEnv: num_envs must be >= 1, got 0");
  for (const auto& e : envs_) {
    ThrowUnless(e != nullptr, "BatchedEnv: null env");
    ThrowUnless(e->spec().SameLayout(envs_[0]->spec()),
                "BatchedEnv: every env must have the same observation/action layout");
  }
  envs_[0]->spec().Validate();
  const int n = num_envs();
  rngs_.reserve(n);
  for (int e = 0; e < n; ++e) rngs_.emplace_back(seed, static_cast<uint64_t>(e));
  pending_.assign(n, EpisodeStats{});
  has_pending_.assign(n, 0);
  finished_.reserve(4 * static_cast<size_t>(n));
}

void BatchedEnv::Reset(const BatchBuffers& out) {
  CheckBuffers(spec(), num_envs(), out);
  const int64_t A = spec().agents_per_env;
  auto work = [this, &out, A](int64_t begin, int64_t end) {
    for (int64_t e = begin; e < end; ++e) {
      envs_[e]->Reset(rngs_[e]);
      envs_[e]->WriteObservation(BatchBuffers::EnvView(out.obs, spec(), static_cast<int>(e)));
      std::fill(out.reward.begin() + e * A, out.reward.begin() + (e + 1) * A, 0.f);
      out.terminated[e] = 0;
      out.truncated[e] = 0;
      has_pending_[e] = 0;
    }
  };
  if (pool_) {
    pool_->ParallelFor(num_envs(), work);
  } else {
    work(0, num_envs());
  }
}

void BatchedEnv::Step(std::span<const float> actions, const BatchBuffers& out) {
  CheckBuffers(spec(), num_envs(), out);
  const int64_t want = num_rows() * spec().action.dim;
  ThrowUnless(static_cast<int64_t>(actions.size()) == want,
              "BatchedEnv::Step: {} actions given, expected {} ({} envs x {} agents x {})",
              actions.size(), want, num_envs(), spec().agents_per_env, spec().action.dim);
  // One pointer captured: std::function keeps it inline (no heap allocation per Step).
  struct Ctx {
    BatchedEnv* self;
    std::span<const float> actions;
    const BatchBuffers* out;
  } ctx{this, actions, &out};
  auto work = [c = &ctx](int64_t begin, int64_t end) {
    for (int64_t e = begin; e < end; ++e) c->self->StepEnv(static_cast<int>(e), c->actions, *c->out);
  };
  if (pool_) {
    pool_->ParallelFor(num_envs(), work);
  } else {
    work(0, num_envs());
  }
  for (int e = 0; e < num_envs(); ++e) {
    if (has_pending_[e]) {
      finished_.push_back(pending_[e]);
      has_pending_[e] = 0;
    }
  }
}

void BatchedEnv::StepEnv(int e, std::span<const float> actions, const BatchBuffers& out) {
  const EnvSpec& s = spec();
  const size_t A = s.agents_per_env, a_dim = s.action.dim;
  Env& env = *envs_[e];
  const StepOutcome r = env.Step(actions.subspan(e * A * a_dim, A * a_dim));
  std::memcpy(out.reward.data() + e * A, env.rewards().data(), sizeof(float) * A);
  out.terminated[e] = r.terminated ? 1 : 0;
  out.truncated[e] = r.truncated ? 1 : 0;
  if (r.terminated || r.truncated) {
    if (!out.final_obs.empty()) env.WriteObservation(BatchBuffers::EnvView(out.final_obs, s, e));
    pending_[e] = env.Episode();
    pending_[e].env = e;
    has_pending_[e] = 1;
    env.Reset(rngs_[e]);
  }
  env.WriteObservation(BatchBuffers::EnvView(out.obs, s, e));
}

std::vector<EpisodeStats> BatchedEnv::TakeFinishedEpisodes() {
  std::vector<EpisodeStats> out;
  out.swap(finished_);
  finished_.reserve(4 * envs_.size());
  return out;
}

int64_t BatchedEnv::sanitized_actions() const {
  int64_t n = 0;
  for (const auto& e : envs_) n += e->sanitized_actions();
  return n;
}

uint64_t BatchedEnv::StateHash() const {
  uint64_t h = 0;
  for (const auto& e : envs_) h = HashCombine(h, e->StateHash());
  return h;
}

}  // namespace counterswarm::env
