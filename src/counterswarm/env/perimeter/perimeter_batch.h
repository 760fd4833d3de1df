// E perimeter arenas stepped together into caller-owned, contiguous buffers (zero-copy to
// libtorch and NumPy), with auto-reset, seeded per env and optionally on a ThreadPool.
//
// Determinism: env e draws all its randomness from Rng(seed, e) (spawns of every episode it
// plays), and the per-env work writes only env e's rows, so the rollout is bit-identical for
// any thread count. Step allocates nothing.
//
// Auto-reset: when env e's episode ends in Step (terminated or truncated), its rows of the
// obs buffers receive the FIRST observation of the next episode, and reward/terminated/
// truncated describe the step that ended it. If the caller also passes the optional final_*
// buffers, env e's rows there receive the LAST observation of the finished episode (before
// reset), so a learner can bootstrap V(s_T) for truncated episodes; rows of envs that did
// not finish are left untouched. Without final_* buffers, treat truncation as terminal.
#pragma once

#include <cstdint>
#include <vector>

#include "counterswarm/common/rng.h"
#include "counterswarm/common/thread_pool.h"
#include "counterswarm/env/perimeter/perimeter_arena.h"

namespace counterswarm::env::perimeter {

/// Caller-owned buffers for all envs: E × (the per-arena PerimeterObsView shapes).
struct PerimeterBuffers {
  float* self = nullptr;        // (E × D × self_dim)
  float* mates = nullptr;       // (E × D × max_mates × mate_dim)
  float* mate_mask = nullptr;   // (E × D × max_mates)
  float* foes = nullptr;        // (E × D × max_foes × foe_dim)
  float* foe_mask = nullptr;    // (E × D × max_foes)
  float* reward = nullptr;      // (E × D) per-defender reward of this step (0 after Reset)
  uint8_t* terminated = nullptr;  // (E) this step ended the episode by win/loss
  uint8_t* truncated = nullptr;   // (E) this step hit the time limit
  // Optional (may be null, all or none): last observation of episodes that ended this step.
  float* final_self = nullptr;
  float* final_mates = nullptr;
  float* final_mate_mask = nullptr;
  float* final_foes = nullptr;
  float* final_foe_mask = nullptr;
};

/// Summary of one finished episode.
struct EpisodeStats {
  double team_reward = 0.0;  // sum over defenders and ticks
  int length = 0;            // ticks
  int interdictions = 0;
  bool win = false;
  bool loss = false;         // neither win nor loss = truncated
  int env = -1;              // which env of the batch played it
};

class PerimeterBatch {
 public:
  /// Validates `config`; throws Error for num_envs < 1. `pool` may be null (inline).
  PerimeterBatch(const PerimeterConfig& config, int num_envs, uint64_t seed,
                 ThreadPool* pool = nullptr);

  const PerimeterSpec& spec() const { return spec_; }
  const PerimeterConfig& config() const { return config_; }
  int num_envs() const { return static_cast<int>(arenas_.size()); }

  /// Resets every env (new episodes from each env's stream) and writes observations;
  /// reward, terminated and truncated are zeroed. Throws Error on null required buffers.
  void Reset(const PerimeterBuffers& out);
  /// Steps every env with `actions` (E × D × 2) and writes the outputs; finished envs are
  /// auto-reset (see the file comment).
  void Step(const float* actions, const PerimeterBuffers& out);

  /// Episodes finished since the last call, in (step, env) order; then cleared.
  std::vector<EpisodeStats> TakeFinishedEpisodes();

  /// Env e's arena (for replays, baselines on a batch, tests).
  const PerimeterArena& arena(int e) const { return arenas_[e]; }
  /// Non-finite actions seen so far, over all envs (each treated as zero).
  int64_t sanitized_actions() const;
  /// Hash over all envs' states (determinism tests).
  uint64_t StateHash() const;

 private:
  void CheckBuffers(const PerimeterBuffers& out) const;
  void StepEnv(int e, const float* actions, const PerimeterBuffers& out);
  PerimeterObsView View(const PerimeterBuffers& out, int e, bool final_obs) const;

  PerimeterConfig config_;
  PerimeterSpec spec_;
  ThreadPool* pool_;
  std::vector<PerimeterArena> arenas_;
  std::vector<Rng> rngs_;
  std::vector<EpisodeStats> pending_;   // one slot per env (this step's finished episode)
  std::vector<uint8_t> has_pending_;
  std::vector<EpisodeStats> finished_;  // drained by TakeFinishedEpisodes
};

}  // namespace counterswarm::env::perimeter
