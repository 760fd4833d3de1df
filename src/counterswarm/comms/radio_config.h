// RadioConfig: the TOML table that selects and parameterizes a radio model.
//
//   [radio]
//   model = "friis_lower"        # full | disk | friis_upper | friis_average | friis_lower |
//                                # pister_hack | k_nearest | log_distance
//   range_m = 10.0               # disk radius
//   symmetric = false            # same channel draw for i->j and j->i
//   latency_rounds = 0           # messages arrive L rounds after they were sent
//   bandwidth = 0                # at most B messages per receiver per round (0 = no cap)
//   bandwidth_order = "nearest"  # which B survive the cap: nearest | random
//
// docs/comms.md lists every key with its default and the exact link semantics.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "counterswarm/common/check.h"

namespace counterswarm::comms {

/// Names accepted by `model`.
inline constexpr std::string_view kRadioModelNames[] = {
    "full", "disk", "friis_upper", "friis_average", "friis_lower", "pister_hack",
    "k_nearest", "log_distance"};

/// Parameters of every radio model; each model reads only the keys that concern it.
struct RadioConfig {
  /// Which model (see kRadioModelNames). Default "full": the ideal radio of most RL work.
  std::string model = "full";

  // --- disk ---
  /// disk: linked iff distance <= range_m, m. The case study used 3, 10 and 20.
  double range_m = 10.0;

  // --- friis_*, pister_hack ---
  /// Transmit power plus both antenna gains, dBm (case study: 0 dBm, 0 dBi).
  double tx_power_dbm = 0.0;
  /// pister_hack: the extra per-link loss is uniform in [0, pister_max_loss_db], dB.
  double pister_max_loss_db = 40.0;

  // --- k_nearest ---
  /// k_nearest: a receiver hears its k closest other agents (ties by lower index).
  int k = 6;

  // --- log_distance: Pr = tx - pl_d0 - 10 n log10(d/d0) - X, X ~ N(0, sigma^2) ---
  /// Path loss at the reference distance d0, dB (default: free space at 1 m, 2.4 GHz).
  double pl_d0_db = 40.046;
  /// Reference distance d0, m.
  double d0_m = 1.0;
  /// Path-loss exponent n (2 = free space; 2.7-3.5 urban / cluttered outdoor).
  double path_loss_exponent = 3.0;
  /// Log-normal shadowing standard deviation, dB, redrawn per link per round.
  double shadowing_sigma_db = 4.0;
  /// Shadowing is clipped at +-clip sigma, which gives the model a finite range.
  double shadowing_clip_sigma = 4.0;
  /// Receiver sensitivity: a message is received iff Pr >= threshold_dbm.
  double threshold_dbm = -90.0;

  // --- options of every model ---
  /// Hard range limit applied on top of any model, m (0 = none).
  double max_range_m = 0.0;
  /// Symmetric channel: link i->j is delivered iff j->i is (same draw). Per-receiver
  /// k-nearest / bandwidth selection is applied afterwards and may break symmetry.
  bool symmetric = false;
  /// Messages decided in round t are delivered in round t + latency_rounds (>= 0).
  int latency_rounds = 0;
  /// Per-receiver cap: at most this many messages per round (0 = unlimited).
  int bandwidth = 0;
  /// Which messages survive the cap: "nearest" (closest senders) or "random".
  std::string bandwidth_order = "nearest";
  /// Finite-range models use a spatial hash from this many agents up (below: O(N^2) pairs,
  /// which is faster for small swarms). Both paths give identical links.
  int spatial_hash_min_agents = 128;

  template <class V>
  void Visit(V& v) {
    v("model", model);
    v("range_m", range_m);
    v("tx_power_dbm", tx_power_dbm);
    v("pister_max_loss_db", pister_max_loss_db);
    v("k", k);
    v("pl_d0_db", pl_d0_db);
    v("d0_m", d0_m);
    v("path_loss_exponent", path_loss_exponent);
    v("shadowing_sigma_db", shadowing_sigma_db);
    v("shadowing_clip_sigma", shadowing_clip_sigma);
    v("threshold_dbm", threshold_dbm);
    v("max_range_m", max_range_m);
    v("symmetric", symmetric);
    v("latency_rounds", latency_rounds);
    v("bandwidth", bandwidth);
    v("bandwidth_order", bandwidth_order);
    v("spatial_hash_min_agents", spatial_hash_min_agents);
  }

  /// Throws Error naming the key, the value and what is expected.
  void Validate() const;
};

/// Parses a short model spec as used on the command line: "full", "disk:3", "friis_lower",
/// "pister_hack", "k_nearest:5", "log_distance" (a number after ':' is range_m for disk,
/// k for k_nearest, the path-loss exponent for log_distance). The result is validated.
RadioConfig ParseRadioSpec(std::string_view spec, const RadioConfig& base = RadioConfig{});

/// Splits a comma-separated list of specs ("full,disk:3,pister_hack").
std::vector<RadioConfig> ParseRadioSpecList(std::string_view specs,
                                            const RadioConfig& base = RadioConfig{});

/// A short label for plots and CSVs: "full", "disk:3", "k_nearest:6", ...
std::string RadioLabel(const RadioConfig& c);

}  // namespace counterswarm::comms
