// The interface every env implements (one env = one episode at a time, A agents), and the
// views it writes into. A BatchedEnv (batched_env.h) steps E of them on a thread pool.
//
// Contract (tested for every registered env by tests/env/core/conformance_test.cc):
//  - Reset(rng) starts an episode, drawing all its randomness from `rng`;
//  - Step(actions) advances one tick with (agents × action.dim) actions; non-finite action
//    components never reach the state (the env treats them as documented on its card and
//    counts them in sanitized_actions()); calling Step after the episode ended is an error;
//  - WriteObservation writes every agent's observation of the current state into `out`,
//    laid out by spec() (a view too small for the spec is refused with Error); it does not
//    change the simulated state (scratch buffers only);
//  - allocation-free Step and WriteObservation after construction.
#pragma once

#include <array>
#include <cstdint>
#include <span>

#include "counterswarm/common/rng.h"
#include "counterswarm/env/core/env_spec.h"

namespace counterswarm::env {

/// Where one env writes its observation: field f of spec().obs gets `field[f]`, which holds
/// agents × size(f) floats (agent-major). Views carry their sizes; writers check them.
struct ObsView {
  static constexpr int kMaxFields = 8;
  std::array<std::span<float>, kMaxFields> field{};
  int num_fields = 0;

  std::span<float> operator[](int f) const { return field[f]; }
  /// Throws Error naming the field when a view does not match `spec` (count or sizes).
  void Check(const EnvSpec& spec) const;
};

/// How a tick ended.
struct StepOutcome {
  bool terminated = false;  // the episode ended by its rules (win, loss, crash, ...)
  bool truncated = false;   // the time limit
  bool win = false;
  bool loss = false;
};

/// Summary of one finished episode.
struct EpisodeStats {
  static constexpr int kMaxExtra = 4;
  double team_reward = 0.0;  // sum over the agents and ticks
  int length = 0;            // ticks
  bool win = false;
  bool loss = false;         // neither win nor loss = truncated (or a draw)
  int env = -1;              // which env of a batch played it
  std::array<double, kMaxExtra> extra{};  // named by EnvSpec::episode_stats
};

class Env {
 public:
  virtual ~Env() = default;
  virtual const EnvSpec& spec() const = 0;
  /// Starts a new episode with randomness from `rng`.
  virtual void Reset(Rng& rng) = 0;
  /// Advances one tick; `actions` holds agents × action.dim floats.
  virtual StepOutcome Step(std::span<const float> actions) = 0;
  /// Per-agent reward of the last tick (agents).
  virtual std::span<const float> rewards() const = 0;
  /// Writes every agent's observation (see the contract above).
  virtual void WriteObservation(const ObsView& out) const = 0;
  /// Statistics of the episode so far (final once Step returned terminated or truncated).
  virtual EpisodeStats Episode() const = 0;
  /// Whether the episode has ended (Step would be an error).
  virtual bool done() const = 0;
  /// Hash of the full simulated state (determinism tests, replay divergence checks).
  virtual uint64_t StateHash() const = 0;
  /// Actions with a non-finite component since construction.
  virtual int64_t sanitized_actions() const = 0;
};

}  // namespace counterswarm::env
