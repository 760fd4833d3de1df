#include "counterswarm/env/dogfight/dogfight_config.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace counterswarm::env::dogfight {

ConeAxis ParseConeAxis(const std::string& name) {
  if (name == "heading") return ConeAxis::kHeading;
  if (name == "body") return ConeAxis::kBody;
  throw Error(fmt::format("cone_axis must be one of heading, body; got '{}'", name));
}

ObsFrame ParseObsFrame(const std::string& name) {
  if (name == "world") return ObsFrame::kWorld;
  if (name == "egocentric") return ObsFrame::kEgocentric;
  throw Error(fmt::format("obs.frame must be one of world, egocentric; got '{}'", name));
}

ActionFrame ParseActionFrame(const std::string& name) {
  if (name == "world") return ActionFrame::kWorld;
  if (name == "heading") return ActionFrame::kHeading;
  throw Error(fmt::format("action.frame must be one of world, heading; got '{}'", name));
}

AnnealForm ParseAnnealForm(const std::string& name) {
  if (name == "linear") return AnnealForm::kLinear;
  if (name == "literal") return AnnealForm::kLiteral;
  throw Error(fmt::format("shaping.anneal must be one of linear, literal; got '{}'", name));
}

std::vector<DogfightGeneration> ThesisGenerations() {
  std::vector<DogfightGeneration> rows(5);
  const double distance[5] = {100, 70, 60, 60, 60};
  const int health[5] = {3, 3, 4, 5, 7};
  for (int g = 0; g < 5; ++g) {
    rows[g].termination_distance_m = distance[g];
    rows[g].health = health[g];
  }
  return rows;
}

namespace {

bool Finite(double x) { return std::isfinite(x); }

void CheckPositive(double x, const std::string& key, const char* unit) {
  ThrowUnless(Finite(x) && x > 0, "{} must be > 0 {}, got {}", key, unit, x);
}

void CheckNonNegative(double x, const std::string& key, const char* unit) {
  ThrowUnless(Finite(x) && x >= 0, "{} must be >= 0 {}, got {}", key, unit, x);
}

}  // namespace

void DogfightActionConfig::Validate() const {
  CheckPositive(max_delta_speed_mps, "action.max_delta_speed_mps", "m/s (per tick)");
  ParseActionFrame(frame);
  ThrowUnless(Finite(max_delta_yaw_rad) && max_delta_yaw_rad > 0 &&
                  max_delta_yaw_rad <= std::numbers::pi,
              "action.max_delta_yaw_rad must be in (0, π] rad (per tick), got {}",
              max_delta_yaw_rad);
  CheckPositive(max_speed_mps, "action.max_speed_mps", "m/s");
  ThrowUnless(repeat >= 1 && repeat <= 1000,
              "action.repeat must be in [1, 1000] ticks per decision, got {}", repeat);
}

void DogfightRewardConfig::Validate() const {
  ThrowUnless(Finite(win) && win > 0, "reward.win must be > 0 (a finite bonus), got {}", win);
  ThrowUnless(Finite(loss) && loss < 0, "reward.loss must be < 0 (a finite penalty), got {}",
              loss);
  CheckNonNegative(time_penalty, "reward.time_penalty", "(subtracted per tick)");
}

void DogfightAimShapingConfig::Validate() const {
  CheckNonNegative(scale, "aim_shaping.scale", "(reward units; 0 = off)");
  ThrowUnless(Finite(gamma) && gamma > 0 && gamma <= 1,
              "aim_shaping.gamma must be in (0, 1] (the learner's discount), got {}", gamma);
}

void DogfightShapingConfig::Validate() const {
  ParseAnnealForm(anneal);
  CheckNonNegative(scale, "shaping.scale", "(per m^2; the formula fixes the sign)");
  ThrowUnless(Finite(gamma) && gamma > 0 && gamma <= 1, "shaping.gamma must be in (0, 1], got {}",
              gamma);
  ThrowUnless(last_generation >= 0, "shaping.last_generation must be >= 0 (0 = off), got {}",
              last_generation);
  ThrowUnless(anneal_start_step >= 0, "shaping.anneal_start_step must be >= 0 steps, got {}",
              anneal_start_step);
  ThrowUnless(anneal_length_steps >= 1, "shaping.anneal_length_steps must be >= 1 step, got {}",
              anneal_length_steps);
  ThrowUnless(reference_generation_steps >= 1,
              "shaping.reference_generation_steps must be >= 1 step, got {}",
              reference_generation_steps);
}

void DogfightObsConfig::Validate() const {
  ParseObsFrame(frame);
  CheckPositive(relative_scale_m, "obs.relative_scale_m", "m");
}

