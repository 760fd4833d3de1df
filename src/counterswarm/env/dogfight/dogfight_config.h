// Configuration of the 1-vs-1 dogfight arena (issue 11, docs/dogfight.md): two quadrotors
// of the real physics (world::World) in the empty world, each trying to hold the other
// inside the interdiction cone at its front. Defaults reproduce the thesis set-up (Zhou
// 2021, chapter 2); every field says where its default comes from. dogfight_env.h has the
// env card.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "counterswarm/common/check.h"
#include "counterswarm/control/cascade.h"
#include "counterswarm/physics/dynamics.h"

namespace counterswarm::env::dogfight {

/// Which axis of the drone the interdiction cone points along (config key cone_axis).
enum class ConeAxis {
  kHeading,  // "heading": the horizontal heading (cos yaw, sin yaw, 0) — the net-shooter
             // is aimed where the drone faces; tilting while manoeuvring does not tip it
  kBody,     // "body": the full body forward axis (R_WB · x_B), pitch and roll included
};
/// How each agent sees the arena (config key obs.frame).
enum class ObsFrame {
  kWorld,       // "world": both drones in world ENU (the thesis's 16 numbers)
  kEgocentric,  // "egocentric": the opponent relative to self in self's heading frame
};
/// The frame of the velocity part of the action, a[0..2] (config key action.frame).
enum class ActionFrame {
  kWorld,    // "world": world ENU (the thesis's headless mode)
  kHeading,  // "heading": own heading frame (forward, left, up), turned into world ENU with
             // the drone's yaw on every tick; with obs.frame = "egocentric" both the pursuit
             // and the aim are then linear in what the policy sees
};
/// The annealing form of the generation-1 shaping reward (config key shaping.anneal).
enum class AnnealForm {
  kLinear,   // "linear": α = clamp(1 − (t − t′) / l, 0, 1) — reaches 0 after l steps
  kLiteral,  // "literal": α = max(0, 1 − (t − t′)² / l), as printed in the thesis (eq. 2.2)
};

ConeAxis ParseConeAxis(const std::string& name);      // throws Error naming the choices
ObsFrame ParseObsFrame(const std::string& name);      // throws Error naming the choices
ActionFrame ParseActionFrame(const std::string& name);  // throws Error naming the choices
AnnealForm ParseAnnealForm(const std::string& name);  // throws Error naming the choices

/// One row of the generational hyperparameter table ([[generations]]; row k = generation
/// k + 1, generations past the table use its last row). Thesis table 2.2 gives distance and
/// health; cone and spawn distance are "may be tuned" knobs kept at the thesis values.
struct DogfightGeneration {
  double termination_distance_m = 100.0;  // m, separation beyond which the trainee loses
  int health = 3;                         // health points (ticks of contiguous lock to interdict)
  double cone_length_m = 15.0;            // m, cone length along its axis (thesis "≈ 15 m")
  double cone_radius_m = 4.0;             // m, cone radius at its far end (thesis "4 m")
  double spawn_separation_m = 25.0;       // m, distance between the two spawn-cube centres

  template <class V>
  void Visit(V& v) {
    v("termination_distance_m", termination_distance_m);
    v("health", health);
    v("cone_length_m", cone_length_m);
    v("cone_radius_m", cone_radius_m);
    v("spawn_separation_m", spawn_separation_m);
  }
};

/// The thesis's table 2.2: generation 1: 100 m, 3 HP; 2: 70 m, 3; 3: 60 m, 4; 4: 60 m, 5;
/// 5: 60 m, 7 (cone 15 m / 4 m and spawn separation 25 m in every row).
std::vector<DogfightGeneration> ThesisGenerations();

/// How a normalised action a in [-1, 1]^4 moves the velocity and yaw set-points
/// (section [action]). Thesis: "bounded velocity delta (±0.2 m/s) and bounded yaw delta
/// (±5 degrees)" in headless mode.
struct DogfightActionConfig {
  // Per-tick change of each velocity set-point component: a[0..2] · this, m/s, in `frame`.
  double max_delta_speed_mps = 0.2;
  // The frame of a[0..2]: world | heading (ActionFrame). The thesis's headless mode is world.
  std::string frame = "world";
  // Per-tick change of the yaw set-point: a[3] · this, rad (5° = 0.0872664626 rad).
  double max_delta_yaw_rad = 0.08726646259971647;
  // Cap on the velocity set-point's norm, m/s (scaled down along its direction when above).
  // The thesis gives none; 10 m/s is reached from rest in 29 ticks of full action
  // (0.2 · √3 per tick) and lies within the generic quad's reach at the cascade's 32.7°
  // tilt limit (≈ 6 m/s² horizontal acceleration, terminal speed well above 10 m/s).
  double max_speed_mps = 10.0;
  // Action repeat (frame skip, as SAC on the DeepMind Control Suite uses): each env Step
  // holds the action for this many 50 Hz ticks, applying its per-tick deltas on every one
  // and checking locks, crashes and the end on every tick. 1 = the thesis (one decision per
  // tick). More makes each decision's effect larger and the credit horizon shorter
  // (docs/dogfight.md has the measured effect on learning).
  int repeat = 1;

