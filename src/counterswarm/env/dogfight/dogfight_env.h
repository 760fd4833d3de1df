// The 1-vs-1 dogfight arena (issue 11; thesis chapter 2): two quadrotors of the real
// physics try to hold each other inside the interdiction cone at their front for a
// contiguous number of ticks. Agent 0 is the trainee (the learner), agent 1 the trainer
// (the frozen opponent of self-play); both act through the env, so a league computes the
// frozen opponents' actions in one batched forward pass over all arenas of a BatchedEnv.
//
// Env card (defaults in dogfight_config.h; docs/dogfight.md has the full card)
// ---------------------------------------------------------------------------
// World: two `airframe` drones (generic quad) in the `empty` world: flat ground at z = 0,
//   no obstacles, bounds |x|, |y| <= arena_half_extent_m, z <= ceiling_m (ENU metres,
//   docs/frames.md); 50 Hz ticks of 10 × 2 ms physics substeps; each drone flown by the
//   velocity cascade in headless mode (World::SetVelocityHeadless: world velocity set-point,
//   heading held at the yaw set-point).
// Generation: the env's current generation g (set_generation, config `generation`) selects
//   the row Row(g) of the generational table (termination distance, health, cone length and
//   radius, spawn separation); a row is latched at Reset, so a new generation applies from
//   the next episode.
// Reset: the spawn cubes (side spawn_cube_m) are centred at (∓ separation / 2, 0,
//   spawn_height_m); in episode k of this env the trainee takes cube A (−x) when k is even
//   and cube B (+x) when odd, the trainer the other (they swap every episode). Each drone
//   hovers at rest at a uniform point of its cube with yaw uniform in [-π, π); draw order:
//   trainee xyz, trainee yaw, trainer xyz, trainer yaw. Health = the row's health;
//   set-points: velocity 0, yaw = the spawn yaw.
// Action (float32 × 4 per agent, each in [-1, 1]; values outside are clipped, a non-finite
//   component is replaced by 0 and the agent's action counted in sanitized_actions()):
//   v_sp += a[0..2] · action.max_delta_speed_mps (world ENU, m/s; with action.frame =
//   "heading" a[0..2] is (forward, left, up) of the drone's yaw that tick), then |v_sp| is capped at
//   action.max_speed_mps (scaled along its direction); yaw_sp = wrap(yaw_sp + a[3] ·
//   action.max_delta_yaw_rad) in (-π, π]. a = 0 keeps both set-points. One env step holds
//   the action for action.repeat ticks (default 1), applying these deltas on every tick;
//   the tick below runs each time and the step ends early on the tick the episode ends.
//   The step's reward is the sum over its ticks; spec dt_s and max_ticks count steps.
// Tick: both set-points to the cascades, World::Step(1), then:
//   crash    per drone: a NaN/Inf state, a physics crash / out-of-bounds event, the landed
//            flag, the CG below ground_height_m or outside the arena, or (drone_collisions)
//            the two collision spheres overlapping (both crash);
//   lock     per drone i: the opponent's CG inside i's cone (InsideCone: apex at i's CG,
//            axis = heading or body forward, length L, radius R at the far end; closed) →
//            the opponent loses 1 health point, else its health resets to full; health 0 =
//            interdicted;
//   case     the first that holds, in this order (ties go to the trainer, as the thesis's
//            case 7 does):
//              2 trainee crashed (also when both crashed)   → trainer wins
//              1 trainer crashed                             → trainee wins
//              7 both interdicted on this tick               → trainer wins (confrontation)
//              5 trainer interdicted                         → trainee wins (confrontation)
//              6 trainee interdicted                         → trainer wins (confrontation)
//              4 separation > termination_distance_m          → trainer wins
//              3 tick == max_ticks() (time-out)              → trainer wins
//            Case 3 is truncated (terminated with time_out_terminates); the others terminate.
// Reward (per agent, mirrored: each agent's own view): − reward.time_penalty every tick;
//   + reward.win to the victor and + reward.loss to the loser on the final tick; in the
//   shaped generations both get − shaping.scale · α · γ^t · |p_1 − p_0|² (t = ticks before
//   this one, α = ShapingAlpha at the step set by set_training_step). With aim_shaping.scale
//   > 0 each step also adds F = gamma · Φ(s') − Φ(s) to the trainee and −F to the trainer,
//   Φ = AimPotential of the trainee at the step's start and end (Φ(s') = 0 when the step
//   ends the episode other than by a time-out truncation).
// Observation (per agent, own-first; float32, normalised, every number finite and clipped
//   to its declared bounds):
//   self     [8]  world frame: position (p − (0, 0, ceiling/2)) / (half, half, ceiling/2)
//                 [-1, 1]; velocity / max_speed_mps [-2, 2]; yaw / π [-1, 1]; health /
//                 row health [0, 1]
//   opponent [8]  world: the same numbers for the opponent. egocentric: position (p_o −
//                 p_s) in self's heading frame (forward, left, up) / relative_scale_m [-1, 1],
//                 velocity in self's heading frame / max_speed_mps [-2, 2], yaw_o − yaw_s
//                 wrapped / π [-1, 1], health / row health [0, 1] (self's velocity is then
//                 in its heading frame too; self's position and yaw stay world).
//   setpoint [4]  only with obs.setpoints: own velocity set-point / max_speed_mps [-1, 1]
//                 (world ENU, or own heading frame when obs.frame is egocentric), then
//                 wrap(yaw_sp − yaw) / π [-1, 1] (how far the yaw set-point runs ahead).
// Episode statistics (the trainee's view: win, loss, team_reward = the trainee's return):
//   extra = termination_case (1–7), confrontation (0/1, cases 5–7), min_distance_m,
//   trainee_lock_ticks (ticks the trainer spent inside the trainee's cone).
#pragma once

