#include "counterswarm/env/flight/flight_config.h"

#include <cmath>
#include <numbers>

namespace counterswarm::env::flight {

ActionLevel ParseActionLevel(const std::string& name) {
  if (name == "rates") return ActionLevel::kRates;
  if (name == "velocity") return ActionLevel::kVelocity;
  if (name == "motors") return ActionLevel::kMotors;
  throw Error(fmt::format("action.level must be one of rates, velocity, motors; got '{}'", name));
}

const char* ActionLevelName(ActionLevel level) {
  switch (level) {
    case ActionLevel::kRates: return "rates";
    case ActionLevel::kVelocity: return "velocity";
    case ActionLevel::kMotors: return "motors";
  }
  return "?";
}

ObservationSource ParseObservationSource(const std::string& name) {
  if (name == "truth") return ObservationSource::kTruth;
  if (name == "noisy") return ObservationSource::kNoisy;
  throw Error(fmt::format("observation.sensors must be one of truth, noisy; got '{}'", name));
}

void FlightObservationConfig::Validate() const { ParseObservationSource(sensors); }

namespace {

bool Finite(double x) { return std::isfinite(x); }

void CheckPositive(double x, const char* key, const char* unit) {
  ThrowUnless(Finite(x) && x > 0, "{} must be > 0 {}, got {}", key, unit, x);
}

void CheckNonNegative(double x, const char* key, const char* unit) {
  ThrowUnless(Finite(x) && x >= 0, "{} must be >= 0 {}, got {}", key, unit, x);
}

// min <= max per axis, all finite.
void CheckBox(const std::array<double, 3>& lo, const std::array<double, 3>& hi,
              const char* lo_key, const char* hi_key) {
  for (int a = 0; a < 3; ++a) {
    ThrowUnless(Finite(lo[a]) && Finite(hi[a]) && lo[a] <= hi[a],
                "{} must be <= {} per axis (finite), got {} > {} on axis {}", lo_key, hi_key,
                lo[a], hi[a], "xyz"[a]);
  }
}

// The box [lo, hi] lies strictly inside the flight volume and above the ground height.
void CheckInside(const FlightConfig& c, const std::array<double, 3>& lo,
                 const std::array<double, 3>& hi, const char* name) {
  for (int a = 0; a < 3; ++a) {
    ThrowUnless(lo[a] > c.bounds_min_m[a] && hi[a] < c.bounds_max_m[a],
                "{}_min_m / {}_max_m must lie inside bounds_min_m / bounds_max_m on axis {} "
                "(got [{}, {}] in ({}, {}))",
                name, name, "xyz"[a], lo[a], hi[a], c.bounds_min_m[a], c.bounds_max_m[a]);
  }
  ThrowUnless(lo[2] > c.ground_height_m,
              "{}_min_m z ({} m) must be above ground_height_m ({} m)", name, lo[2],
              c.ground_height_m);
}

int Ticks(double seconds, double tick_s) {
  return static_cast<int>(std::lround(seconds / tick_s));
}

}  // namespace

void FlightActionConfig::Validate() const {
  ParseActionLevel(level);
  CheckPositive(max_rate_radps, "action.max_rate_radps", "rad/s");
  CheckPositive(throttle_range, "action.throttle_range", "(throttle)");
  CheckPositive(motor_range, "action.motor_range", "(motor signal)");
  CheckPositive(max_speed_mps, "action.max_speed_mps", "m/s");
  CheckPositive(max_yaw_rate_radps, "action.max_yaw_rate_radps", "rad/s");
}

void FlightRewardConfig::Validate() const {
  ThrowUnless(Finite(alive), "reward.alive must be finite, got {}", alive);
  CheckNonNegative(position, "reward.position", "(a weight; the formula fixes the sign)");
  CheckNonNegative(position_abs, "reward.position_abs", "(a weight; the formula fixes the sign)");
  CheckNonNegative(velocity, "reward.velocity", "(a weight; the formula fixes the sign)");
  CheckNonNegative(body_rate, "reward.body_rate", "(a weight; the formula fixes the sign)");
  CheckNonNegative(action, "reward.action", "(a weight; the formula fixes the sign)");
  ThrowUnless(Finite(crash) && crash <= 0, "reward.crash must be <= 0 (a penalty), got {}",
              crash);
}

void FlightConfig::Validate() const {
  ThrowUnless(!airframe.empty(), "airframe must name a file of data/airframes, got ''");
  physics.Validate();
  control.Validate();
  action.Validate();
  observation.Validate();
  sensors.Validate();
  reward.Validate();
  CheckPositive(approach_s, "approach_s", "s");
  CheckPositive(hold_s, "hold_s", "s");
  CheckPositive(success_after_s, "success_after_s", "s");
  ThrowUnless(success_after_s <= hold_s,
              "success_after_s ({} s) must be <= hold_s ({} s): the metric is taken inside the "
              "hold phase",
              success_after_s, hold_s);
  CheckPositive(success_distance_m, "success_distance_m", "m");
  CheckPositive(success_speed_mps, "success_speed_mps", "m/s");
  const double tick = tick_s();
  const double episode = approach_s + hold_s;
  ThrowUnless(std::abs(episode / tick - std::round(episode / tick)) < 1e-6,
              "approach_s + hold_s ({} s) must be a whole number of ticks of {} s", episode, tick);
  ThrowUnless(max_ticks() >= 1, "approach_s + hold_s must be at least one tick");
  CheckBox(bounds_min_m, bounds_max_m, "bounds_min_m", "bounds_max_m");
  CheckNonNegative(ground_height_m, "ground_height_m", "m");
  CheckBox(goal_min_m, goal_max_m, "goal_min_m", "goal_max_m");
  CheckBox(start_min_m, start_max_m, "start_min_m", "start_max_m");
  CheckInside(*this, goal_min_m, goal_max_m, "goal");
  CheckInside(*this, start_min_m, start_max_m, "start");
  CheckNonNegative(start_speed_mps, "start_speed_mps", "m/s");
  ThrowUnless(Finite(start_tilt_rad) && start_tilt_rad >= 0 && start_tilt_rad < 1.5,
              "start_tilt_rad must be in [0, 1.5) rad, got {}", start_tilt_rad);
  ThrowUnless(Finite(start_yaw_rad) && start_yaw_rad >= 0 && start_yaw_rad <= std::numbers::pi,
              "start_yaw_rad must be in [0, π] rad, got {}", start_yaw_rad);
  CheckNonNegative(start_rate_radps, "start_rate_radps", "rad/s");
  if (ParseActionLevel(action.level) == ActionLevel::kRates) {
    ThrowUnless(action.max_rate_radps <= control.rate.max_rate_radps,
                "action.max_rate_radps ({} rad/s) must be <= control.rate.max_rate_radps ({} "
                "rad/s), the cascade's cap (raise both)",
                action.max_rate_radps, control.rate.max_rate_radps);
  }
  if (ParseActionLevel(action.level) == ActionLevel::kVelocity) {
    ThrowUnless(action.max_yaw_rate_radps <= control.rate.max_rate_radps,
                "action.max_yaw_rate_radps ({} rad/s) must be <= control.rate.max_rate_radps ({} "
                "rad/s), the cascade's cap",
                action.max_yaw_rate_radps, control.rate.max_rate_radps);
  }
}

int FlightConfig::max_ticks() const { return Ticks(approach_s + hold_s, tick_s()); }

int FlightConfig::success_tick() const { return Ticks(approach_s + success_after_s, tick_s()); }

}  // namespace counterswarm::env::flight
