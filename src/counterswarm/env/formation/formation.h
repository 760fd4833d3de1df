// Decentralized line formation under a radio model (the BotNet case study, Zhou 2021 §3.7).
//
// Env card
//   agents     N point agents in the plane, spawned uniformly in a disk of radius
//              sqrt(N / (density * pi)) (density 0.22 agents per unit^2).
//   round      every agent fits a line to its own position and the positions it heard
//              this round, then steps toward the foot of the perpendicular from itself to
//              that line: step = min(max_step, e - deadband_min) when its distance e to the
//              foot exceeds deadband_max, else no step. An agent that hears nobody, or whose
//              fit is undefined (OLS on a vertical set), stays put.
//   order      "sequential" (default, as in the case study): agents act one after another
//              in index order; each fits on positions already updated by those before it,
//              and its incoming links are drawn when it acts, from the positions then.
//              "synchronous": all links are drawn from the positions at the start of the
//              round and every agent acts on those positions.
//   fit        "ols" (default, as in the case study): y = m x + c; "tls": total least
//              squares (principal axis), which has no singularity for vertical lines.
//   latency    with radio.latency_rounds = L > 0 the links delivered in round t were decided
//              in round t - L from the positions at its start, and carry those positions
//              (in both orders); the acting agent always knows its own current position.
//   moved      an agent moved in a round if its step was longer than moved_threshold.
//   done       converged at the first round in which no agent moved (with latency L:
//              the first such round after round L, before which nothing can be heard);
//              truncated after max_rounds rounds (counted as not converged).
//   metrics    rounds (the swarm's local belief that it is done); the residual of one
//              global OLS line y = m x + c through all agents (sum of squared vertical
//              residuals, the case study's metric); the orthogonal residual (TLS).
//   seeds      spawn positions come from Rng(seed, 0) and radio draws from Rng(seed, 1):
//              two radios run with the same seed start from the same spawn.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "counterswarm/comms/radio_model.h"
#include "counterswarm/common/rng.h"
#include "counterswarm/env/formation/line_fit.h"

namespace counterswarm::env::formation {

/// Parameters of one formation trial. TOML: top-level keys plus a [radio] table.
struct FormationConfig {
  /// Number of agents N (>= 2).
  int agents = 25;
  /// Spawn density, agents per unit^2 (case study: 0.22).
  double density = 0.22;
  /// "sequential" (case study, default) or "synchronous".
  std::string update_order = "sequential";
  /// "ols" (case study, default) or "tls".
  std::string fit = "ols";
  /// Longest step per round, units (case study: 0.1).
  double max_step = 0.1;
  /// Dead-band around the foot, units: agents farther than deadband_max step to within
  /// deadband_min of the foot; agents inside deadband_max do not move.
  double deadband_min = 0.001;
  double deadband_max = 0.002;
  /// A step longer than this counts as "moved", units.
  double moved_threshold = 0.001;
  /// Round limit (case study: 500).
  int max_rounds = 500;
  /// The radio (comms::RadioConfig keys; docs/comms.md).
  comms::RadioConfig radio;

  template <class V>
  void Visit(V& v) {
    v("agents", agents);
    v("density", density);
    v("update_order", update_order);
    v("fit", fit);
    v("max_step", max_step);
    v("deadband_min", deadband_min);
    v("deadband_max", deadband_max);
    v("moved_threshold", moved_threshold);
    v("max_rounds", max_rounds);
    v.Section("radio", radio);
  }
  /// Throws Error naming the key, the value and what is expected.
  void Validate() const;
};

/// Outcome of one trial.
struct FormationResult {
  bool converged = false;      // some round had no agent move
  int rounds = 0;              // that round (1-based), or max_rounds when not converged
  double ols_residual = 0;     // global OLS sum of squared vertical residuals, units^2
  double orth_residual = 0;    // global sum of squared perpendicular distances, units^2
  double mean_in_degree = 0;   // messages heard per agent per round, averaged over rounds
  int64_t links = 0;           // messages delivered over the whole trial
};

/// What one round did (for replays and progress).
struct RoundInfo {
  int round = 0;        // 1-based
  int moved = 0;        // agents that moved more than moved_threshold
  int64_t links = 0;    // messages delivered this round
  double max_step = 0;  // longest step this round, units
};

/// One formation trial: const config + plain state; Round() advances it.
class FormationSim {
 public:
  /// Validates `config` (throws Error), builds the radio and spawns the agents from `seed`.
  FormationSim(const FormationConfig& config, uint64_t seed);

  /// Plays one round; returns what happened.
  RoundInfo Round();
  /// Plays rounds until convergence or max_rounds; `on_round` (optional) sees each round.
  FormationResult Run(const std::function<void(const FormationSim&, const RoundInfo&)>& on_round = {});

  /// Current positions, units (N).
  std::span<const Vec2> positions() const { return p_; }
  /// Overwrites the positions (tests, scripted starts); size must equal N.
  void SetPositions(std::span<const Vec2> p);
  const FormationConfig& config() const { return config_; }
  int rounds_played() const { return round_; }
  /// Spawn radius, units.
  double spawn_radius() const { return spawn_radius_; }
  /// Keep who heard whom in each round (for replays; off by default, as it stores
  /// N x in-degree indices per round): after Round(), heard(i) is the senders agent i
  /// received that round, ascending (with latency: delivered this round, sent L rounds ago).
  void RecordLinks(bool on) { record_links_ = on; }
  /// Senders agent i heard in the last round (empty unless RecordLinks(true)).
  std::span<const int32_t> heard(int i) const {
    if (heard_offsets_.empty()) return {};
    return std::span<const int32_t>(heard_).subspan(heard_offsets_[i],
                                                    heard_offsets_[i + 1] - heard_offsets_[i]);
  }

 private:
  // Step of agent i from its own position `self` and the heard senders with positions
  // in `payload`; returns the step length (0 when it does not move).
  double Act(int i, std::span<const int32_t> senders, std::span<const Vec2> payload, Vec2* out);

  FormationConfig config_;
  FitKind fit_;
  bool sequential_;
  std::unique_ptr<comms::RadioModel> model_;
  std::unique_ptr<comms::RadioChannel> channel_;  // synchronous or latency > 0
  Rng radio_rng_;
  double spawn_radius_ = 0;
  int round_ = 0;
  int64_t links_total_ = 0;
  std::vector<Vec2> p_;                   // (N) current positions
  std::vector<Vec2> next_;                // (N) synchronous: positions after the round
  std::vector<std::vector<Vec2>> history_;  // (L + 1) x N start-of-round positions
  comms::LinkScratch scratch_;
  std::vector<int32_t> senders_;
  bool record_links_ = false;
  std::vector<int32_t> heard_;          // last round's senders, receiver-major
  std::vector<int64_t> heard_offsets_;  // (N + 1) receiver i's span in heard_
};

}  // namespace counterswarm::env::formation