double ShapingAlpha(const DogfightShapingConfig& shaping, int generation, int64_t step,
                    int64_t generation_steps) {
  if (generation < 1 || generation > shaping.last_generation) return 0.0;
  const double s =
      generation_steps >= shaping.reference_generation_steps || generation_steps <= 0
          ? 1.0
          : static_cast<double>(generation_steps) /
                static_cast<double>(shaping.reference_generation_steps);
  const double t0 = s * static_cast<double>(shaping.anneal_start_step);
  const double l = std::max(1.0, s * static_cast<double>(shaping.anneal_length_steps));
  const double t = static_cast<double>(step);
  if (t < t0) return 1.0;
  const double u = t - t0;
  switch (ParseAnnealForm(shaping.anneal)) {
    case AnnealForm::kLinear: return std::clamp(1.0 - u / l, 0.0, 1.0);
    case AnnealForm::kLiteral: return std::max(0.0, 1.0 - u * u / l);
  }
  return 0.0;
}

void DogfightConfig::Validate() const {
  ThrowUnless(!airframe.empty(), "airframe must name a file of data/airframes, got ''");
  physics.Validate();
  control.Validate();
  action.Validate();
  reward.Validate();
  shaping.Validate();
  aim_shaping.Validate();
  obs.Validate();
  ParseConeAxis(cone_axis);
  CheckPositive(episode_s, "episode_s", "s");
  const double ticks = episode_s / tick_s();
  ThrowUnless(std::abs(ticks - std::round(ticks)) < 1e-6 && std::round(ticks) >= 1,
              "episode_s ({} s) must be a whole number (>= 1) of ticks of {} s", episode_s,
              tick_s());
  ThrowUnless(generation >= 1, "generation must be >= 1, got {}", generation);
  ThrowUnless(generation_steps >= 1, "generation_steps must be >= 1 step, got {}",
              generation_steps);
  CheckPositive(spawn_cube_m, "spawn_cube_m", "m");
  CheckPositive(spawn_height_m, "spawn_height_m", "m");
  CheckPositive(arena_half_extent_m, "arena_half_extent_m", "m");
  CheckPositive(ceiling_m, "ceiling_m", "m");
  CheckNonNegative(ground_height_m, "ground_height_m", "m");
  ThrowUnless(spawn_height_m - 0.5 * spawn_cube_m > ground_height_m &&
                  spawn_height_m + 0.5 * spawn_cube_m < ceiling_m,
              "the spawn cubes (spawn_height_m {} ± spawn_cube_m / 2 = {}) must lie between "
              "ground_height_m ({} m) and ceiling_m ({} m)",
              spawn_height_m, 0.5 * spawn_cube_m, ground_height_m, ceiling_m);
  ThrowUnless(!generations.empty(),
              "generations must have at least one row ([[generations]] with "
              "termination_distance_m, health, cone_length_m, cone_radius_m, "
              "spawn_separation_m)");
  // The farthest two spawn points can be: the cube centres' separation + a cube diagonal.
  const double diagonal = spawn_cube_m * std::sqrt(3.0);
  for (size_t k = 0; k < generations.size(); ++k) {
    const DogfightGeneration& g = generations[k];
    const std::string key = fmt::format("generations[{}]", k);
    CheckPositive(g.termination_distance_m, key + ".termination_distance_m", "m");
    ThrowUnless(g.health >= 1 && g.health <= 1000000,
                "{}.health must be in [1, 1000000] health points (ticks of lock), got {}", key,
                g.health);
    CheckPositive(g.cone_length_m, key + ".cone_length_m", "m");
    CheckPositive(g.cone_radius_m, key + ".cone_radius_m", "m");
    CheckPositive(g.spawn_separation_m, key + ".spawn_separation_m", "m");
    ThrowUnless(g.spawn_separation_m >= spawn_cube_m,
                "{}.spawn_separation_m ({} m) must be >= spawn_cube_m ({} m): the two spawn "
                "cubes may not overlap",
                key, g.spawn_separation_m, spawn_cube_m);
    ThrowUnless(0.5 * (g.spawn_separation_m + spawn_cube_m) < arena_half_extent_m,
                "{}.spawn_separation_m ({} m) puts the spawn cubes outside the arena "
                "(arena_half_extent_m {} m)",
                key, g.spawn_separation_m, arena_half_extent_m);
    ThrowUnless(g.termination_distance_m > g.spawn_separation_m + diagonal,
                "{}.termination_distance_m ({} m) must exceed the largest spawn distance "
                "(spawn_separation_m + spawn_cube_m * sqrt(3) = {:.1f} m), else an episode "
                "could end on its first tick",
                key, g.termination_distance_m, g.spawn_separation_m + diagonal);
  }
}

int DogfightConfig::max_ticks() const {
  return static_cast<int>(std::lround(episode_s / tick_s()));
}

const DogfightGeneration& DogfightConfig::Row(int g) const {
  CS_DEMAND(!generations.empty(), "DogfightConfig::Row: empty generation table");
  const size_t k = static_cast<size_t>(std::clamp(g, 1, static_cast<int>(generations.size())));
  return generations[k - 1];
}

}  // namespace counterswarm::env::dogfight
