// E envs of one spec stepped together into caller-owned, spec-laid-out buffers
// (batch_buffers.h), with auto-reset, per-env seeding, episode statistics and an optional
// ThreadPool (EnvPool's design).
//
// Determinism: env e draws all its randomness from Rng(seed, e) (the spawns of every
// episode it plays), and the per-env work writes only env e's rows, so a rollout is
// bit-identical for any thread count. Step allocates nothing.
//
// Auto-reset: when env e's episode ends in Step (terminated or truncated), its rows of the
// obs buffers receive the FIRST observation of the next episode, and reward/terminated/
// truncated describe the step that ended it. With final_obs buffers, env e's rows there
// receive the LAST observation of the finished episode (before the reset), so a learner
// can bootstrap V(s_T) for truncated episodes; rows of envs that did not finish are left
// untouched. Without final_obs buffers, treat truncation as terminal.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "counterswarm/common/rng.h"
#include "counterswarm/common/thread_pool.h"
#include "counterswarm/env/core/batch_buffers.h"
#include "counterswarm/env/core/env.h"

namespace counterswarm::env {

class BatchedEnv {
 public:
  /// Takes ownership of `envs` (at least one, all of the same layout). `pool` may be null
  /// (inline) and is borrowed. Throws Error on an empty list or mixed layouts.
  BatchedEnv(std::vector<std::unique_ptr<Env>> envs, uint64_t seed, ThreadPool* pool = nullptr);

  const EnvSpec& spec() const { return envs_[0]->spec(); }
  int num_envs() const { return static_cast<int>(envs_.size()); }
  /// Agents over all envs (E × A): the rows of every buffer.
  int64_t num_rows() const { return int64_t{num_envs()} * spec().agents_per_env; }

  /// Resets every env (new episodes from each env's stream) and writes observations;
  /// reward, terminated and truncated are zeroed. Throws Error on buffers that do not fit.
  void Reset(const BatchBuffers& out);
  /// Steps every env with `actions` (E × A × action.dim) and writes the outputs; finished
  /// envs are auto-reset (see the file comment). Throws Error on sizes that do not fit.
  void Step(std::span<const float> actions, const BatchBuffers& out);

  /// Episodes finished since the last call, in (step, env) order; then cleared.
  std::vector<EpisodeStats> TakeFinishedEpisodes();

  Env& env(int e) { return *envs_[e]; }
  const Env& env(int e) const { return *envs_[e]; }
  /// Non-finite actions seen so far, over all envs.
  int64_t sanitized_actions() const;
  /// Hash over all envs' states (determinism tests).
  uint64_t StateHash() const;

 private:
  void StepEnv(int e, std::span<const float> actions, const BatchBuffers& out);

  std::vector<std::unique_ptr<Env>> envs_;
  ThreadPool* pool_;
  std::vector<Rng> rngs_;
  std::vector<EpisodeStats> pending_;   // one slot per env (this step's finished episode)
  std::vector<uint8_t> has_pending_;
  std::vector<EpisodeStats> finished_;  // drained by TakeFinishedEpisodes
};

}  // namespace counterswarm::env
