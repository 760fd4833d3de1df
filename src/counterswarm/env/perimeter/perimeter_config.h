// Configuration of the N-vs-N perimeter-defense arena (issue 3, docs/perimeter.md).
//
// Every field has a documented default; the defaults reproduce the thesis set-up (Zhou
// 2021, §3.3: 10 v 10, spawn centres 20 m apart, constant spawn density, attackers flying
// straight at the region centre at maximum speed, equal speeds, instant interdiction,
// rewards +5 / −0.005 / +100 / −100). The values the thesis does not print (region radius,
// interdiction radius, speed, tick length, time limit) are calibrated so that random
// defenders lose nearly always while the greedy assignment baseline wins most episodes;
// docs/perimeter.md records the measured numbers.
#pragma once

#include <cstdint>
#include <string>

#include "counterswarm/comms/radio_config.h"
#include "counterswarm/common/check.h"

namespace counterswarm::env::perimeter {

/// How the attacker swarm flies (config key attackers.strategy).
enum class AttackerStrategy {
  kStraight,  // "straight": straight at the region centre at max speed (thesis default)
  kSpread,    // "spread": each attacker first flies to its own waypoint on a ring around the
              // region, at an arrival angle drawn per attacker within ±spread_angle_deg/2 of
              // the approach bearing, then straight in (fans the swarm out)
  kSwerve,    // "swerve": straight in, but steers away from the nearest defender within
              // swerve_radius_m (repulsion weighted by closeness), always at max speed
};

/// Parses "straight" | "spread" | "swerve"; throws Error naming the valid choices.
AttackerStrategy ParseAttackerStrategy(const std::string& name);
/// The config spelling of `s`.
const char* AttackerStrategyName(AttackerStrategy s);

/// Per-defender reward terms (section [rewards]).
struct PerimeterRewards {
  double interdiction = 5.0;  // to the defender responsible for each interdiction (thesis)
  double tick = -0.005;       // to every defender every tick (thesis)
  double win = 100.0;         // to every defender when all attackers are eliminated (thesis)
  double loss = -100.0;       // to every defender when an attacker enters the region (thesis)

  template <class V>
  void Visit(V& v) {
    v("interdiction", interdiction);
    v("tick", tick);
    v("win", win);
    v("loss", loss);
  }
  void Validate() const;
};

/// What a defender observes (section [observation]).
struct PerimeterObservationConfig {
  // Positions are divided by this before they enter the observation, m. 20 m = the spawn
  // distance, so at the thesis scale every coordinate lies in about [-1.5, 1.5].
  double scale_m = 20.0;
  // false: mates/foes relative to the observing defender (thesis). true: absolute
  // coordinates relative to the region centre (the option the issue asks for).
  bool absolute = false;
  // Only agents within this distance are observed (0 = unlimited), m. Served by a uniform
  // grid (spatial hash) so a step stays O(N).
  double sensing_radius_m = 0.0;
  // At most this many nearest teammates / attackers are observed (0 = all). With a limit or
  // a sensing radius, the slots hold the nearest first; without either, slot j is agent j.
  int max_mates = 0;
  int max_foes = 0;
  // Teammate set M over the radio ([radio] section, comms::RadioConfig): defender i's M
  // holds only the teammates whose message it received this round, at the position the
  // message carried (with latency L: the sender's position L ticks ago). false = the
  // thesis's ideal, instantaneous knowledge of every teammate.
  bool radio_mates = false;
  // With radio_mates: M keeps the LAST received position of every teammate heard so far
  // this episode, plus its age (mate_dim becomes 3: x, y, age_s / age_scale_s).
  bool mate_memory = false;
  // Age scale of mate_memory's age feature, s.
  double age_scale_s = 10.0;

  template <class V>
  void Visit(V& v) {
    v("scale_m", scale_m);
    v("absolute", absolute);
    v("sensing_radius_m", sensing_radius_m);
    v("max_mates", max_mates);
    v("max_foes", max_foes);
    v("radio_mates", radio_mates);
    v("mate_memory", mate_memory);
    v("age_scale_s", age_scale_s);
  }
  void Validate() const;
};

/// How the attackers behave (section [attackers]).
struct PerimeterAttackerConfig {
  std::string strategy = "straight";  // straight | spread | swerve (AttackerStrategy)
  // Direction from the region centre to the attackers' spawn centre, degrees (0 = +x, "from
  // the right", as in the thesis's figures).
  double bearing_deg = 0.0;
  // Draw the bearing uniformly in [0, 360) per episode instead (robustness evaluation).
  bool random_bearing = false;
  // spread: full width of the arrival-angle fan around the bearing, degrees, in [0, 180].
  double spread_angle_deg = 120.0;
  // spread: radius of the waypoint ring, as a multiple of region_radius_m (> 1).
  double spread_waypoint_factor = 2.5;
  // swerve: attackers react to the nearest defender closer than this, m.
  double swerve_radius_m = 2.0;
  // swerve: weight of the repulsion against the unit vector to the centre (0 = straight).
  double swerve_gain = 2.0;

