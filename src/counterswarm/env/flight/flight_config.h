// Configuration of the flight-control env (issue 8, docs/flight.md): one quadrotor of the
// real physics (world::World, physics/, control/) flies from a random start to a random
// goal and holds it. Every field has a documented default; flight_env.h has the env card.
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "counterswarm/common/check.h"
#include "counterswarm/control/cascade.h"
#include "counterswarm/physics/dynamics.h"
#include "counterswarm/world/sensors/sensor_params.h"

namespace counterswarm::env::flight {

/// Where the action enters the control cascade (config key action.level).
enum class ActionLevel {
  kRates,     // "rates": body rates roll/pitch/yaw + collective throttle (default; RLtools-like
              // "learning to fly" one level above the motors, as Betaflight's acro mode)
  kVelocity,  // "velocity": world velocity set-point + yaw rate (gym-pybullet-drones VEL)
  kMotors,    // "motors": per-rotor motor signals (gym-pybullet-drones RPM, RLtools)
};

/// Parses "rates" | "velocity" | "motors"; throws Error naming the valid choices.
ActionLevel ParseActionLevel(const std::string& name);
/// The config spelling of `level`.
const char* ActionLevelName(ActionLevel level);

/// How a normalised action a in [-1, 1]^4 becomes a cascade command (section [action]).
struct FlightActionConfig {
  std::string level = "rates";  // rates | velocity | motors (ActionLevel)
  // rates: roll, pitch, yaw rate = a[0..2] · max_rate_radps, rad/s (body FLU). 2.5 = the
  // cascade's rate cap (control.rate.max_rate_radps, AirSim's), which must not be lower.
  double max_rate_radps = 2.5;
  // rates: throttle = clip(hover + a[3] · throttle_range, 0, 1), hover = the airframe's hover
  // signal (0.587 for the generic quad): 0.4 spans [0.19, 0.99], i.e. ±0.68 g around hover.
  double throttle_range = 0.4;
  // motors: u_i = clip(hover + a[i] · motor_range, 0, 1), rotor order of quadrotor.h.
  double motor_range = 0.4;
  // velocity: v_W = a[0..2] · max_speed_mps, m/s (world ENU). 2 m/s covers the default
  // start-to-goal distances (< 3 m) well within the approach phase.
  double max_speed_mps = 2.0;
  // velocity: yaw rate = a[3] · max_yaw_rate_radps, rad/s (+ = CCW seen from above).
  double max_yaw_rate_radps = 1.0;

  template <class V>
  void Visit(V& v) {
    v("level", level);
    v("max_rate_radps", max_rate_radps);
    v("throttle_range", throttle_range);
    v("motor_range", motor_range);
    v("max_speed_mps", max_speed_mps);
    v("max_yaw_rate_radps", max_yaw_rate_radps);
  }
  void Validate() const;
};

/// Where the observation comes from (config key observation.sensors).
enum class ObservationSource {
  kTruth,  // "truth": the ground-truth state (default)
  kNoisy,  // "noisy": the on-board sensors of [sensors] (AirSim's models, docs/sensors.md)
};

/// Parses "truth" | "noisy"; throws Error naming the valid choices.
ObservationSource ParseObservationSource(const std::string& name);

/// What the policy sees (section [observation]).
struct FlightObservationConfig {
  // "truth": goal_error, velocity, rotation and body_rates from the ground-truth state.
  // "noisy": from the drone's sensors ([sensors]): goal_error = goal - GPS position,
  // velocity = GPS velocity, body_rates = IMU gyro, rotation = IMU orientation (ground truth
  // in AirSim's IMU); a sensor that is not enabled leaves its fields at the truth. Rewards,
  // terminations and the success metric always use the truth.
  std::string sensors = "truth";

  template <class V>
  void Visit(V& v) {
    v("sensors", sensors);
  }
  void Validate() const;
};

/// The flight env's sensors: AirSim's IMU and GPS on (the two the observation reads),
/// barometer and magnetometer off. Used only with observation.sensors = "noisy".
inline world::sensors::SensorSettings DefaultFlightSensors() {
  world::sensors::SensorSettings s;
  s.imu.enabled = true;
  s.gps.enabled = true;
  return s;
}

/// Per-tick reward (section [reward]); see the card: with e = goal − p, v, ω the body rates
/// and a the applied (clipped) action,
///   r = alive − dt · (position |e|² + velocity |v|² + body_rate |ω|² + action |a|²
///                     + position_abs |e|)
/// on every tick without a crash; the crashing tick pays crash − dt · (...) instead of alive.
struct FlightRewardConfig {
  // Per tick alive bonus: at the goal at rest with a = 0 the reward is exactly this. 0.05
  // per tick = 2.5 per s, so the reward is positive within ~1.6 m of the goal (at rest).
  double alive = 0.05;
  double position = 1.0;    // weight of |goal − p|², per m² per s (RLtools: position first)
  double velocity = 0.1;    // weight of |v|², per (m/s)² per s
  double body_rate = 0.05;  // weight of |ω|², per (rad/s)² per s
  double action = 0.01;     // weight of |a|² (a = 0 is hover at every level), per s
  // Weight of |e| (not squared), per m per s. |e|² is flat near the goal, so a policy can
  // settle a few centimetres off it; |e| keeps the same pull down to 0 (0 = off).
  double position_abs = 0.0;
  // Added once on the tick that crashes (ground, bounds, physics crash, NaN state); <= 0.
  // 20 = 400 ticks of alive bonus: crashing never beats flying on.
  double crash = -20.0;

