#include "counterswarm/env/perimeter/perimeter_batch.h"

#include <algorithm>
#include <cstring>

namespace counterswarm::env::perimeter {

PerimeterBatch::PerimeterBatch(const PerimeterConfig& config, int num_envs, uint64_t seed,
                               ThreadPool* pool)
    : config_(config), spec_(MakeSpec(config)), pool_(pool) {
  ThrowUnless(num_envs >= 1, "PerimeterBatch: num_envs must be >= 1, got {}", num_envs);
  arenas_.reserve(num_envs);
  rngs_.reserve(num_envs);
  for (int e = 0; e < num_envs; ++e) {
    arenas_.emplace_back(config_);
    rngs_.emplace_back(seed, static_cast<uint64_t>(e));
  }
  pending_.assign(num_envs, EpisodeStats{});
  has_pending_.assign(num_envs, 0);
  finished_.reserve(4 * static_cast<size_t>(num_envs));
}

void PerimeterBatch::CheckBuffers(const PerimeterBuffers& out) const {
  ThrowUnless(out.self && out.mates && out.mate_mask && out.foes && out.foe_mask && out.reward &&
                  out.terminated && out.truncated,
              "PerimeterBuffers: self, mates, mate_mask, foes, foe_mask, reward, terminated and "
              "truncated must all be non-null");
  const bool any_final = out.final_self || out.final_mates || out.final_mate_mask ||
                         out.final_foes || out.final_foe_mask;
  const bool all_final = out.final_self && out.final_mates && out.final_mate_mask &&
                         out.final_foes && out.final_foe_mask;
  ThrowUnless(!any_final || all_final,
              "PerimeterBuffers: the final_* buffers must be all set or all null");
}

PerimeterObsView PerimeterBatch::View(const PerimeterBuffers& out, int e, bool final_obs) const {
  const int64_t D = spec_.num_defenders;
  const int64_t M = spec_.max_mates, F = spec_.max_foes;
  PerimeterObsView v;
  v.self = (final_obs ? out.final_self : out.self) + e * D * spec_.self_dim;
  v.mates = (final_obs ? out.final_mates : out.mates) + e * D * M * spec_.mate_dim;
  v.mate_mask = (final_obs ? out.final_mate_mask : out.mate_mask) + e * D * M;
  v.foes = (final_obs ? out.final_foes : out.foes) + e * D * F * spec_.foe_dim;
  v.foe_mask = (final_obs ? out.final_foe_mask : out.foe_mask) + e * D * F;
  return v;
}

void PerimeterBatch::Reset(const PerimeterBuffers& out) {
  CheckBuffers(out);
  const int E = num_envs();
  const int64_t D = spec_.num_defenders;
  auto work = [this, &out, D](int64_t begin, int64_t end) {
    for (int64_t e = begin; e < end; ++e) {
      arenas_[e].Reset(rngs_[e]);
      arenas_[e].WriteObservation(View(out, static_cast<int>(e), false));
      std::fill(out.reward + e * D, out.reward + (e + 1) * D, 0.f);
      out.terminated[e] = 0;
      out.truncated[e] = 0;
      has_pending_[e] = 0;
    }
  };
  if (pool_) {
    pool_->ParallelFor(E, work);
  } else {
    work(0, E);
  }
}

void PerimeterBatch::Step(const float* actions, const PerimeterBuffers& out) {
  CheckBuffers(out);
  ThrowUnless(actions != nullptr, "PerimeterBatch::Step: actions must be non-null");
  const int E = num_envs();
  // One pointer captured: std::function keeps it inline (no heap allocation per Step).
  struct Ctx {
    PerimeterBatch* self;
    const float* actions;
    const PerimeterBuffers* out;
  } ctx{this, actions, &out};
  auto work = [c = &ctx](int64_t begin, int64_t end) {
    for (int64_t e = begin; e < end; ++e) c->self->StepEnv(static_cast<int>(e), c->actions, *c->out);
  };
  if (pool_) {
    pool_->ParallelFor(E, work);
  } else {
    work(0, E);
  }
  for (int e = 0; e < E; ++e) {
    if (has_pending_[e]) {
      finished_.push_back(pending_[e]);
      has_pending_[e] = 0;
    }
  }
}

void PerimeterBatch::StepEnv(int e, const float* actions, const PerimeterBuffers& out) {
  const int64_t D = spec_.num_defenders;
  PerimeterArena& arena = arenas_[e];
  const StepResult r = arena.Step(actions + e * D * 2);
  std::memcpy(out.reward + e * D, arena.rewards().data(), sizeof(float) * D);
  out.terminated[e] = r.terminated ? 1 : 0;
  out.truncated[e] = r.truncated ? 1 : 0;
  if (r.terminated || r.truncated) {
    if (out.final_self) arena.WriteObservation(View(out, e, true));
    EpisodeStats& s = pending_[e];
    s.team_reward = arena.episode_team_reward();
    s.length = arena.tick();
    s.interdictions = arena.episode_interdictions();
    s.win = r.win;
    s.loss = r.loss;
    s.env = e;
    has_pending_[e] = 1;
    arena.Reset(rngs_[e]);
  }
  arena.WriteObservation(View(out, e, false));
}

std::vector<EpisodeStats> PerimeterBatch::TakeFinishedEpisodes() {
  std::vector<EpisodeStats> out;
  out.swap(finished_);
  finished_.reserve(4 * arenas_.size());
  return out;
}

int64_t PerimeterBatch::sanitized_actions() const {
  int64_t n = 0;
  for (const auto& a : arenas_) n += a.sanitized_actions();
  return n;
}

uint64_t PerimeterBatch::StateHash() const {
  uint64_t h = 0;
  for (const auto& a : arenas_) h = HashCombine(h, a.StateHash());
  return h;
}

}  // namespace counterswarm::env::perimeter