#include <array>
#include <cstdint>
#include <span>

#include <Eigen/Core>

#include "counterswarm/env/core/env.h"
#include "counterswarm/env/dogfight/dogfight_config.h"
#include "counterswarm/world/world.h"

namespace counterswarm::env::dogfight {

/// Agents (= drone ids in the world).
inline constexpr int kTrainee = 0;
inline constexpr int kTrainer = 1;
inline constexpr int kNumAgents = 2;
inline constexpr int kDogfightActionDim = 4;
inline constexpr int kDroneObsDim = 8;  // per drone: position 3, velocity 3, yaw, health

/// Indices of the fields in the dogfight spec.
enum DogfightField { kSelf = 0, kOpponent, kSetpoint, kNumDogfightFields };  // kSetpoint: obs.setpoints
inline constexpr int kSetpointObsDim = 4;  // velocity set-point 3, yaw set-point offset 1
/// Observation floats per agent (the spec's fields summed): 16, or 20 with obs.setpoints.
int DogfightObsDim(const DogfightConfig& config);
/// Indices of the extra episode statistics.
enum DogfightStat { kCaseStat = 0, kConfrontationStat, kMinDistanceStat, kLockTicksStat };

/// The thesis's termination cases (table 2.1); kNone while the episode runs.
enum class Termination : int {
  kNone = 0,
  kTrainerCrash = 1,    // trainee wins
  kTraineeCrash = 2,    // trainer wins
  kTimeOut = 3,         // trainer wins
  kDistance = 4,        // trainer wins
  kTraineeInterdicts = 5,  // trainee wins (confrontation)
  kTrainerInterdicts = 6,  // trainer wins (confrontation)
  kBothInterdict = 7,      // trainer wins (confrontation)
};
/// Short name of a case ("trainer_crash", ..., "none").
const char* TerminationName(Termination t);
/// The agent that wins case `t` (kTrainee or kTrainer); -1 for kNone.
int Victor(Termination t);
/// Cases 5–7.
inline bool IsConfrontation(Termination t) {
  return t == Termination::kTraineeInterdicts || t == Termination::kTrainerInterdicts ||
         t == Termination::kBothInterdict;
}

/// Whether `target` lies inside the closed cone with apex `apex`, unit axis `axis`, length
/// `length_m` and radius `radius_m` at its far end: 0 <= along <= length and the distance
/// from the axis <= radius · along / length (the apex itself is inside).
bool InsideCone(const Eigen::Vector3d& apex, const Eigen::Vector3d& axis,
                const Eigen::Vector3d& target, double length_m, double radius_m);
/// The cone axis of a drone with attitude `q_WB` (unit; heading: horizontal).
Eigen::Vector3d ConeAxisOf(ConeAxis axis, const Eigen::Quaterniond& q_WB);

/// The aim potential of drone s against drone o (aim_shaping): scale · (cos ATA_s −
/// cos ATA_o) / 2, ATA_s = the angle between s's cone axis and the line from s to o (the
/// antenna-train angle of air-combat scoring), ATA_o = o's towards s. In [−scale, scale]:
/// +scale with o straight ahead of s and s straight behind o, 0 head-on or side by side;
/// antisymmetric (o's potential is the negative). 0 for coincident or non-finite positions.
double AimPotential(const Eigen::Vector3d& p_s, const Eigen::Vector3d& axis_s,
                    const Eigen::Vector3d& p_o, const Eigen::Vector3d& axis_o, double scale);

/// The env spec (card) of a dogfight env with `config` (validates it).
EnvSpec MakeEnvSpec(const DogfightConfig& config);

class DogfightEnv final : public Env {
 public:
  /// Validates `config`, loads the airframe and builds the world (the only allocations).
  explicit DogfightEnv(const DogfightConfig& config);