  template <class V>
  void Visit(V& v) {
    v("max_delta_speed_mps", max_delta_speed_mps);
    v("frame", frame);
    v("max_delta_yaw_rad", max_delta_yaw_rad);
    v("max_speed_mps", max_speed_mps);
    v("repeat", repeat);
  }
  void Validate() const;
};

/// Terminal and per-tick rewards (section [reward]). The thesis says "large positive",
/// "large negative" and "a small time penalty" without numbers; the defaults are chapter
/// 3's (±100 terminal, 0.005 per tick).
struct DogfightRewardConfig {
  double win = 100.0;           // paid once to the victor of the episode, > 0
  double loss = -100.0;         // paid once to the loser, < 0
  double time_penalty = 0.005;  // subtracted from both agents every tick, >= 0

  template <class V>
  void Visit(V& v) {
    v("win", win);
    v("loss", loss);
    v("time_penalty", time_penalty);
  }
  void Validate() const;
};

/// The dense distance reward of the first generation(s) (section [shaping], thesis eq.
/// 2.1–2.2): r = −scale · α · gamma^t · |p_trainer − p_trainee|², t = the episode tick
/// (ticks before this one: 0 on the first), α annealed from 1 to 0 over the trainer's
/// global step (ShapingAlpha).
struct DogfightShapingConfig {
  // "linear" (default) or "literal"; docs/dogfight.md says why linear is the default.
  std::string anneal = "linear";
  double scale = 0.001;  // c (thesis), per m²
  double gamma = 0.99;   // γ (thesis: the discount factor), in (0, 1]
  // Generations 1..last_generation get the shaping (thesis: 1); 0 turns it off.
  int last_generation = 1;
  // t′ and l of the thesis, in trainer steps, for a generation of reference_generation_steps
  // (thesis: 2 M steps, annealing from 1.5 M over 200 k). A shorter generation scales both
  // by generation_steps / reference_generation_steps; a longer one keeps them.
  int64_t anneal_start_step = 1'500'000;
  int64_t anneal_length_steps = 200'000;
  int64_t reference_generation_steps = 2'000'000;

  template <class V>
  void Visit(V& v) {
    v("anneal", anneal);
    v("scale", scale);
    v("gamma", gamma);
    v("last_generation", last_generation);
    v("anneal_start_step", anneal_start_step);
    v("anneal_length_steps", anneal_length_steps);
    v("reference_generation_steps", reference_generation_steps);
  }
  void Validate() const;
};

/// Beyond the thesis: a potential-based aim reward for every generation (section
/// [aim_shaping]). Each env step adds F = gamma · Φ(s') − Φ(s) to the trainee (−F to the
/// trainer), Φ(s') = 0 when the step ends the episode (not at a time-out truncation), with
/// Φ = scale · (cos ATA_trainee − cos ATA_trainer) / 2 (AimPotential). Potential-based
/// shaping leaves the optimal policies against a fixed opponent unchanged (Ng, Harada &
/// Russell 1999) when gamma is the learner's discount, so it needs no annealing; the
/// league checks gamma == sac.gamma. docs/dogfight.md, "Aim shaping", says why.
struct DogfightAimShapingConfig {
  double scale = 0.0;   // Φ's amplitude, reward units (0 = off, the thesis)
  double gamma = 0.99;  // the learner's discount per env step (= sac.gamma)

  template <class V>
  void Visit(V& v) {
    v("scale", scale);
    v("gamma", gamma);
  }
  void Validate() const;
};

/// α of the shaping reward at trainer step `step` of generation `generation` whose length
/// is `generation_steps` (pure; tests check its breakpoints). 0 when generation >
/// last_generation (or < 1); else with s = min(1, generation_steps / reference), t′ = s ·
/// anneal_start_step, l = s · anneal_length_steps: 1 for step < t′, then the anneal form.
double ShapingAlpha(const DogfightShapingConfig& shaping, int generation, int64_t step,
                    int64_t generation_steps);

/// The observation's frame and scales (section [obs]).
struct DogfightObsConfig {
  std::string frame = "world";  // world | egocentric (ObsFrame)
  // Egocentric only: the opponent's relative position is divided by this, m, and clipped to
  // [-1, 1]. 100 m = the largest default termination distance, so a live episode never clips.
  double relative_scale_m = 100.0;
  // Beyond the thesis: a third field `setpoint` with the drone's own velocity and yaw
  // set-points, which its actions change but the thesis's 16 numbers do not show.
  bool setpoints = false;