  template <class V>
  void Visit(V& v) {
    v("alive", alive);
    v("position", position);
    v("velocity", velocity);
    v("body_rate", body_rate);
    v("action", action);
    v("position_abs", position_abs);
    v("crash", crash);
  }
  void Validate() const;
};

/// The whole env config. Top level: airframe, episode phases, success metric, start and
/// goal boxes, flight volume.
struct FlightConfig {
  // Airframe loaded by name from data/airframes (physics/airframe.h).
  std::string airframe = "generic_quad";
  // Episode = approach phase then hold phase; its length (approach_s + hold_s) / tick is
  // the time limit (truncation). 3 + 3 s = 300 ticks at 50 Hz.
  double approach_s = 3.0;  // s, time to reach the goal
  double hold_s = 3.0;      // s, time to hold it
  // Success: at approach_s + success_after_s (2 s into the hold phase, the metric)
  // the drone is within success_distance_m of the goal AND slower than success_speed_mps.
  double success_after_s = 2.0;      // s after the start of the hold phase, <= hold_s
  double success_distance_m = 0.1;   // m
  double success_speed_mps = 0.1;    // m/s
  // Goal: uniform in the box [goal_min_m, goal_max_m] (world ENU, ground at z = 0), m.
  std::array<double, 3> goal_min_m = {-1.0, -1.0, 1.0};
  std::array<double, 3> goal_max_m = {1.0, 1.0, 2.0};
  // Start position: uniform in [start_min_m, start_max_m], m (independent of the goal:
  // start-to-goal distance up to 3 m with the defaults).
  std::array<double, 3> start_min_m = {-1.0, -1.0, 1.0};
  std::array<double, 3> start_max_m = {1.0, 1.0, 2.0};
  // Start velocity: each world component uniform in ±start_speed_mps, m/s.
  double start_speed_mps = 0.5;
  // Start attitude: roll and pitch uniform in ±start_tilt_rad (0.2 rad ≈ 11°), yaw uniform
  // in ±start_yaw_rad (π: any heading), rad.
  double start_tilt_rad = 0.2;
  double start_yaw_rad = 3.14159265358979323846;
  // Start body rates: each component uniform in ±start_rate_radps, rad/s. Motors start at
  // the hover signal.
  double start_rate_radps = 0.5;
  // Flight volume: leaving [bounds_min_m, bounds_max_m] is a crash ("bounds"), m.
  std::array<double, 3> bounds_min_m = {-4.0, -4.0, 0.0};
  std::array<double, 3> bounds_max_m = {4.0, 4.0, 5.0};
  // The centre of gravity below this height above the ground (z = 0) is a crash ("ground"),
  // m: 0.1 m = the rotors at about the ground (the generic quad rests at 0.02 m).
  double ground_height_m = 0.1;

  FlightActionConfig action;
  FlightObservationConfig observation;
  FlightRewardConfig reward;
  // World physics (docs/physics.md; tick = substep_s · substeps_per_tick = 20 ms = 50 Hz).
  physics::PhysicsParams physics;
  // Cascade gains (docs/control.md): used by the rates and velocity levels.
  control::CascadeParams control;
  // On-board sensors (docs/sensors.md; the world's [sensors] keys), read by the observation
  // when observation.sensors = "noisy". Each Reset restarts them hot (GPS converged, every
  // output valid) with streams seeded from the Reset's Rng.
  world::sensors::SensorSettings sensors = DefaultFlightSensors();

  template <class V>
  void Visit(V& v) {
    v("airframe", airframe);
    v("approach_s", approach_s);
    v("hold_s", hold_s);
    v("success_after_s", success_after_s);
    v("success_distance_m", success_distance_m);
    v("success_speed_mps", success_speed_mps);
    v("goal_min_m", goal_min_m);
    v("goal_max_m", goal_max_m);
    v("start_min_m", start_min_m);
    v("start_max_m", start_max_m);
    v("start_speed_mps", start_speed_mps);
    v("start_tilt_rad", start_tilt_rad);
    v("start_yaw_rad", start_yaw_rad);
    v("start_rate_radps", start_rate_radps);
    v("bounds_min_m", bounds_min_m);
    v("bounds_max_m", bounds_max_m);
    v("ground_height_m", ground_height_m);
    v.Section("action", action);
    v.Section("observation", observation);
    v.Section("reward", reward);
    v.Section("physics", physics);
    v.Section("control", control);
    v.Section("sensors", sensors);
  }
  /// Throws Error naming the key, the value and what was expected.
  void Validate() const;

  /// One tick, s (physics.tick_s()).
  double tick_s() const { return physics.tick_s(); }
  /// Episode length in ticks (the time limit): round((approach_s + hold_s) / tick_s()).
  int max_ticks() const;
  /// Tick at whose end the success metric is taken: round((approach_s + success_after_s) /
  /// tick_s()), in [1, max_ticks()].
  int success_tick() const;
};

}  // namespace counterswarm::env::flight
