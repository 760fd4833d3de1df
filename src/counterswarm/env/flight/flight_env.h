// Flight control on the real quadrotor (issue 8): fly one drone from a random start to a
// random goal and hold it there — the gym-pybullet-drones HoverAviary / RLtools "learning to
// fly" task on counterswarm's physics (world::World: physics/ + the SimpleFlight cascade).
//
// Env card (defaults in flight_config.h; docs/flight.md has the full card)
// -----------------------------------------------------------------------
// World: one `airframe` drone (generic quad) in an empty scene, ground at z = 0, ENU metres
//   (docs/frames.md); 50 Hz ticks of 10 × 2 ms physics substeps, the cascade at 500 Hz.
// Reset: goal g uniform in [goal_min_m, goal_max_m]; the drone at p uniform in
//   [start_min_m, start_max_m] with velocity components uniform in ±start_speed_mps, roll and
//   pitch in ±start_tilt_rad, yaw in ±start_yaw_rad, body rates in ±start_rate_radps, motors
//   at the hover signal (World::SetDroneState). All from the Rng passed to Reset (draw order:
//   goal xyz, start xyz, velocity xyz, roll, pitch, yaw, rates xyz).
// Action (float32 × 4, each component in [-1, 1]; values outside are clipped, a non-finite
//   component is replaced by 0 and the action counted in sanitized_actions(); a = 0 is
//   "hover" at every level):
//   rates    (default) roll, pitch, yaw rate = a[0..2] · action.max_rate_radps (body FLU,
//            rad/s); throttle = clip(hover + a[3] · action.throttle_range, 0, 1).
//   velocity v_W = a[0..2] · action.max_speed_mps (world ENU), yaw rate = a[3] ·
//            action.max_yaw_rate_radps (cascade velocity mode, yaw-rate heading).
//   motors   u_i = clip(hover + a[i] · action.motor_range, 0, 1), rotor order of quadrotor.h
//            (0 FR, 1 RL, 2 FL, 3 RR).
// Tick: map the action to the command, World::Step(1), then in this order:
//   invalid  the physics flagged a NaN/Inf state (frozen at its last finite state) or any
//            state number is non-finite → terminated, loss, counted in invalid_states();
//   crash    a world crash / out_of_bounds event, the CG below ground_height_m, or the CG
//            outside [bounds_min_m, bounds_max_m] → terminated, loss;
//   success  at tick success_tick() (success_after_s into the hold phase): |g − p| <
//            success_distance_m and |v| < success_speed_mps → success (the episode goes on);
//   time-out at tick max_ticks() ((approach_s + hold_s) / tick): truncated; win = success.
// Reward (per tick): r = alive − dt · (w_p |g − p|² + w_v |v|² + w_ω |ω|² + w_a |a|²), a the
//   applied (clipped) action; the crashing tick pays crash − dt · (...) instead of alive.
// Observation (one agent, team "drone"; float32, all of the state after the tick):
//   goal_error  [3]  g − p, world ENU, m (unbounded)
//   velocity    [3]  v_WB, world ENU, m/s (unbounded)
//   rotation    [9]  R_WB row-major (columns = body axes in world), [-1, 1]
//   body_rates  [3]  ω = w_WB_B, body FLU, rad/s (unbounded)
//   prev_action [4]  the action applied on the last tick (clipped, sanitised; 0 after Reset),
//                    [-1, 1]
//   Every number is finite (a non-finite one would be written as 0; the physics never lets
//   one through) and rotation entries are clamped to [-1, 1].
//   observation.sensors = "noisy" (default "truth"): the same fields from the drone's
//   on-board sensors ([sensors], docs/sensors.md; AirSim's IMU and GPS by default):
//   goal_error = g − GPS position, velocity = GPS velocity (0.1 m / 0.05 m/s white noise,
//   0.2 s latency), body_rates = IMU gyro (white noise + bias random walk), rotation = IMU
//   orientation (ground truth, as AirSim's IMU). Each Reset restarts the sensors hot (a GPS
//   fix at once) with streams seeded by one draw from the Reset's Rng after the draws
//   above; ResetTo uses a fixed seed. Rewards, terminations and success use the truth.
// Episode statistics: extra = final_distance_m, final_speed_mps (at the episode's end),
//   success (0/1), crashed (0/1, invalid states included).
#pragma once

#include <array>
#include <cstdint>
#include <span>

#include <Eigen/Core>

#include "counterswarm/env/core/env.h"
#include "counterswarm/env/flight/flight_config.h"
#include "counterswarm/world/world.h"

namespace counterswarm::env::flight {

/// Indices of the fields in the flight spec.
enum FlightField { kGoalError = 0, kVelocity, kRotation, kBodyRates, kPrevAction, kNumFlightFields };
/// Indices of the extra episode statistics.
enum FlightStat { kFinalDistanceStat = 0, kFinalSpeedStat, kSuccessStat, kCrashedStat };
inline constexpr int kFlightActionDim = 4;

/// The env spec (card) of a flight env with `config` (validates it).
EnvSpec MakeEnvSpec(const FlightConfig& config);

/// What ended a flight episode as a crash.
enum class CrashKind { kNone, kGround, kBounds, kPhysics, kInvalid };

class FlightEnv final : public Env {
 public:
  /// Validates `config`, loads the airframe and builds the world (the only allocations).
  explicit FlightEnv(const FlightConfig& config);

  const EnvSpec& spec() const override { return spec_; }
  void Reset(Rng& rng) override;
  StepOutcome Step(std::span<const float> actions) override;
  std::span<const float> rewards() const override { return {&reward_, 1}; }
  void WriteObservation(const ObsView& out) const override;
  EpisodeStats Episode() const override;
  bool done() const override { return done_; }
  uint64_t StateHash() const override;
  int64_t sanitized_actions() const override { return sanitized_actions_; }

  /// Episodes ended by a NaN/Inf state since construction.
  int64_t invalid_states() const { return invalid_states_; }
  const FlightConfig& config() const { return config_; }
  ActionLevel level() const { return level_; }
  /// The hover signal of the airframe (throttle / motor signal at a = 0).
  double hover_signal() const { return hover_; }
  const Eigen::Vector3d& goal() const { return goal_; }
  int tick() const { return tick_; }
  bool success() const { return success_; }
  CrashKind crash() const { return crash_; }
  const world::World& world() const { return world_; }
  /// Places the drone in `state` and the goal at `goal` and restarts the episode (tests and
  /// scripted evaluations; Reset draws both). Throws Error on a bad state.
  void ResetTo(const physics::QuadrotorState& state, const Eigen::Vector3d& goal);

 private:
  void StartEpisode();

  FlightConfig config_;
  ActionLevel level_;
  bool noisy_ = false;  // observation.sensors == "noisy"
  EnvSpec spec_;
  world::World world_;
  double hover_ = 0.0;
  int max_ticks_ = 0;
  int success_tick_ = 0;
  // Episode state.
  Eigen::Vector3d goal_ = Eigen::Vector3d::Zero();
  std::array<float, kFlightActionDim> prev_action_{};
  int tick_ = 0;
  bool done_ = true;
  bool success_ = false;
  CrashKind crash_ = CrashKind::kNone;
  float reward_ = 0.f;
  double episode_reward_ = 0.0;
  int64_t sanitized_actions_ = 0;
  int64_t invalid_states_ = 0;
};

}  // namespace counterswarm::env::flight
