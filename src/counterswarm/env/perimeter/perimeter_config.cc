#include "counterswarm/env/perimeter/perimeter_config.h"

#include <algorithm>
#include <cmath>

namespace counterswarm::env::perimeter {

AttackerStrategy ParseAttackerStrategy(const std::string& name) {
  if (name == "straight") return AttackerStrategy::kStraight;
  if (name == "spread") return AttackerStrategy::kSpread;
  if (name == "swerve") return AttackerStrategy::kSwerve;
  throw Error(fmt::format(
      "attackers.strategy must be one of straight, spread, swerve; got '{}'", name));
}

const char* AttackerStrategyName(AttackerStrategy s) {
  switch (s) {
    case AttackerStrategy::kStraight: return "straight";
    case AttackerStrategy::kSpread: return "spread";
    case AttackerStrategy::kSwerve: return "swerve";
  }
  return "?";
}

namespace {
bool Finite(double x) { return std::isfinite(x); }
}  // namespace

void PerimeterRewards::Validate() const {
  ThrowUnless(Finite(interdiction) && Finite(tick) && Finite(win) && Finite(loss),
              "rewards.* must be finite numbers, got interdiction={} tick={} win={} loss={}",
              interdiction, tick, win, loss);
}

void PerimeterObservationConfig::Validate() const {
  ThrowUnless(Finite(scale_m) && scale_m > 0, "observation.scale_m must be > 0 m, got {}",
              scale_m);
  ThrowUnless(Finite(sensing_radius_m) && sensing_radius_m >= 0,
              "observation.sensing_radius_m must be >= 0 m (0 = unlimited), got {}",
              sensing_radius_m);
  ThrowUnless(max_mates >= 0, "observation.max_mates must be >= 0 (0 = all), got {}",
              max_mates);
  ThrowUnless(max_foes >= 0, "observation.max_foes must be >= 0 (0 = all), got {}", max_foes);
  ThrowUnless(!mate_memory || radio_mates,
              "observation.mate_memory needs observation.radio_mates = true");
  ThrowUnless(Finite(age_scale_s) && age_scale_s > 0,
              "observation.age_scale_s must be > 0 s, got {}", age_scale_s);
}

void PerimeterAttackerConfig::Validate() const {
  ParseAttackerStrategy(strategy);
  ThrowUnless(Finite(bearing_deg), "attackers.bearing_deg must be finite, got {}", bearing_deg);
  ThrowUnless(Finite(spread_angle_deg) && spread_angle_deg >= 0 && spread_angle_deg <= 180,
              "attackers.spread_angle_deg must be in [0, 180] degrees (wider fans would fly "
              "through the region to reach their waypoints), got {}",
              spread_angle_deg);
  ThrowUnless(Finite(spread_waypoint_factor) && spread_waypoint_factor > 1,
              "attackers.spread_waypoint_factor must be > 1 (waypoints outside the region), "
              "got {}",
              spread_waypoint_factor);
  ThrowUnless(Finite(swerve_radius_m) && swerve_radius_m > 0,
              "attackers.swerve_radius_m must be > 0 m, got {}", swerve_radius_m);
  ThrowUnless(Finite(swerve_gain) && swerve_gain >= 0,
              "attackers.swerve_gain must be >= 0, got {}", swerve_gain);
}

void PerimeterConfig::Validate() const {
  constexpr int kMaxAgents = 1 << 20;
  ThrowUnless(num_defenders >= 1 && num_defenders <= kMaxAgents,
              "num_defenders must be in [1, {}], got {}", kMaxAgents, num_defenders);
  ThrowUnless(num_attackers >= 1 && num_attackers <= kMaxAgents,
              "num_attackers must be in [1, {}], got {}", kMaxAgents, num_attackers);
  ThrowUnless(Finite(dt_s) && dt_s > 0, "dt_s must be > 0 s, got {}", dt_s);
  ThrowUnless(Finite(max_speed_mps) && max_speed_mps > 0, "max_speed_mps must be > 0 m/s, got {}",
              max_speed_mps);
  ThrowUnless(Finite(region_radius_m) && region_radius_m > 0,
              "region_radius_m must be > 0 m, got {}", region_radius_m);
  ThrowUnless(Finite(interdiction_radius_m) && interdiction_radius_m > 0,
              "interdiction_radius_m must be > 0 m, got {}", interdiction_radius_m);
  ThrowUnless(Finite(spawn_distance_m) && spawn_distance_m > 0,
              "spawn_distance_m must be > 0 m, got {}", spawn_distance_m);
  ThrowUnless(Finite(spawn_radius_per_sqrt_agent_m) && spawn_radius_per_sqrt_agent_m > 0,
              "spawn_radius_per_sqrt_agent_m must be > 0 m, got {}",
              spawn_radius_per_sqrt_agent_m);
  ThrowUnless(Finite(spawn_clearance_m) && spawn_clearance_m >= 0,
              "spawn_clearance_m must be >= 0 m, got {}", spawn_clearance_m);
  ThrowUnless(max_ticks >= 1, "max_ticks must be >= 1, got {}", max_ticks);
  ThrowUnless(region_reference_defenders >= 0,
              "region_reference_defenders must be >= 0 (0 = fixed region radius), got {}",
              region_reference_defenders);
  rewards.Validate();
  observation.Validate();
  attackers.Validate();
  radio.Validate();
}

double PerimeterConfig::RegionRadius() const {
  if (region_reference_defenders <= 0) return region_radius_m;
  return region_radius_m * std::sqrt(static_cast<double>(num_defenders) / region_reference_defenders);
}

double PerimeterConfig::SpawnRadius(int n) const {
  return spawn_radius_per_sqrt_agent_m * std::sqrt(static_cast<double>(std::max(n, 0)));
}

double PerimeterConfig::EffectiveSpawnDistance() const {
  return std::max(spawn_distance_m, SpawnRadius(num_attackers) + spawn_clearance_m +
                                        std::max(RegionRadius(), SpawnRadius(num_defenders)));
}

}  // namespace counterswarm::env::perimeter
