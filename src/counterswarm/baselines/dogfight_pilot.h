// The scripted dogfight pilot (issue 11): the classical yardstick of the 1-vs-1 dogfight
// arena (env/dogfight, docs/dogfight.md "Scripted pilot") — pursuit with lead that turns its
// interdiction cone onto the opponent, closes to a standoff inside the cone length on the
// opponent's flank or tail, holds altitude away from the ground and evades the opponent's
// cone. The thesis asks for such a baseline in its future work.
//
// It flies from the observation only (the env's 16 numbers of one agent, own-first, world or
// egocentric frame), decoded with the env config's scales exactly as
// DogfightEnv::WriteObservation normalises them; it never reads the env's internals. Each
// call, from the decoded state (p_s, v_s, yaw_s own; p_o, v_o, yaw_o the opponent's):
//
//   aim      the lead-predicted relative position r = (p_o − p_s) + (v_o − v_s) · lead_time_s
//            (pursuit with a constant-velocity lead on the relative motion — the cone must
//            cover where the opponent will be when the turn is done; proportional navigation
//            would steer the velocity, but here the cone follows the heading and the
//            velocity is free, so the lead goes into the aim); the yaw set-point turns at
//            yaw_gain_per_s · wrap(bearing(r) − yaw_s), at most max_turn_rate_radps.
//   position the goal is a point standoff_m (horizontally) from the lead-predicted opponent,
//            on our side of it but with the bearing rotated up to flank_angle_rad towards the
//            opponent's tail (−heading_o), so the approach ends beside or behind its cone, not
//            in front of it; altitude = the opponent's, clamped to [min_altitude_m,
//            ceiling − ceiling_margin_m]; the goal is kept arena_margin_m inside the walls.
//            Desired velocity v_des = v_o + position_gain · (goal − p_s) (z:
//            altitude_gain; the opponent's climb rate is followed only inside the altitude
//            band), its norm capped at approach_speed_mps.
//   evade    when we are inside the opponent's cone inflated by evade_cone_scale (length and
//            radius, + 1 m) now or evade_lookahead_s from now at the current relative
//            velocity, or our health is below full (its cone holds us now): beyond the real
//            cone length the approach along its axis is stopped (evade_hold), and v_des gains
//            a sidestep of evade_speed_mps perpendicular to its axis, towards the side we
//            will be on (to its left when exactly on it), and a climb of evade_climb_mps (a
//            descent near the ceiling); the cap then allows approach_speed_mps +
//            evade_speed_mps.
//   velocity the velocity set-point moves at velocity_gain_per_s · (v_des − v_s), at most
//            max_accel_mps2.
//
// Every action component is clipped to [-1, 1]; a non-finite observation number is read as 0
// and each number is clipped to its declared bounds first, so any input gives a finite
// action.
//
// Why stateless (no estimate of the set-points). The action is a CHANGE of the velocity and
// yaw set-points, and the set-points are not observed. A pilot with memory could integrate
// its own actions into an estimate of them, but only if it saw every tick of one episode in
// order from a known start — which a const, thread-safe, batch-callable policy (one object
// flying both seats of many arenas, as a league uses it) cannot know, and an estimate that
// drifts (a clipped or sanitised action, a reset it did not see) is worse than none. So the
// pilot closes its loops on the OBSERVED velocity and heading: each tick it moves each
// set-point at a rate proportional to the remaining error. Around the cascade's lag (heading:
// first order, 0.4 s, rate-limited at 2.5 rad/s) this is integral control: it rings when the
// gains are high, and a set-point that runs ahead of the drone winds up. The gains are set
// for a damped response (a 90° turn settles within 5° in 1.5 s with 10° overshoot, inside
// the cone's 15° half-angle; the approach overshoots its 8 m/s by 0.1 m/s — tested), and
// the turn-rate cap keeps the yaw set-point from winding up ahead of the heading. (It once
// mattered beyond damping: the cascade used to tilt in the current heading frame, so a
// set-point ahead of the heading turned the thrust too; it now tilts in the set-point's
// frame, docs/control.md, and a headless velocity holds its direction while the drone turns.)
#pragma once