  const EnvSpec& spec() const override { return spec_; }
  void Reset(Rng& rng) override;
  StepOutcome Step(std::span<const float> actions) override;
  std::span<const float> rewards() const override { return rewards_; }
  void WriteObservation(const ObsView& out) const override;
  EpisodeStats Episode() const override;
  bool done() const override { return done_; }
  uint64_t StateHash() const override;
  int64_t sanitized_actions() const override { return sanitized_actions_; }

  // --- Training schedule (the trainer / league calls these; the env cannot know them).
  /// The generation whose table row (and shaping) the next episodes use; >= 1.
  void set_generation(int generation);
  /// The trainer's global step (of this generation), for the shaping's α; >= 0.
  void set_training_step(int64_t step);
  /// Trainer steps of one generation (scales the shaping schedule); >= 1.
  void set_generation_steps(int64_t steps);
  int generation() const { return generation_; }
  int64_t training_step() const { return training_step_; }
  int64_t generation_steps() const { return generation_steps_; }
  /// α now: ShapingAlpha(config.shaping, episode generation, training step, generation steps).
  double alpha() const { return alpha_; }

  // --- State.
  const DogfightConfig& config() const { return config_; }
  /// The table row of the running episode.
  const DogfightGeneration& row() const { return row_; }
  /// The generation latched at the last Reset.
  int episode_generation() const { return episode_generation_; }
  /// What ended the episode (kNone while it runs).
  Termination termination() const { return termination_; }
  int tick() const { return tick_; }
  int max_ticks() const { return max_ticks_; }
  /// Health points of agent i (full = row().health).
  int health(int agent) const { return health_[agent]; }
  /// Whether agent i's cone held its opponent at the end of the last tick.
  bool locking(int agent) const { return locking_[agent] != 0; }
  bool crashed(int agent) const { return crashed_[agent] != 0; }
  const Eigen::Vector3d& velocity_setpoint(int agent) const { return v_sp_[agent]; }
  double yaw_setpoint(int agent) const { return yaw_sp_[agent]; }
  /// Episodes started since construction (their parity picks the spawn cubes).
  int64_t episodes() const { return episodes_; }
  const world::World& world() const { return world_; }

  /// Places the trainee in `trainee` and the trainer in `trainer` and restarts the episode
  /// (tests and scripted evaluations; Reset draws both). The set-points start at each
  /// state's velocity (capped) and yaw. Counts as an episode for the spawn alternation.
  /// Throws Error on a bad state (non-finite, zero quaternion, motors outside [0, 1]); the
  /// env is then done() until the next Reset.
  void ResetTo(const physics::QuadrotorState& trainee, const physics::QuadrotorState& trainer);

 private:
  void StartEpisode();
  void UpdateAlpha();
  // The trainee's AimPotential now (0 when aim shaping is off).
  double TraineeAimPotential() const;
  // One 50 Hz tick with the held actions: set-points, physics, crashes, locks, the
  // termination case and this tick's rewards (added to rewards_). Returns the case.
  Termination Tick();

  DogfightConfig config_;
  ConeAxis cone_axis_;
  ObsFrame frame_;
  ActionFrame action_frame_;
  EnvSpec spec_;
  world::World world_;
  int max_ticks_ = 0;
  double collision_distance_m_ = 0.0;
  // Schedule.
  int generation_ = 1;
  int64_t training_step_ = 0;
  int64_t generation_steps_ = 1;
  double alpha_ = 0.0;
  // Episode state.
  DogfightGeneration row_;
  int episode_generation_ = 1;
  int64_t episodes_ = 0;
  std::array<Eigen::Vector3d, kNumAgents> v_sp_{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  std::array<double, kNumAgents> yaw_sp_{};
  std::array<int, kNumAgents> health_{};
  std::array<uint8_t, kNumAgents> locking_{};
  std::array<uint8_t, kNumAgents> crashed_{};
  std::array<std::array<double, kDogfightActionDim>, kNumAgents> held_{};  // clipped actions
  std::array<float, kNumAgents> rewards_{};  // this env step's (summed over its ticks)
  std::array<double, kNumAgents> returns_{};
  int tick_ = 0;
  int trainee_lock_ticks_ = 0;
  double min_distance_m_ = 0.0;
  bool done_ = true;
  Termination termination_ = Termination::kNone;
  int64_t sanitized_actions_ = 0;
};

}  // namespace counterswarm::env::dogfight