  template <class V>
  void Visit(V& v) {
    v("strategy", strategy);
    v("bearing_deg", bearing_deg);
    v("random_bearing", random_bearing);
    v("spread_angle_deg", spread_angle_deg);
    v("spread_waypoint_factor", spread_waypoint_factor);
    v("swerve_radius_m", swerve_radius_m);
    v("swerve_gain", swerve_gain);
  }
  void Validate() const;
};

/// The whole arena config. Top-level keys: counts, geometry, kinematics, time.
struct PerimeterConfig {
  int num_defenders = 10;  // homogeneous defenders (thesis: 10)
  int num_attackers = 10;  // homogeneous attackers (thesis: 10)
  // Tick length, s. With max_speed_mps this fixes the step of 0.1 m per tick.
  double dt_s = 0.1;
  // Maximum speed of both sides, m/s (thesis: equal capability).
  double max_speed_mps = 1.0;
  // Radius of the sensitive region around the origin, m. A live attacker at distance
  // <= region_radius_m from the origin ends the episode as a loss. (calibrated)
  double region_radius_m = 3.0;
  // 0: the region radius is region_radius_m at every swarm size. N0 > 0: it grows like the
  // defenders' spawn disc, region_radius_m · sqrt(num_defenders / N0), so the whole scene
  // is self-similar in N (at constant density a fixed region lets a dense random screen
  // win at large N; docs/perimeter.md).
  int region_reference_defenders = 0;
  // A defender within this distance of a live attacker eliminates it, m. (calibrated)
  double interdiction_radius_m = 0.5;
  // Distance between the defenders' spawn centre (the origin) and the attackers' spawn
  // centre, m (thesis: 20 m). Grown automatically for big swarms so the two spawn discs,
  // and the attackers' disc and the region, stay spawn_clearance_m apart
  // (EffectiveSpawnDistance; unchanged up to 28 v 28 with the defaults).
  double spawn_distance_m = 20.0;
  // Spawn-disc radius = this · sqrt(N) for a side of N agents, m: constant density
  // N / (π r²) = 1 / (π c²) for every N (≈ 0.32 agents/m² at c = 1; r = 3.16 m at N = 10).
  double spawn_radius_per_sqrt_agent_m = 1.0;
  // Minimum gap between the attackers' spawn disc and both the defenders' spawn disc and
  // the region edge, m.
  double spawn_clearance_m = 4.0;
  // Episodes are cut (truncated, not terminated) after this many ticks.
  int max_ticks = 300;

  PerimeterRewards rewards;
  PerimeterObservationConfig observation;
  PerimeterAttackerConfig attackers;
  // Radio between defenders (used when observation.radio_mates is true; issue 4). One
  // round per tick; docs/comms.md documents the models and keys.
  comms::RadioConfig radio;

  template <class V>
  void Visit(V& v) {
    v("num_defenders", num_defenders);
    v("num_attackers", num_attackers);
    v("dt_s", dt_s);
    v("max_speed_mps", max_speed_mps);
    v("region_radius_m", region_radius_m);
    v("region_reference_defenders", region_reference_defenders);
    v("interdiction_radius_m", interdiction_radius_m);
    v("spawn_distance_m", spawn_distance_m);
    v("spawn_radius_per_sqrt_agent_m", spawn_radius_per_sqrt_agent_m);
    v("spawn_clearance_m", spawn_clearance_m);
    v("max_ticks", max_ticks);
    v.Section("rewards", rewards);
    v.Section("observation", observation);
    v.Section("attackers", attackers);
    v.Section("radio", radio);
  }
  /// Throws Error naming the key, the value and what was expected.
  void Validate() const;

  /// Radius of the region actually used, m (see region_reference_defenders).
  double RegionRadius() const;
  /// Spawn-disc radius of a side of `n` agents, m.
  double SpawnRadius(int n) const;
  /// Distance of the attackers' spawn centre from the origin actually used, m:
  /// max(spawn_distance_m, r_A + clearance + max(RegionRadius(), r_D)), r_X = SpawnRadius.
  double EffectiveSpawnDistance() const;
  /// Maximum displacement per tick, m (max_speed_mps · dt_s).
  double StepLength() const { return max_speed_mps * dt_s; }
};

}  // namespace counterswarm::env::perimeter