#include <cstdint>
#include <span>

#include "counterswarm/env/dogfight/dogfight_config.h"

namespace counterswarm::baselines {

/// The scripted pilot's gains (config-struct style, common/config.h). Defaults are tuned by
/// measurement against the random and hovering actors on the default arena (docs/dogfight.md
/// "Scripted pilot" has the numbers).
struct DogfightPilotParams {
  // Look-ahead of the constant-velocity lead on the opponent's relative motion, s, for both
  // the aim and the standoff goal.
  double lead_time_s = 0.3;
  // The yaw set-point moves at yaw_gain_per_s · (heading error) rad/s, 1/s, capped at
  // max_turn_rate_radps. The heading follows the set-point as a first-order lag of τ = 0.4 s
  // (attitude P 2.5 1/s) saturating at 2.5 rad/s, so with this integral action the loop has
  // damping ζ = 1 / (2 √(τ · yaw_gain_per_s)): 1.3 gives ζ ≈ 0.69 (3 gives 0.46 and twice
  // the overshoot, with the same win rates against the reference actors).
  double yaw_gain_per_s = 1.3;
  // Cap on the yaw set-point's rate, rad/s (<= action.max_delta_yaw_rad per tick). Kept well
  // under the 2.5 rad/s the attitude loop can turn: the cascade tilts in the CURRENT heading
  // frame but targets the set-point's heading, so a set-point running ahead of the heading
  // by e rad rotates the thrust direction by e (docs/dogfight.md "Scripted pilot").
  double max_turn_rate_radps = 1.5;
  // The velocity set-point moves at velocity_gain_per_s · (v_des − v) m/s², 1/s, its norm
  // capped at max_accel_mps2 (and by action.max_delta_speed_mps per tick and axis).
  double velocity_gain_per_s = 1.0;
  // Cap on the velocity set-point's rate of change, m/s² (≈ the generic quad's horizontal
  // acceleration at the 32.7° tilt cap: a set-point running faster only winds up).
  double max_accel_mps2 = 5.0;
  // Desired velocity = v_o + position_gain · (goal − p_s) horizontally, 1/s.
  double position_gain_per_s = 0.5;
  // The same vertically, 1/s.
  double altitude_gain_per_s = 0.5;
  // Cap on |v_des| outside evasion, m/s (<= action.max_speed_mps is sensible; larger is
  // capped by the env).
  double approach_speed_mps = 8.0;
  // Horizontal distance to the opponent the pilot closes to, m: well inside the default
  // cone length (15 m), well outside the collision distance (0.5 m).
  double standoff_m = 6.0;
  // Largest rotation of the goal bearing towards the opponent's tail, rad, in [0, π].
  double flank_angle_rad = 1.5707963267948966;
  // The opponent's cone inflated by this (length and radius) triggers the evasion, >= 1.
  double evade_cone_scale = 1.5;
  // The evasion also triggers when the relative motion would carry us into the inflated
  // cone within this time, s (≈ the velocity loop's response time), and sidesteps to the
  // side of the axis we will then be on.
  double evade_lookahead_s = 1.0;
  // Sidestep speed of the evasion, perpendicular to the opponent's cone axis, m/s, >= 0.
  double evade_speed_mps = 4.0;
  // While evading from beyond the opponent's cone length, the approach along its axis is
  // stopped (the pilot waits outside the cone until the sidestep has taken it off the axis).
  bool evade_hold = true;
  // Climb speed of the evasion, m/s, >= 0.
  double evade_climb_mps = 1.0;
  // The altitude goal is kept at or above this, m (the ground is a crash at 0.1 m).
  double min_altitude_m = 5.0;
  // ... and at least this below the ceiling, m (above it is a crash).
  double ceiling_margin_m = 10.0;
  // The horizontal goal is kept this far inside the arena walls, m.
  double arena_margin_m = 10.0;