  template <class V>
  void Visit(V& v) {
    v("frame", frame);
    v("relative_scale_m", relative_scale_m);
    v("setpoints", setpoints);
  }
  void Validate() const;
};

/// The whole env config.
struct DogfightConfig {
  // Both drones' airframe, loaded by name from data/airframes (thesis: AirSim's 1 m² quad).
  std::string airframe = "generic_quad";
  // Time-out (termination case 3, trainer wins), s. The thesis gives no length; 30 s = 1500
  // ticks at 50 Hz leaves many manoeuvres after the ≈ 2 s closing of the 25 m spawn gap.
  double episode_s = 30.0;
  // Case 3 ends the episode as terminated (true) or truncated (false, default: the time is
  // not in the observation, so a learner should bootstrap from the final state; the loss
  // reward is paid either way, the thesis's rule).
  bool time_out_terminates = false;
  // The generation whose table row the next episodes use (env setter set_generation), >= 1.
  int generation = 1;
  // Trainer steps of one generation: scales the shaping schedule (env setter
  // set_generation_steps); thesis 2 M.
  int64_t generation_steps = 2'000'000;
  // Interdiction cone axis: heading | body (ConeAxis).
  std::string cone_axis = "heading";
  // Spawn: each drone uniform in a cube of this side, m (thesis "20 m³ regions" read as
  // 20 m cubes), yaw uniform in [-π, π).
  double spawn_cube_m = 20.0;
  // Height of the spawn-cube centres above the ground, m (thesis: 40 m).
  double spawn_height_m = 40.0;
  // Arena (the empty world's bounds): |x|, |y| <= arena_half_extent_m and z <= ceiling_m,
  // m; leaving it is a crash. 150 m holds the 100 m termination distance around the spawn;
  // the ceiling is 80 m above the spawn height.
  double arena_half_extent_m = 150.0;
  double ceiling_m = 120.0;
  // Ground contact: the CG below this height (ground at z = 0), the physics' landed flag or
  // a crash event is a crash, m (the generic quad rests at 0.02 m).
  double ground_height_m = 0.1;
  // The drones' collision spheres (airframe collision_radius_m) overlapping crashes both.
  bool drone_collisions = true;
  // The generational table (at least one row); defaults = ThesisGenerations().
  std::vector<DogfightGeneration> generations = ThesisGenerations();

  DogfightActionConfig action;
  DogfightRewardConfig reward;
  DogfightShapingConfig shaping;
  DogfightAimShapingConfig aim_shaping;
  DogfightObsConfig obs;
  // World physics (tick = substep_s · substeps_per_tick = 20 ms = 50 Hz, the thesis clock).
  physics::PhysicsParams physics;
  // Cascade gains (docs/control.md); the drones fly its velocity mode, headless.
  control::CascadeParams control;

  template <class V>
  void Visit(V& v) {
    v("airframe", airframe);
    v("episode_s", episode_s);
    v("time_out_terminates", time_out_terminates);
    v("generation", generation);
    v("generation_steps", generation_steps);
    v("cone_axis", cone_axis);
    v("spawn_cube_m", spawn_cube_m);
    v("spawn_height_m", spawn_height_m);
    v("arena_half_extent_m", arena_half_extent_m);
    v("ceiling_m", ceiling_m);
    v("ground_height_m", ground_height_m);
    v("drone_collisions", drone_collisions);
    v.List("generations", generations);
    v.Section("action", action);
    v.Section("reward", reward);
    v.Section("shaping", shaping);
    v.Section("aim_shaping", aim_shaping);
    v.Section("obs", obs);
    v.Section("physics", physics);
    v.Section("control", control);
  }
  /// Throws Error naming the key, the value and what was expected.
  void Validate() const;

  double tick_s() const { return physics.tick_s(); }
  /// The time-out in ticks: round(episode_s / tick_s()).
  int max_ticks() const;
  /// The time-out in env steps (decisions): ceil(max_ticks() / action.repeat).
  int max_steps() const { return (max_ticks() + action.repeat - 1) / action.repeat; }
  /// The table row of `generation` (>= 1; past the table: its last row).
  const DogfightGeneration& Row(int generation) const;
};

}  // namespace counterswarm::env::dogfight