  template <class V>
  void Visit(V& v) {
    v("lead_time_s", lead_time_s);
    v("yaw_gain_per_s", yaw_gain_per_s);
    v("max_turn_rate_radps", max_turn_rate_radps);
    v("velocity_gain_per_s", velocity_gain_per_s);
    v("max_accel_mps2", max_accel_mps2);
    v("position_gain_per_s", position_gain_per_s);
    v("altitude_gain_per_s", altitude_gain_per_s);
    v("approach_speed_mps", approach_speed_mps);
    v("standoff_m", standoff_m);
    v("flank_angle_rad", flank_angle_rad);
    v("evade_cone_scale", evade_cone_scale);
    v("evade_speed_mps", evade_speed_mps);
    v("evade_lookahead_s", evade_lookahead_s);
    v("evade_hold", evade_hold);
    v("evade_climb_mps", evade_climb_mps);
    v("min_altitude_m", min_altitude_m);
    v("ceiling_margin_m", ceiling_margin_m);
    v("arena_margin_m", arena_margin_m);
  }
  /// Throws Error naming the key, the value and what was expected.
  void Validate() const;
};

/// Number of observation floats per agent the pilot reads (self 8, opponent 8).
inline constexpr int kDogfightPilotObsDim = 16;

/// The scripted pilot (see the file comment). Immutable after construction.
class DogfightPilot {
 public:
  /// `env` is the config of the arena it flies in (observation scales, action limits, the
  /// cone of row env.Row(env.generation)). Validates both configs (throws Error).
  explicit DogfightPilot(const env::dogfight::DogfightConfig& env,
                         const DogfightPilotParams& params = {});

  /// One agent's observation (the env's 16 numbers, own-first, as DogfightEnv writes them
  /// for that agent: self[0..8) then opponent[0..8), world or egocentric frame per
  /// env.obs.frame) -> its action (4 numbers in [-1, 1]). Deterministic, allocation-free,
  /// thread-safe (const). Throws Error when obs has fewer than 16 or action fewer than 4
  /// numbers.
  void Act(std::span<const float> obs, std::span<float> action) const;
  /// n observations (n rows of `stride` >= 16 numbers, row-major; the pilot reads the first
  /// 16 of each: 20 with env.obs.setpoints, which it ignores) -> n actions (n x 4). Throws
  /// Error when n < 0, stride < 16 or a span is too small.
  void ActBatch(std::span<const float> obs, int64_t n, std::span<float> actions,
                int stride = kDogfightPilotObsDim) const;
  /// The same from the spec's two observation fields as a BatchedEnv lays them out (self:
  /// n x 8, opponent: n x 8, row r = env r / 2, agent r % 2) -> n actions (n x 4, the
  /// batch's action layout): every agent of every arena, no interleaving copy. Throws Error
  /// when n < 0 or a span is too small.
  void ActFields(std::span<const float> self, std::span<const float> opponent, int64_t n,
                 std::span<float> actions) const;

  const DogfightPilotParams& params() const { return params_; }

 private:
  // s: self's 8 numbers, q: the opponent's 8.
  void ActOne(const float* s, const float* q, float* action) const;

  DogfightPilotParams params_;
  bool egocentric_ = false;
  // Observation scales (DogfightEnv::WriteObservation).
  double half_extent_m_ = 0, half_ceiling_m_ = 0, max_speed_mps_ = 0, relative_scale_m_ = 0;
  // Action limits.
  double max_delta_speed_mps_ = 0, max_delta_yaw_rad_ = 0;
  // Arena and cone.
  double ceiling_m_ = 0, cone_length_m_ = 0, cone_radius_m_ = 0;
  double tick_s_ = 0;
};

}  // namespace counterswarm::baselines
